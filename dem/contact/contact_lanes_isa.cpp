// The contact laws' lanes compiled for one instruction set (dem/contact/contact_lanes.hpp): this
// file is compiled once per set with -march=<set> -ffp-contract=off and FZ_LANE_NS naming its
// namespace (dem/CMakeLists.txt). The law's lanes<Isa> is instantiated with a tag type of this
// namespace, so each object's copy has a name of its own and the linker never takes one
// instruction set's copy for another's.
#include "dem/contact/contact_lanes.hpp"

#ifndef FZ_LANE_NS
#error "FZ_LANE_NS must name the instruction set (dem/CMakeLists.txt)"
#endif

namespace fz::dem::FZ_LANE_NS {

struct Isa {};

void linear(const LinearSpringDashpot& law, const ContactBatch& b, Real dt) {
  law.lanes<Isa>(b, dt);
}
void walton_braun(const WaltonBraun& law, const ContactBatch& b, Real dt) {
  law.lanes<Isa>(b, dt);
}

}  // namespace fz::dem::FZ_LANE_NS
