// The contact laws' lanes (evaluate_batch) for the instruction set of the CPU the program runs on.
// The same source (contact_lanes_isa.cpp) is compiled once per instruction set, each object in a
// namespace of its own: generic x86-64 (2 doubles per SSE2 register), x86-64-v3 (AVX2, 4) and
// x86-64-v4 (AVX-512, 8). All are compiled with -ffp-contract=off, so no a*b + c becomes a fused
// multiply-add and every variant gives the bits of the law's evaluate() (tests/unit/dem/
// test_contact_batch.cpp runs each variant the CPU supports). At start the widest one the CPU
// supports is chosen; a generic Debian build thereby uses AVX2/AVX-512 where they are present.
#pragma once
#include <string_view>

#include "dem/contact/contact_batch.hpp"
#include "dem/contact/linear_spring_dashpot.hpp"
#include "dem/contact/walton_braun.hpp"

namespace fz::dem {

enum class LaneIsa { generic, avx2, avx512 };
inline constexpr LaneIsa kLaneIsas[] = {LaneIsa::generic, LaneIsa::avx2, LaneIsa::avx512};

struct LaneKernels {
  LaneIsa isa;
  void (*linear)(const LinearSpringDashpot& law, const ContactBatch& b, Real dt);
  void (*walton_braun)(const WaltonBraun& law, const ContactBatch& b, Real dt);
  void run(const LinearSpringDashpot& law, const ContactBatch& b, Real dt) const { linear(law, b, dt); }
  void run(const WaltonBraun& law, const ContactBatch& b, Real dt) const { walton_braun(law, b, dt); }
};

// "generic", "avx2", "avx512".
const char* lane_isa_name(LaneIsa isa);
// The instruction set of that name, or false.
bool lane_isa_from_name(std::string_view name, LaneIsa& isa);
// Whether this CPU executes the variant (generic: always).
bool lane_isa_supported(LaneIsa isa);
// The variant for an instruction set (the CPU must support it).
const LaneKernels& lane_kernels(LaneIsa isa);
// The variant the force loop uses: the widest the CPU supports, unless set_lane_isa chose one.
const LaneKernels& lane_kernels();
// Choose the force loop's variant (benchmarks: compare them in one binary); throws
// std::invalid_argument when the CPU does not support it.
void set_lane_isa(LaneIsa isa);

// Whether the force loop takes the lanes: where they measured faster for the law (the force
// loop's default, lanes_pay in dem/engine/system.cpp), always, or never (contact by contact,
// evaluate()). For benchmarks; the results are the same bits whichever is used.
enum class LaneUse { by_law, always, never };
LaneUse lane_use();
void set_lane_use(LaneUse use);

// A batch through a law's lanes: its histories gathered into the working arrays, evaluated,
// scattered back.
template <class Law, class Hist>
void evaluate_batch(const Law& law, const ContactBatch& b, Hist* hist, Real dt,
                    const LaneKernels& k = lane_kernels()) {
  Law::gather(b, hist);
  k.run(law, b, dt);
  Law::scatter(b, hist);
}

}  // namespace fz::dem
