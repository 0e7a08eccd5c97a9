// [plug_stress_ratios]: Tadmor–Klein's normal-stress ratios on barrel, root and flights.
#include <fmt/format.h>

#include "app/config/case.hpp"
#include "app/config/schema.hpp"

namespace fz::coupling {

// The section means something only for Tadmor–Klein (Darnell–Mol is isotropic).
static void check_model(const Case& c, std::vector<std::string>& errors) {
  if (c.has("plug.model") && c.text("plug.model") != "tadmor_klein")
    errors.push_back(fmt::format(
        "{}: [plug_stress_ratios] applies only when plug.model is \"tadmor_klein\" (here it is "
        "\"{}\", {}; Darnell–Mol is isotropic)",
        c.where("plug_stress_ratios"), c.text("plug.model"), c.where("plug.model")));
}

SectionSpec plug_stress_ratios_section() {
  return {
      .name = "plug_stress_ratios",
      .optional = true,
      .doc =
          "Tadmor–Klein normal-stress ratios (normal stress / down-channel pressure); only with "
          "plug.model = \"tadmor_klein\".",
      .keys =
          {
              {"plug_stress_ratios.barrel", ValueType::Real, "", 1.0, Range::open_closed(0, 10),
               "K_b: on the barrel."},
              {"plug_stress_ratios.root", ValueType::Real, "", 1.0, Range::open_closed(0, 10),
               "K_s: on the screw root."},
              {"plug_stress_ratios.flight", ValueType::Real, "", 1.0, Range::open_closed(0, 10),
               "K_f: on the flight flanks."},
          },
      .checks = {check_model},
  };
}

}  // namespace fz::coupling
