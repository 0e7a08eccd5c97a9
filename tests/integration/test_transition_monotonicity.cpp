// Higher back pressure never moves the detected transition downstream. A small DEM case
// (the seed's channel over three leads, 2,900 pellets placed at random and left to settle, 100
// rpm for one revolution, the last half averaged in two windows) is run at three back pressures;
// the plug builds up against the zone at the DEM's end and grows upstream with the pressure.
//
// Criteria of this test (case inputs, docs/coupling.md §1): the bulk criteria (criteria =
// "bulk"), the default coordination 4.5, but
// packing 0.4 and a quarter-turn sustain length instead of 0.58 and half a turn. Only ~1.4 turns
// of material are in the channel, so the plug against the end never fills the channel's cross
// section: its x-bins average the compacted pellets with the empty part of the section, and
// reach packing 0.45-0.53 while their coordination climbs from 4.2 (300 Pa) to 6 (3 kPa). The
// monotonicity asserted is that of the detector on real DEM profiles, whatever the thresholds.
// Three runs of ~2e7 particle-steps each, ~15 s apiece on one core.
#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "app/config/case.hpp"
#include "app/run/run_case.hpp"
#include "app/cli/transition_command.hpp"
#include "tests/case_test_util.hpp"

namespace fz::coupling {
namespace {

using test::TempDir;
using json = nlohmann::json;

std::string plug_column_case(double pressure) {
  return "[run]\nduration = 1.0\ndt = 4e-5\nprogress_interval = 0.5\n"
         "[contact]\nstiffness = 375\nrestitution = 0.5\nfriction = 0.29\n"
         "[particles]\ncount = 2900\ndiameter = 0.003\ndensity = 945\n"
         "[kinematics]\nrpm = 100.0\n"
         "[output]\nobserve_every_deg = 12\naverage_start_fraction = 0.5\nflow_section_LD = 1.0\n"
         "across_LD = 1.0\nsnapshot_every_turns = 0\nplots = false\n" +
         test::seed_channel_coupled(0.1524, pressure, 40.0) +
         "[coupling]\nmode = \"one_way\"\nwindows = 2\nwindow_revolutions = 0.25\n"
         "criteria = \"bulk\"\nmin_packing = 0.4\nmin_coordination = 4.5\n"
         "sustain_length = 0.0127\n";
}

struct Located {
  std::filesystem::path dir;
  double pressure = 0;
  std::optional<double> x_LD;  // nullopt: none inside the DEM domain
  double uncertainty_LD = 0;
  double max_coordination = 0;
};

Located locate(const TempDir& tmp, double pressure) {
  const std::string name = std::string("p").append(std::to_string(static_cast<int>(pressure)));
  const auto file = tmp.write(name + ".toml", plug_column_case(pressure));
  RunOptions opt;
  opt.out_dir = tmp.path() / name;
  opt.threads = 1;
  opt.case_path = file.string();
  const int rc = run_case(Case::load(file), opt);
  EXPECT_EQ(rc, 0) << "back pressure " << pressure << " Pa";
  std::ifstream in(opt.out_dir / "summary.json");
  const json s = json::parse(in);
  Located l;
  l.dir = opt.out_dir;
  l.pressure = pressure;
  if (s["transition_location_LD"].is_number()) {
    l.x_LD = s["transition_location_LD"].get<double>();
    l.uncertainty_LD = s["transition_uncertainty_LD"].get<double>();
  }
  l.max_coordination = s["coupling"]["transition"]["max_coordination"].get<double>();
  return l;
}

TEST(TransitionMonotonicity, HigherBackPressureNeverMovesThePlugDownstream) {
  TempDir tmp;
  std::vector<Located> runs;
  for (double p : {300.0, 1000.0, 3000.0}) runs.push_back(locate(tmp, p));
  for (const auto& r : runs)
    std::cout << "  back pressure " << r.pressure << " Pa: transition "
              << (r.x_LD ? std::to_string(*r.x_LD) + " +- " + std::to_string(r.uncertainty_LD) +
                               " L/D"
                         : std::string("none"))
              << ", largest coordination " << r.max_coordination << "\n";

  // Not vacuous: the highest pressure forms a plug inside the DEM domain, and the compaction
  // (the largest coordination reached) grows with the pressure.
  ASSERT_TRUE(runs.back().x_LD.has_value()) << "no plug at 3 kPa";
  EXPECT_GT(runs[2].max_coordination, runs[0].max_coordination + 0.5);
  // The pairwise comparison below skips pairs whose lower pressure found none: it compares two
  // locations only if at least two runs found a plug.
  const auto found = std::count_if(runs.begin(), runs.end(), [](const Located& r) { return r.x_LD.has_value(); });
  ASSERT_GE(found, 2) << "fewer than two runs found a plug: nothing to compare";
  // A plug where none formed downstream is not allowed either: once found, it stays found.
  for (std::size_t i = 0; i < runs.size(); ++i)
    for (std::size_t j = i + 1; j < runs.size(); ++j) {
      if (!runs[i].x_LD) continue;  // none at the lower pressure: anything is upstream of it
      ASSERT_TRUE(runs[j].x_LD.has_value())
          << runs[i].pressure << " Pa found a plug, " << runs[j].pressure << " Pa none";
      EXPECT_LE(*runs[j].x_LD, *runs[i].x_LD + runs[i].uncertainty_LD + runs[j].uncertainty_LD)
          << runs[j].pressure << " Pa puts the transition downstream of " << runs[i].pressure
          << " Pa beyond their uncertainties";
    }

  // `feedzone transition` on the finished runs: the same criteria give the run's own answer from
  // what results.h5 and the checkpoint keep; a stricter coordination finds no plug anywhere.
  for (const auto& r : runs) {
    const auto same = redetect_transitions({r.dir}, {});
    ASSERT_EQ(same.size(), 1u);
    EXPECT_EQ(same[0].result.found, r.x_LD.has_value()) << r.pressure;
    if (r.x_LD) {
      EXPECT_NEAR(same[0].result.x_over_d, *r.x_LD, 1e-12) << r.pressure;
      EXPECT_NEAR(same[0].result.uncertainty_x_over_d, r.uncertainty_LD, 1e-12) << r.pressure;
    }
    EXPECT_NEAR(same[0].result.max_coordination, r.max_coordination, 1e-12);
    const auto strict = redetect_transitions({r.dir}, {"coupling.min_coordination=7"});
    EXPECT_FALSE(strict[0].result.found) << r.pressure;
  }
  EXPECT_THROW(redetect_transitions({runs[0].dir}, {"contact.friction=0.5"}), InputError);
}

}  // namespace
}  // namespace fz::coupling
