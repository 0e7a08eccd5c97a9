// A snapshot's per-pellet coordination is read from the contact record of its own step, whatever
// the snapshot cadence against the observations'. Before, a snapshot one step after an
// observation step read zero for every pellet (run 5 of the seed's Table 3: 19 of 34 snapshots).
// Checked against a brute-force count on the snapshot's own positions (the end of the step, where
// velocity Verlet evaluates the forces): a pellet's coordination counts the pellets and walls
// that push on it (F_n > 0), so it is its overlapping pellets plus at most three wall contacts
// (barrel, root, one flight face), less the few overlapping pairs that separate fast enough for
// the dashpot to cancel the spring (with the linear law, 3-5 % of the pellets here). Needs
// /usr/bin/python3 with h5py and numpy.
#include <gtest/gtest.h>

#include <cstdlib>
#include <string>

#include "tests/case_test_util.hpp"

namespace fz::coupling {
namespace {

using test::TempDir;

TEST(SnapshotCoordination, EverySnapshotCountsTheContactsOfItsOwnStep) {
  if (std::system("/usr/bin/python3 -c 'import h5py, numpy' 2>/dev/null") != 0)
    GTEST_SKIP() << "/usr/bin/python3 has no h5py/numpy";
  TempDir tmp;
  // 1,000 pellets lattice-filled into two leads of the seed channel at 100 rpm for 0.3 s; snapshots
  // every 0.07 turns (25.2 deg) against observations every 12 deg: most snapshot steps are not
  // observation steps.
  tmp.write("case.toml",
            "[run]\nduration = 0.3\ndt = 4e-5\nprogress_interval = 0.3\n"
            "[contact]\nlaw = \"linear\"\nstiffness = 375\nrestitution = 0.5\nfriction = 0.29\n"
            "[particles]\ndiameter = 0.003\ndensity = 945\n"
            "[kinematics]\nrpm = 100.0\n"
            "[fill]\nmethod = \"lattice\"\ndegree_of_fill = 0.5\nsettle_time = 0.02\n"
            "[barrel]\ndiameter = 0.0508\nfriction = 0.28\n"
            "[screw]\nchannel_depth = 0.01016\nlead = 0.0508\nflight_thickness = 0.00508\n"
            "length = 0.1016\nfriction = 0.25\n"
            "[discharge]\ntype = \"open\"\n"
            "[output]\nobserve_every_deg = 12\nflow_section_LD = 1.0\nacross_LD = 1.0\n"
            "snapshot_every_turns = 0.07\nplots = false\n");
  const auto r = test::run_feedzone(tmp, "run case.toml --threads 1 --out out");
  ASSERT_EQ(r.code, 0) << r.err;
  tmp.write("check.py", R"(
import glob, sys
import h5py, numpy as np
files = sorted(glob.glob(sys.argv[1] + "/snapshots/snapshot_*.h5"))
assert len(files) >= 7, files
for f in files:
    with h5py.File(f, "r") as h:
        x = h["pellets/position"][:]
        r = h["pellets/radius"][:]
        z = np.rint(h["pellets/coordination"][:]).astype(int)
    d = np.linalg.norm(x[:, None, :] - x[None, :, :], axis=2)
    touch = d < (r[:, None] + r[None, :])
    np.fill_diagonal(touch, False)
    pairs = touch.sum(axis=1)
    walls = z - pairs
    short = (walls < 0).mean()
    print(f.split("/")[-1], len(z), "pellets: mean coordination", round(z.mean(), 3),
          "overlapping pellets", round(pairs.mean(), 3), "short of them", round(short, 4))
    assert pairs.mean() > 1.0, f + ": the bed hardly touches itself"
    assert short < 0.08, f + ": too many pellets count fewer contacts than the pellets they overlap"
    assert z.mean() > 0.95 * pairs.mean(), f + ": the coordination misses the pellets' contacts"
    assert walls.max() <= 3, f + ": more than three wall contacts"
    assert (walls > 0).mean() > 0.2, f + ": hardly any wall contact in a channel bed"
print("ok", len(files), "snapshots")
)");
  const std::string cmd = "/usr/bin/python3 '" + (tmp.path() / "check.py").string() + "' '" +
                          (tmp.path() / "out").string() + "' > '" +
                          (tmp.path() / "check.txt").string() + "' 2>&1";
  EXPECT_EQ(std::system(cmd.c_str()), 0) << test::slurp(tmp.path() / "check.txt");
}

}  // namespace
}  // namespace fz::coupling
