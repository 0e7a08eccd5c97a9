// The typed reading of a case (app/config/case_config.hpp): every section's values arrive as
// given (or as the schema's defaults), the choices as the libraries' enums, and the derived
// quantities agree with their closed forms and with the DEM's own flight: the seed's Table 2 screw
// (D_b = 50.8 mm, H = 10.16 mm, L = 50.8 mm, e = 5.08 mm normal to the flight).
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "app/config/case.hpp"
#include "app/config/case_config.hpp"
#include "dem/walls/helical_flight.hpp"
#include "tests/case_test_util.hpp"

namespace fz::coupling {
namespace {

using test::TempDir;

std::string seed_screw_case(const std::string& extra) {
  return std::string(
             "[run]\nduration = 0.1\ndt = 1e-5\nseed = 7\n"
             "[particles]\ncount = 100\ndiameter = 0.003\ndiameter_spread = 0.1\n"
             "density = 945\n"
             "[contact]\nstiffness = 375\nrestitution = 0.5\n"
             "[kinematics]\nrpm = 100.0\n") +
         test::seed_channel_coupled(0.1524, 2000.0, 1.0e5) + extra;
}

TEST(CaseConfig, SectionsAsGiven) {
  TempDir tmp;
  const Case c = Case::load(tmp.write("c.toml", seed_screw_case("[coupling]\nmode = \"two_way\"\n"
                                                                "onset = \"first\"\n")));
  const CaseConfig k = read_config(c);
  ASSERT_TRUE(k.run && k.particles && k.contact && k.barrel && k.screw && k.back_pressure &&
              k.coupling && k.kinematics && k.discharge);
  EXPECT_EQ(k.run->dt, 1e-5);
  EXPECT_EQ(k.run->seed, 7u);
  EXPECT_EQ(k.run->gravity.z(), -9.81);  // the default
  EXPECT_EQ(k.particles->count, std::optional<std::uint64_t>(100));
  EXPECT_EQ(k.contact->law, "walton_braun");
  EXPECT_EQ(k.kinematics->rpm, std::optional<double>(100.0));
  EXPECT_TRUE(k.kinematics->rpm_time.empty());
  EXPECT_EQ(k.discharge->type, DischargeConfig::Type::open);
  EXPECT_EQ(k.output.flow_section_LD, 4.5);  // the default
  EXPECT_EQ(k.screw->flight_thickness_kind, dem::FlightThickness::Normal);
  EXPECT_EQ(k.screw->flight_distance, dem::FlightDistance::Exact);
  EXPECT_EQ(k.screw->length, std::optional<double>(0.1524));
  EXPECT_EQ(k.back_pressure->pressure, 2000.0);
  EXPECT_EQ(k.back_pressure->zone_length, std::optional<double>(0.012));
  EXPECT_EQ(k.back_pressure->share, dem::BackPressureParams::Share::projected_area);
  EXPECT_EQ(k.coupling->mode, FeedSectionSettings::Mode::two_way);
  EXPECT_EQ(k.coupling->criteria.onset, TransitionCriteria::Onset::first);
  EXPECT_EQ(k.coupling->criteria.min_packing, 0.58);  // the default
  EXPECT_EQ(k.coupling->bulk_density, CouplingConfig::BulkDensity::dem);
  EXPECT_FALSE(k.coupling->solids_conveying_length);
}

TEST(CaseConfig, DerivedQuantities) {
  TempDir tmp;
  const Case c = Case::load(tmp.write("c.toml", seed_screw_case("[coupling]\n")));
  const CaseConfig k = read_config(c);
  EXPECT_DOUBLE_EQ(k.barrel_radius(), 0.0254);
  EXPECT_DOUBLE_EQ(k.root_radius(), 0.0254 - 0.01016);
  // e / cos(phi) at the mean radius r = (R_r + R_b) / 2, tan(phi) = L / (2 pi r).
  const double r = 0.5 * (0.01524 + 0.0254), phi = std::atan(0.0508 / (2 * std::numbers::pi * r));
  EXPECT_NEAR(k.axial_flight_thickness(), 0.00508 / std::cos(phi), 1e-15);
  EXPECT_NEAR(k.axial_flight_thickness(), 0.0054673, 1e-7);
  // The DEM's flight converts the same thickness the same way.
  dem::HelicalFlightParams fp;
  fp.root_radius = k.root_radius();
  fp.barrel_radius = k.barrel_radius();
  fp.lead = 0.0508;
  fp.thickness = 0.00508;
  fp.thickness_kind = dem::FlightThickness::Normal;
  fp.x1 = 0.1524;
  EXPECT_EQ(k.axial_flight_thickness(), dem::HelicalFlight(fp).axial_thickness());
  // A = pi (R_b^2 - R_r^2) (1 - a / L): the annulus less one flight's axial share.
  const double a = k.axial_flight_thickness();
  EXPECT_NEAR(k.channel_area(),
              std::numbers::pi * (0.0254 * 0.0254 - 0.01524 * 0.01524) * (1 - a / 0.0508), 1e-15);
  EXPECT_DOUBLE_EQ(k.largest_diameter(), 0.003 * 1.1);
  const auto bp = k.back_pressure_params();
  EXPECT_EQ(bp.x_end, 0.1524);
  EXPECT_EQ(bp.zone_length, 0.012);
  EXPECT_EQ(bp.area, k.channel_area());
}

TEST(CaseConfig, AbsentSectionsAreAbsent) {
  TempDir tmp;
  const Case c = Case::load(tmp.write("c.toml", test::base_case()));
  const CaseConfig k = read_config(c);
  EXPECT_TRUE(k.run && k.particles && k.contact);
  EXPECT_FALSE(k.barrel || k.screw || k.back_pressure || k.coupling);
  EXPECT_THROW((void)k.root_radius(), std::bad_optional_access);
}

}  // namespace
}  // namespace fz::coupling
