// [periodic]: the screw as a periodic section along its axis (a whole number of leads), the
// alternative to a hopper and a discharge: a filled channel conveys in steady state, and pellets
// crossing the period end are counted as throughput.
#include "app/config/schema.hpp"

namespace fz::coupling {

SectionSpec periodic_section() {
  return {
      .name = "periodic",
      .optional = true,
      .doc = "Periodic section along the screw axis over [0, length) (needs [screw]; not with "
             "[hopper] or [discharge]). The channel is filled at the start as [fill] says (at "
             "random, or on a lattice to a degree of fill), or from an [initial] file.",
      .keys =
          {
              {"periodic.length", ValueType::Real, "m", std::nullopt, Range::open_closed(0, 100),
               "Period: a whole number of leads (screw.lead times an integer)."},
          },
  };
}

}  // namespace fz::coupling
