// [prefill]: the seed's pre-fill protocol (section 3.1): feed the hopper with the screw turning
// until particles.count pellets are in, stop the screw, let the bed settle, keep the state.
#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <string_view>

#include "app/config/case.hpp"
#include "app/config/schema.hpp"

namespace fz::coupling {

// The checkpoint is written into the run folder under this name: a plain file name (no folder
// part, not hidden), ending in .h5, and not one of the names the run writes itself. Anything else
// could write outside the folder or over another result.
static void check_checkpoint_name(const Case& c, std::vector<std::string>& errors) {
  const std::string& name = c.text("prefill.checkpoint");
  static constexpr std::array<std::string_view, 2> reserved = {"checkpoint.h5", "results.h5"};
  const bool plain = !name.empty() && name.front() != '.' && name.size() <= 255 &&
                     std::all_of(name.begin(), name.end(), [](unsigned char ch) {
                       return std::isalnum(ch) || ch == '_' || ch == '-' || ch == '.';
                     });
  const bool h5 = name.size() > 3 && name.ends_with(".h5");
  const bool taken = std::find(reserved.begin(), reserved.end(), name) != reserved.end();
  if (!plain || !h5 || taken)
    errors.push_back(fmt::format(
        "{}: prefill.checkpoint = \"{}\" is not allowed: it must be a plain file name in the run "
        "folder (letters, digits, '_', '-', '.'; not starting with '.'; no folder part), ending in "
        ".h5, and not checkpoint.h5 or results.h5",
        c.where("prefill.checkpoint"), name.size() > 80 ? name.substr(0, 80) + "..." : name));
}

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
               Range::any(),
               "File name of the checkpoint in the output folder: a plain name ending in .h5 "
               "(no folder part; not checkpoint.h5 or results.h5)."},
          },
      .checks = {check_checkpoint_name},
  };
}

}  // namespace fz::coupling
