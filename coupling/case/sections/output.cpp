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
          },
  };
}

}  // namespace fz::coupling
