// DIR/log.txt of `feedzone run` (app/output/run_log.hpp): a run's log holds its header, its
// warnings and exactly the lines it printed, its result: lines among them; a refused run writes
// none.
#include <gtest/gtest.h>

#include <sstream>

#include "tests/case_test_util.hpp"

namespace fz::coupling {
namespace {

using test::TempDir;

TEST(RunLog, ARunsLogHoldsTheResultLinesItPrinted) {
  TempDir tmp;
  tmp.write("p.toml",
            "[run]\nduration = 0.04\ndt = 2e-5\n[contact]\nstiffness = 375\nrestitution = 0.5\n"
            "[particles]\ncount = 100\ndiameter = 0.003\ndensity = 945\n[kinematics]\nrpm = 100\n"
            "[output]\nplots = false\nobserve_every_deg = 3\nflow_section_LD = 1.0\n"
            "across_LD = 1.0\n[barrel]\ndiameter = 0.0508\n[screw]\nchannel_depth = 0.01016\n"
            "lead = 0.0508\nflight_thickness = 0.00508\n[periodic]\nlength = 0.1016\n");
  const auto r = test::run_feedzone(tmp, "run p.toml --out run --threads 1");
  ASSERT_EQ(r.code, 0) << r.err;
  const std::string log = test::slurp(tmp.path() / "run" / "log.txt");
  // Every stdout line and every stderr line is in the log.
  std::size_t results = 0;
  for (const std::string* stream : {&r.out, &r.err}) {
    std::stringstream in(*stream);
    for (std::string line; std::getline(in, line);) {
      if (line.empty()) continue;
      EXPECT_NE(log.find(line + "\n"), std::string::npos) << "missing from log.txt: " << line;
      results += line.rfind("result: ", 0) == 0;
    }
  }
  EXPECT_EQ(results, 1u) << r.out;
  EXPECT_NE(log.find("result: output "), std::string::npos) << log;
  EXPECT_EQ(log.find("feedzone "), 0u) << log;  // the header comes first
  EXPECT_EQ(log.size(), r.out.size() + r.err.size());  // nothing else, nothing lost
  // A refused run (the folder exists now) writes nothing: the log stays the first run's.
  const auto again = test::run_feedzone(tmp, "run p.toml --out run --threads 1");
  EXPECT_EQ(again.code, 2);
  EXPECT_EQ(test::slurp(tmp.path() / "run" / "log.txt"), log);
}

}  // namespace
}  // namespace fz::coupling
