// A continuum run started from another run's field snapshot (initial.kind = "fields",
// continuum/transport/initial_condition.hpp): the state is carried over exactly, the run starts at the
// snapshot's time and continues the source run to the integrator's tolerance; on another grid
// the amount of large grains is the source's; bad snapshots are refused with exit 2.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

#include "granrt/h5_file.hpp"
#include "granrt/timeseries.hpp"

#include "continuum_cli_support.hpp"

namespace fs = std::filesystem;
using continuum_cli::read_series;
using continuum_cli::run_granrt;

namespace {

const std::string kCase = std::string(GRANRT_SOURCE_DIR) + "/cases/self_induced_H20_R1.5.toml";
const std::string kQuiet = " --set run.progress_interval_s=0 --set run.checkpoint_wall_s=0 --set run.output_interval=1";

fs::path snapshot_at(const fs::path& run, double t) {
  for (const auto& e : fs::directory_iterator(run / "fields")) {
    granrt::H5File f(e.path().string(), granrt::H5File::Mode::Read);
    if (std::fabs(f.read_double_attribute("/", "time") - t) < 1e-9) return e.path();
  }
  return {};
}

double column(const granrt::TimeSeries& s, size_t row, const std::string& name) {
  for (size_t j = 0; j < s.columns().size(); ++j)
    if (s.columns()[j] == name) return s.row(row)[j];
  ADD_FAILURE() << "no column " << name;
  return NAN;
}

class ContinuumFromFields : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    base_ = continuum_cli::scratch("granrt_test_continuum_from_fields");
    fs::remove_all(base_);
    // The source: 12 s of the flagship case on a coarse grid, seeded strongly so that the
    // lateral structure is well above round-off when the second run takes over.
    source_ok_ = run_granrt("'" + kCase + "' --set continuum.nx=32 --set continuum.nz=16 --set initial.noise=0.05" +
                            kQuiet + " --set run.t_end=12 --out '" + (base_ / "source").string() + "'") == 0;
  }
  static void TearDownTestSuite() { fs::remove_all(base_); }
  static fs::path base_;
  static bool source_ok_;
};
fs::path ContinuumFromFields::base_;
bool ContinuumFromFields::source_ok_ = false;

// `granrt continuum` started from the source's snapshot at 6 s: "GRID" settings, t_end, extra --set.
int run_from_snapshot(const fs::path& snap, const std::string& grid, double t_end, const fs::path& out,
                      const std::string& extra = "") {
  return run_granrt("'" + kCase + "' " + grid + " --set initial.kind=fields --set initial.fields_file='" + snap.string() +
                    "'" + kQuiet + " --set run.t_end=" + std::to_string(t_end) + extra + " --out '" + out.string() + "'");
}
const std::string kCoarse = "--set continuum.nx=32 --set continuum.nz=16";

TEST_F(ContinuumFromFields, ContinuesTheSourceRunFromItsSnapshot) {
  ASSERT_TRUE(source_ok_);
  const fs::path snap = snapshot_at(base_ / "source", 6.0);
  ASSERT_FALSE(snap.empty());
  const fs::path out = base_ / "continued";
  ASSERT_EQ(run_from_snapshot(snap, kCoarse, 12, out), 0);
  const auto a = read_series(base_ / "source"), b = read_series(out);
  // The second run starts at the snapshot's time with the source's state (the same grid: the
  // map is the identity): SI and the lateral rms agree to round-off.
  ASSERT_EQ(b.rows(), 7u);
  EXPECT_NEAR(b.row(0)[0], 6.0, 1e-12);
  EXPECT_NEAR(column(b, 0, "si"), column(a, 6, "si"), 1e-12);
  EXPECT_NEAR(column(b, 0, "lateral_rms"), column(a, 6, "lateral_rms"), 1e-12);
  // It then continues the source run; the two differ by the integrator's error (a fresh step
  // history against the continuing one), which its relative tolerance (continuum.rtol = 1e-4)
  // bounds, far below the change of the state over the 6 s (SI moves by ~0.2).
  const size_t last = b.rows() - 1;
  const double rtol = 1e-4;
  EXPECT_NEAR(column(b, last, "si"), column(a, 12, "si"), rtol * column(a, 12, "si"));
  EXPECT_NEAR(column(b, last, "lateral_rms"), column(a, 12, "lateral_rms"), rtol * column(a, 12, "lateral_rms"));
  EXPECT_GT(std::fabs(column(a, 12, "si") - column(a, 6, "si")), 0.05);
}

// `granrt compare` treats a run started from another run's state as that run's case: the
// differing initial.* keys say where it started; a physical difference is still refused.
TEST_F(ContinuumFromFields, CompareAcceptsTheStartAndRefusesAnotherCase) {
  ASSERT_TRUE(source_ok_);
  const fs::path snap = snapshot_at(base_ / "source", 6.0);
  ASSERT_FALSE(snap.empty());
  ASSERT_EQ(run_from_snapshot(snap, kCoarse, 8, base_ / "same"), 0);
  ASSERT_EQ(run_from_snapshot(snap, kCoarse, 8, base_ / "other", " --set material.density_ratio=1.25"), 0);
  auto compare = [&](const std::string& a, const std::string& b, const std::string& out) {
    const std::string cmd = std::string("GRANRT_PLOT_SCRIPT=/nonexistent '") + GRANRT_BINARY + "' compare '" +
                            (base_ / a).string() + "' '" + (base_ / b).string() + "' --out '" + (base_ / out).string() +
                            "' > '" + (base_ / (out + ".log")).string() + "' 2>&1";
    const int st = std::system(cmd.c_str());
    return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  };
  EXPECT_EQ(compare("source", "same", "cmp_same"), 0);
  EXPECT_EQ(compare("same", "source", "cmp_same_reversed"), 0);
  EXPECT_EQ(compare("source", "other", "cmp_other"), 2);
  std::ifstream log(base_ / "cmp_other.log");
  const std::string text((std::istreambuf_iterator<char>(log)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("material.density_ratio"), std::string::npos) << text;
}

TEST_F(ContinuumFromFields, OnAFinerGridCarriesTheSourcesLargeGrains) {
  ASSERT_TRUE(source_ok_);
  const fs::path snap = snapshot_at(base_ / "source", 6.0);
  ASSERT_FALSE(snap.empty());
  const fs::path out = base_ / "finer";
  ASSERT_EQ(run_from_snapshot(snap, "--set continuum.nx=64 --set continuum.nz=32", 7, out), 0);
  granrt::H5File src(snap.string(), granrt::H5File::Mode::Read);
  double mean_src = 0;
  for (double x : src.read("/c")) mean_src += x / (32.0 * 16.0);
  const fs::path first = snapshot_at(out, 6.0);
  ASSERT_FALSE(first.empty());
  granrt::H5File dst(first.string(), granrt::H5File::Mode::Read);
  double mean_dst = 0;
  for (double x : dst.read("/c")) mean_dst += x / (64.0 * 32.0);
  EXPECT_NEAR(mean_dst, mean_src, 1e-12);
  // The depth structure is the source's to the coarse grid's resolution.
  const auto a = read_series(base_ / "source"), b = read_series(out);
  EXPECT_NEAR(column(b, 0, "si"), column(a, 6, "si"), 0.02);
}

TEST_F(ContinuumFromFields, BadSnapshotsAreRefusedWithExit2) {
  ASSERT_TRUE(source_ok_);
  const std::string grid = " --set continuum.nx=32 --set continuum.nz=16" + kQuiet + " --set run.t_end=7";
  const std::string o = " --out '" + (base_ / "bad").string() + "'";
  // No file named, or a file named without kind = fields.
  EXPECT_EQ(run_granrt("'" + kCase + "' --set initial.kind=fields" + grid + o), 2);
  const fs::path snap = snapshot_at(base_ / "source", 6.0);
  EXPECT_EQ(run_granrt("'" + kCase + "' --set initial.fields_file='" + snap.string() + "'" + grid + o), 2);
  // A missing file; a file that is not a snapshot of a run; a run of another width.
  EXPECT_EQ(run_granrt("'" + kCase + "' --set initial.kind=fields --set initial.fields_file=/nonexistent.h5" + grid + o), 2);
  EXPECT_EQ(run_granrt("'" + kCase + "' --set initial.kind=fields --set initial.fields_file='" +
                       (base_ / "source" / "data.h5").string() + "'" + grid + o),
            2);
  EXPECT_EQ(run_granrt("'" + kCase + "' --set geometry.W=60 --set initial.kind=fields --set initial.fields_file='" +
                       snap.string() + "'" + grid + o),
            2);
  EXPECT_FALSE(fs::exists(base_ / "bad" / "summary.json"));
  // The DEM cannot start from fields.
  const std::string dem = std::string("GRANRT_PLOT_SCRIPT=/nonexistent '") + GRANRT_BINARY + "' dem '" + kCase +
                          "' --set initial.kind=fields --set initial.fields_file='" + snap.string() + "' --out '" +
                          (base_ / "bad_dem").string() + "' --quiet > /dev/null 2>&1";
  const int st = std::system(dem.c_str());
  EXPECT_TRUE(WIFEXITED(st) && WEXITSTATUS(st) == 2);
}

}  // namespace
