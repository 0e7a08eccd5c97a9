// A checkpoint that reads as HDF5 but whose content cannot be a state is refused by name: a
// particle of radius <= 0, a ledger that does not balance (inserted != in the file + discharged),
// a wall contact on a wall the file does not have, another format version. Each file is a real
// checkpoint of a small box run with the one field changed (written with write_checkpoint, or the
// version attribute overwritten in place), so that only that check can be what refuses it; one
// goes through the feedzone binary (exit 2, the file named, no output folder).
#include <fmt/format.h>
#include <gtest/gtest.h>
#include <hdf5.h>

#include <fstream>

#include "app/config/case.hpp"
#include "app/output/checkpoint.hpp"
#include "app/run/run_case.hpp"
#include "tests/case_test_util.hpp"

namespace fz::coupling {
namespace {

namespace fs = std::filesystem;
using test::TempDir;

struct Good {
  fs::path case_file, file;
  CheckpointData data;
};

Good good_checkpoint(const TempDir& tmp) {
  Good g;
  g.case_file = tmp.write("box.toml", test::thrown_box_case(0.015));  // 1,500 steps
  RunOptions opt;
  opt.out_dir = tmp.path() / "good";
  opt.threads = 1;
  opt.case_path = g.case_file.string();
  EXPECT_EQ(run_case(Case::load(g.case_file), opt), 0);
  g.file = opt.out_dir / "checkpoint.h5";
  g.data = read_checkpoint(g.file);
  return g;
}

// read_checkpoint refuses `file` with a message that starts with the file and contains `what`.
void expect_refused(const fs::path& file, const std::string& what) {
  try {
    read_checkpoint(file);
    ADD_FAILURE() << file << " was read";
  } catch (const CheckpointError& e) {
    const std::string m = e.what();
    EXPECT_EQ(m.rfind(file.string() + ": ", 0), 0u) << m;
    EXPECT_NE(m.find(what), std::string::npos) << "expected '" << what << "' in\n" << m;
  }
}

TEST(CheckpointRefusals, AnUnchangedCopyReadsBackAndEachBrokenFieldIsNamed) {
  TempDir tmp;
  const Good g = good_checkpoint(tmp);
  const dem::SystemState& st = g.data.state;
  ASSERT_EQ(st.id.size(), 300u);
  ASSERT_EQ(st.wall_angle.size(), 5u);
  ASSERT_GT(st.contacts.wall_index.size(), 0u) << "no wall contacts to break";

  // Control: the state written again as it is reads back (so what refuses below is the change).
  const fs::path same = tmp.path() / "same.h5";
  write_checkpoint(same, st, g.data.meta);
  EXPECT_EQ(read_checkpoint(same).state.x, st.x);

  // Radius <= 0 (and a negative radius) of one pellet.
  for (const double r : {0.0, -1.5e-3}) {
    dem::SystemState s = st;
    s.radius[17] = r;
    const fs::path f = tmp.path() / fmt::format("radius{}.h5", r < 0 ? "_negative" : "_zero");
    write_checkpoint(f, s, g.data.meta);
    expect_refused(f, fmt::format("particle {} (row 17) has radius {} m", s.id[17], r));
  }
  // Unbalanced ledger: one more inserted than the file holds plus what was discharged.
  {
    dem::SystemState s = st;
    s.inserted += 1;
    const fs::path f = tmp.path() / "ledger.h5";
    write_checkpoint(f, s, g.data.meta);
    expect_refused(f, "the ledger does not balance: 301 inserted, 300 in the file, 0 discharged");
  }
  // A wall contact on wall 5 of a file with walls 0-4.
  {
    dem::SystemState s = st;
    s.contacts.wall_index[0] = 5;
    const fs::path f = tmp.path() / "wall.h5";
    write_checkpoint(f, s, g.data.meta);
    expect_refused(f, "/contacts/walls/wall[0] = 5 but the file has 5 walls");
  }
  // Another format version: the attribute overwritten in a copy of the good file.
  {
    const fs::path f = tmp.path() / "version.h5";
    fs::copy_file(g.file, f);
    const hid_t file = H5Fopen(f.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
    ASSERT_GE(file, 0);
    const hid_t a = H5Aopen(file, "format_version", H5P_DEFAULT);
    ASSERT_GE(a, 0);
    const std::int64_t v = kCheckpointFormatVersion + 1;
    EXPECT_GE(H5Awrite(a, H5T_NATIVE_INT64, &v), 0);
    H5Aclose(a);
    H5Fclose(file);
    expect_refused(f, fmt::format("format_version {} (this feedzone reads version {})", v,
                                  kCheckpointFormatVersion));
  }
}

TEST(CheckpointRefusals, TheProgramRefusesABrokenFileWithExitTwoBeforeWritingAnything) {
  TempDir tmp;
  const Good g = good_checkpoint(tmp);
  dem::SystemState s = g.data.state;
  s.radius[0] = 0;
  write_checkpoint(tmp.path() / "bad.h5", s, g.data.meta);
  const test::ProgramResult r =
      test::run_feedzone(tmp, "run box.toml --from bad.h5 --out out --threads 1");
  EXPECT_EQ(r.code, 2) << r.err;
  const std::string& err = r.err;
  EXPECT_NE(err.find("feedzone: error: bad.h5: "), std::string::npos) << err;
  EXPECT_NE(err.find("has radius 0 m"), std::string::npos) << err;
  EXPECT_FALSE(fs::exists(tmp.path() / "out"));
  EXPECT_FALSE(fs::exists(tmp.path() / "out.partial"));
}

}  // namespace
}  // namespace fz::coupling
