// Which compiled variant of the contact laws' lanes runs (dem/contact/contact_lanes.hpp): the
// widest instruction set the CPU reports (cpuid, through __builtin_cpu_supports).
#include "dem/contact/contact_lanes.hpp"

#include <atomic>
#include <stdexcept>
#include <string>

namespace fz::dem {

#define FZ_DECLARE_LANES(ns)                                                   \
  namespace ns {                                                               \
  void linear(const LinearSpringDashpot&, const ContactBatch&, Real);          \
  void walton_braun(const WaltonBraun&, const ContactBatch&, Real);            \
  }
FZ_DECLARE_LANES(lanes_generic)
#ifdef FZ_LANES_X86
FZ_DECLARE_LANES(lanes_avx2)
FZ_DECLARE_LANES(lanes_avx512)
#endif
#undef FZ_DECLARE_LANES

namespace {

#ifdef FZ_LANES_X86
const LaneKernels kKernels[] = {
    {LaneIsa::generic, lanes_generic::linear, lanes_generic::walton_braun},
    {LaneIsa::avx2, lanes_avx2::linear, lanes_avx2::walton_braun},
    {LaneIsa::avx512, lanes_avx512::linear, lanes_avx512::walton_braun},
};
#else  // other processors: the generic variant only
const LaneKernels kKernels[] = {{LaneIsa::generic, lanes_generic::linear, lanes_generic::walton_braun}};
#endif

LaneIsa widest_supported() {
  LaneIsa best = LaneIsa::generic;
  for (LaneIsa i : kLaneIsas)
    if (lane_isa_supported(i)) best = i;
  return best;
}

std::atomic<int>& chosen() {
  static std::atomic<int> c{static_cast<int>(widest_supported())};
  return c;
}

std::atomic<int> g_use{static_cast<int>(LaneUse::by_law)};

}  // namespace

LaneUse lane_use() { return static_cast<LaneUse>(g_use.load(std::memory_order_relaxed)); }
void set_lane_use(LaneUse use) { g_use.store(static_cast<int>(use), std::memory_order_relaxed); }

const char* lane_isa_name(LaneIsa isa) {
  switch (isa) {
    case LaneIsa::avx2: return "avx2";
    case LaneIsa::avx512: return "avx512";
    default: return "generic";
  }
}

bool lane_isa_from_name(std::string_view name, LaneIsa& isa) {
  for (LaneIsa i : kLaneIsas)
    if (name == lane_isa_name(i)) {
      isa = i;
      return true;
    }
  return false;
}

bool lane_isa_supported(LaneIsa isa) {
#ifdef FZ_LANES_X86
  __builtin_cpu_init();
  switch (isa) {
    case LaneIsa::avx2: return __builtin_cpu_supports("x86-64-v3");
    case LaneIsa::avx512: return __builtin_cpu_supports("x86-64-v4");
    default: return true;
  }
#else
  return isa == LaneIsa::generic;
#endif
}

const LaneKernels& lane_kernels(LaneIsa isa) {
  if (!lane_isa_supported(isa))
    throw std::invalid_argument(std::string("contact lanes: this CPU does not support ") +
                                lane_isa_name(isa));
  return kKernels[static_cast<int>(isa)];
}

const LaneKernels& lane_kernels() { return kKernels[chosen().load(std::memory_order_relaxed)]; }

void set_lane_isa(LaneIsa isa) {
  lane_kernels(isa);  // refuses what the CPU cannot run
  chosen().store(static_cast<int>(isa), std::memory_order_relaxed);
}

}  // namespace fz::dem
