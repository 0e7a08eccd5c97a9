// [plug_bulk_density]: the plug's bulk density, constant or a compaction law rho_b(P).
#include <fmt/format.h>

#include "app/config/schema.hpp"
#include "app/config/sections/plug_checks.hpp"

namespace fz::coupling {

static void check_bulk_density(const Case& c, std::vector<std::string>& errors) {
  const std::string& law = c.text("plug_bulk_density.law");
  if (law == "exponential" &&
      !(c.real("plug_bulk_density.rho_inf") >= c.real("plug_bulk_density.rho_0")))
    errors.push_back(fmt::format(
        "{}: plug_bulk_density.rho_inf = {} kg/m^3 must be >= plug_bulk_density.rho_0 = {} "
        "kg/m^3 (compaction does not loosen the plug)",
        c.where("plug_bulk_density.rho_inf"), c.real("plug_bulk_density.rho_inf"),
        c.real("plug_bulk_density.rho_0")));
  if (law != "table") return;
  const auto P = c.reals("plug_bulk_density.pressure");
  const auto rho = c.reals("plug_bulk_density.density");
  if (P.empty() || P.size() != rho.size()) {
    errors.push_back(
        fmt::format("{}: plug_bulk_density.density has {} entries and .pressure has "
                    "{}: they must have the same, non-zero length",
                    c.where("plug_bulk_density.density"), rho.size(), P.size()));
    return;
  }
  for (std::size_t i = 1; i < P.size(); ++i) {
    if (!(P[i] > P[i - 1])) {
      errors.push_back(fmt::format(
          "{}: plug_bulk_density.pressure must be strictly increasing (entry {} = {} follows {})",
          c.where("plug_bulk_density.pressure"), i, P[i], P[i - 1]));
      return;
    }
    if (!(rho[i] >= rho[i - 1])) {
      errors.push_back(
          fmt::format("{}: plug_bulk_density.density must not decrease with "
                      "pressure (entry {} = {} follows {})",
                      c.where("plug_bulk_density.density"), i, rho[i], rho[i - 1]));
      return;
    }
  }
}

SectionSpec plug_bulk_density_section() {
  const Condition constant{"law", {"constant"}};
  const Condition exponential{"law", {"exponential"}};
  const Condition table{"law", {"table"}};
  return {
      .name = "plug_bulk_density",
      .optional = true,
      .doc = "Bulk density of the plug rho_b: constant, or compacting with pressure.",
      .keys =
          {
              {"plug_bulk_density.law", ValueType::String, "-", std::string("constant"),
               Range::one_of({"constant", "exponential", "table"}),
               "constant (value); exponential rho_inf - (rho_inf - rho_0) exp(-P/p_ref); or a "
               "table against pressure."},
              {"plug_bulk_density.value", ValueType::Real, "kg/m^3", std::nullopt,
               Range::open_closed(0, 2.5e4), "Constant bulk density.", constant},
              {"plug_bulk_density.rho_0", ValueType::Real, "kg/m^3", std::nullopt,
               Range::open_closed(0, 2.5e4), "Bulk density at P = 0.", exponential},
              {"plug_bulk_density.rho_inf", ValueType::Real, "kg/m^3", std::nullopt,
               Range::open_closed(0, 2.5e4), "Bulk density as P -> infinity (>= rho_0).",
               exponential},
              {"plug_bulk_density.p_ref", ValueType::Real, "Pa", std::nullopt,
               Range::open_closed(0, 1e12), "Compaction pressure scale.", exponential},
              {"plug_bulk_density.pressure", ValueType::RealList, "Pa", std::nullopt,
               Range::closed(0, 1e15),
               "Table: pressures (strictly increasing; rho_b held constant outside).", table},
              {"plug_bulk_density.density", ValueType::RealList, "kg/m^3", std::nullopt,
               Range::open_closed(0, 2.5e4), "Table: rho_b at each pressure (non-decreasing).",
               table},
          },
      .checks = {check_bulk_density},
  };
}

}  // namespace fz::coupling
