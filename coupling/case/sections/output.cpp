// [output]: what a run writes besides summary.json. Other issues add keys here.
#include "coupling/case/schema.hpp"

namespace fz::coupling {

SectionSpec output_section() {
  return {
      .name = "output",
      .doc = "What a run writes; summary.json is always written.",
      .keys =
          {
              {"output.summary_only", ValueType::Boolean, "-", false, Range::any(),
               "Write only summary.json (no field output)."},
              {"output.checkpoint_interval", ValueType::Real, "s", 0.0, Range::at_least(0),
               "Simulated time between checkpoints (DIR/checkpoint.h5, the last good one kept, "
               "replaced atomically); 0 = only at the end. Every run writes one at the end."},
          },
  };
}

}  // namespace fz::coupling
