// [prefill]: the seed's pre-fill protocol (section 3.1): feed the hopper with the screw turning
// until particles.count pellets are in, stop the screw, let the bed settle, keep the state.
#include "coupling/case/schema.hpp"

namespace fz::coupling {

SectionSpec prefill_section() {
  return {
      .name = "prefill",
      .optional = true,
      .doc = "Pre-fill (needs [hopper] and [feed]): when the feed has inserted particles.count "
             "pellets the screw stops and the run ends once the bed has settled; run.duration "
             "is then the longest it may take (a bed not settled by then is an error).",
      .keys =
          {
              {"prefill.settle_kinetic_energy", ValueType::Real, "", 1e-3, Range::above(0),
               "Settled when the mean kinetic energy per pellet is below this many m g d (the "
               "mean pellet's weight times its diameter); 1e-3 is an rms speed of about "
               "0.045 sqrt(g d), 7.7 mm/s for 3 mm pellets."},
              {"prefill.min_settle_time", ValueType::Real, "s", 0.05, Range::at_least(0),
               "Simulated time after the screw stops before settling is tested."},
              {"prefill.check_interval", ValueType::Integer, "", std::int64_t{1000},
               Range::at_least(1), "Steps between tests of the settling criterion."},
              {"prefill.checkpoint", ValueType::String, "-", std::string("prefill.h5"),
               Range::any(), "File name of the checkpoint in the output folder."},
          },
  };
}

}  // namespace fz::coupling
