// DIR/log.txt (app/output/run_log.hpp): what a run printed, beside its results. The copy keeps
// what went to stdout and stderr in order, a progress line redrawn in place only in its last
// state; a resumed run's log follows; a folder that does not exist gets none.
#include <gtest/gtest.h>

#include <cstdio>

#include "app/output/run_log.hpp"
#include "tests/case_test_util.hpp"

namespace fz::coupling {
namespace {

using test::TempDir;

TEST(RunLog, KeepsBothStreamsAndTheLastStateOfARedrawnLine) {
  TempDir tmp;
  {
    RunLog log;
    std::printf("header\n");
    std::fprintf(stderr, "  t = 0.1 s\r  t = 0.2 s\x1b[K\r  t = 0.3 s\x1b[K\n");
    std::printf("result: 42\n");
    std::fprintf(stderr, "feedzone: warning: w\n");
    log.keep(tmp.path());
  }
  EXPECT_EQ(test::slurp(tmp.path() / "log.txt"),
            "header\n  t = 0.3 s\nresult: 42\nfeedzone: warning: w\n");
  // A second run into the same folder (a resume) appends; a folder that does not exist gets none.
  {
    RunLog log;
    std::printf("resumed\n");
    log.keep(tmp.path());
    RunLog none;
    std::printf("x\n");
    none.keep(tmp.path() / "missing");
  }
  EXPECT_EQ(test::slurp(tmp.path() / "log.txt"),
            "header\n  t = 0.3 s\nresult: 42\nfeedzone: warning: w\nresumed\n");
  EXPECT_FALSE(std::filesystem::exists(tmp.path() / "missing"));
}

}  // namespace
}  // namespace fz::coupling
