// Exact restart of `granrt dem` (checkpoints, dem_run.hpp step 5): on the tiny case (dem_cli_support.hpp,
// dt = 6e-6 s), a run to 2T = 0.018 s (3000 steps, re-sorts every 500 steps, list rebuilds
// and periodic wraps in between) and a run to T = 0.009 s followed by `--restart` from its
// final checkpoint to 2T (into a new run directory) must end bit-identical:
//   - every row of timeseries.csv character for character, except the wall-clock
//     columns particle_steps_per_s and wall_s;
//   - the final engine state in the last checkpoint (positions, velocities, angular
//     velocities, forces, floor springs, pair list, contact springs, counters) compared
//     as raw doubles/integers with ==;
//   - the layer statistics in data.h5 (mean-square displacements need the displacement
//     reference carried through the checkpoint);
//   - the per-cell species drift of the first interval after the restart (the same reference).
// The same for each contact sub-model (Hertz normal law; tangential law without history). A
// restart with a changed physical key is refused (exit 2, the key named), the contact law
// (dem.contact.*) among them.
#include <gtest/gtest.h>

#include <filesystem>

#include "dem_cli_support.hpp"
#include "granrt/checkpoint.hpp"
#include "granrt/h5_file.hpp"

namespace fs = std::filesystem;
using demtest::csv_cells;
using demtest::newest_checkpoint;
using demtest::run_granrt;
using demtest::tiny_case;
using testsupport::slurp;
using testsupport::spit;
using testsupport::TempDir;

namespace {

const double kT = 0.009, kOut = 0.003;

void expect_same_datasets(const std::string& a, const std::string& b, const std::vector<std::string>& doubles,
                          const std::vector<std::string>& ints) {
  granrt::H5File fa(a, granrt::H5File::Mode::Read), fb(b, granrt::H5File::Mode::Read);
  for (const auto& n : doubles) {
    const auto va = fa.read(n), vb = fb.read(n);
    ASSERT_EQ(va.size(), vb.size()) << n;
    std::size_t differ = 0;
    for (std::size_t i = 0; i < va.size(); ++i)
      if (!(va[i] == vb[i])) ++differ;
    EXPECT_EQ(differ, 0u) << n << ": " << differ << " of " << va.size() << " values differ";
  }
  for (const auto& n : ints) EXPECT_EQ(fa.read_int64(n), fb.read_int64(n)) << n;
}

// The whole comparison, for the contact law that `sets` (--set KEY=VALUE, applied to all three runs) selects.
void expect_restart_bit_identical(const std::vector<std::string>& sets) {
  TempDir tmp;
  spit(tmp / "full.toml", tiny_case(2 * kT, kOut));
  spit(tmp / "half.toml", tiny_case(kT, kOut));
  auto args = [&](std::vector<std::string> a) {
    for (const auto& kv : sets) a.insert(a.end(), {"--set", kv});
    return a;
  };
  const auto full = run_granrt(tmp.path(), args({"dem", "full.toml", "--out", "full", "--quiet"}));
  ASSERT_EQ(full.status, 0) << full.err;
  const auto half = run_granrt(tmp.path(), args({"dem", "half.toml", "--out", "half", "--quiet"}));
  ASSERT_EQ(half.status, 0) << half.err;
  const std::string ck = newest_checkpoint(tmp / "half");
  ASSERT_FALSE(ck.empty());
  // The restart extends run.t_end (allowed) and continues into a new directory.
  const auto rest = run_granrt(tmp.path(), args({"dem", "full.toml", "--restart", ck, "--out", "rest", "--quiet"}));
  ASSERT_EQ(rest.status, 0) << rest.err;

  const auto a = csv_cells(slurp(tmp / "full/timeseries.csv"));
  const auto b = csv_cells(slurp(tmp / "rest/timeseries.csv"));
  ASSERT_EQ(a.size(), b.size());
  ASSERT_EQ(a.size(), 1u + 7u);  // header + t = 0, 0.003, ..., 0.018
  ASSERT_EQ(a.front(), b.front());
  std::vector<bool> wall(a.front().size(), false);
  for (std::size_t j = 0; j < a.front().size(); ++j)
    wall[j] = a.front()[j] == "wall_s" || a.front()[j] == "particle_steps_per_s";
  for (std::size_t r = 1; r < a.size(); ++r) {
    ASSERT_EQ(a[r].size(), b[r].size());
    for (std::size_t j = 0; j < a[r].size(); ++j)
      if (!wall[j]) {
        EXPECT_EQ(a[r][j], b[r][j]) << "row " << r << " column " << a.front()[j];
      }
  }
  std::printf("[restart] last row: %s ... (%zu columns compared per row)\n", [&] {
    std::string s;
    for (std::size_t j = 0; j < 6; ++j) s += a.back()[j] + " ";
    return s;
  }().c_str(), a.front().size() - 2);

  const std::string fa = newest_checkpoint(tmp / "full"), fb = newest_checkpoint(tmp / "rest");
  ASSERT_EQ(fs::path(fa).filename(), fs::path(fb).filename());  // same final step
  std::vector<std::string> doubles, ints = {"/state/particles/id", "/state/particles/image_x",
                                            "/state/particles/image_y", "/state/counters"};
  for (const char* n : {"x", "y", "z", "vx", "vy", "vz", "wx", "wy", "wz", "fx", "fy", "fz", "tx", "ty", "tz", "hwx",
                        "hwy", "hwz", "x0", "y0", "z0", "radius"})
    doubles.push_back(std::string("/state/particles/") + n);
  for (const char* n : {"xi_x", "xi_y", "xi_z"}) doubles.push_back(std::string("/state/pairs/") + n);
  expect_same_datasets(fa, fb, doubles, ints);
  {
    granrt::H5File f1(fa, granrt::H5File::Mode::Read), f2(fb, granrt::H5File::Mode::Read);
    EXPECT_EQ(f1.read_int("/state/pairs/first"), f2.read_int("/state/pairs/first"));
    EXPECT_EQ(f1.read_int("/state/pairs/second"), f2.read_int("/state/pairs/second"));
    EXPECT_EQ(f1.read_int("/state/particles/species"), f2.read_int("/state/particles/species"));
  }
  expect_same_datasets(tmp / "full/data.h5", tmp / "rest/data.h5",
                       {"/layers/t", "/layers/all/msd_x", "/layers/all/msd_z", "/layers/large/dz_mean",
                        "/layers/all/p", "/layers/all/tau", "/spacetime/c_bar"},
                       {});
  // The first output after the restart (t = T + kOut) is the restarted run's first field snapshot.
  {
    granrt::H5File f1(tmp / "full/fields/000004.h5", granrt::H5File::Mode::Read),
        f2(tmp / "rest/fields/000000.h5", granrt::H5File::Mode::Read);
    EXPECT_EQ(f1.read_double_attribute("/", "time"), f2.read_double_attribute("/", "time"));
  }
  expect_same_datasets(tmp / "full/fields/000004.h5", tmp / "rest/fields/000000.h5",
                       {"/w_large", "/w_small", "/n_large", "/n_small", "/c"}, {});
}

}  // namespace

TEST(DemRestart, RunToTwoTEqualsRunToTPlusRestart) { expect_restart_bit_identical({}); }

// The other contact sub-models (dem/contact/): Hertz's overlap-dependent stiffness and damping,
// and the tangential law without springs (nothing of the pair history to carry).
TEST(DemRestart, HertzNormalLawRestartsBitIdentical) { expect_restart_bit_identical({"dem.contact.normal=hertz"}); }
TEST(DemRestart, NoHistoryTangentialLawRestartsBitIdentical) {
  expect_restart_bit_identical({"dem.contact.tangential=linear_nohistory", "dem.tangential_damping=0.5"});
}

TEST(DemRestart, ChangedPhysicsIsRefusedBeforeWriting) {
  TempDir tmp;
  spit(tmp / "half.toml", tiny_case(kOut, kOut));
  ASSERT_EQ(run_granrt(tmp.path(), {"dem", "half.toml", "--out", "half", "--quiet"}).status, 0);
  const std::string ck = newest_checkpoint(tmp / "half");
  const auto r = run_granrt(tmp.path(), {"dem", "half.toml", "--set", "geometry.theta_deg=24", "--restart", ck,
                                         "--out", "rest", "--quiet"});
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_NE(r.err.find("geometry.theta_deg"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(tmp / "rest"));
  // The contact law is part of the checkpoint's resolved case: another law is refused too.
  // (linear_nohistory needs tangential damping: that key differs too, the law's must be named.)
  for (const std::string key : {"dem.contact.normal", "dem.contact.tangential"}) {
    const bool nohistory = key == "dem.contact.tangential";
    const auto q = run_granrt(tmp.path(), {"dem", "half.toml", "--set", key + (nohistory ? "=linear_nohistory" : "=hertz"),
                                           "--set", std::string("dem.tangential_damping=") + (nohistory ? "0.5" : "0"),
                                           "--restart", ck, "--out", "rest", "--quiet"});
    EXPECT_EQ(q.status, 2) << q.err;
    EXPECT_NE(q.err.find(key), std::string::npos) << q.err;
    EXPECT_FALSE(fs::exists(tmp / "rest"));
  }
}

// The DEM never reads continuum.*, stability.* or map.* (granrt::keys_unread_by): a restart may
// change them (e.g. a case that later switched to continuum.calibration = "study"), while a
// continuum restart must still refuse the same change.
TEST(DemRestart, KeysTheDemDoesNotReadMayChange) {
  EXPECT_TRUE(granrt::restart_may_change("continuum.calibration", "dem"));
  EXPECT_TRUE(granrt::restart_may_change("stability.modes", "dem"));
  EXPECT_FALSE(granrt::restart_may_change("continuum.calibration", "continuum"));
  EXPECT_FALSE(granrt::restart_may_change("dem.contact_time", "dem"));
  TempDir tmp;
  spit(tmp / "half.toml", tiny_case(kOut, kOut));
  ASSERT_EQ(run_granrt(tmp.path(), {"dem", "half.toml", "--out", "half", "--quiet"}).status, 0);
  const std::string ck = newest_checkpoint(tmp / "half");
  const auto r = run_granrt(tmp.path(), {"dem", "half.toml", "--set", "continuum.calibration=study", "--set",
                                         "run.t_end=0.006", "--restart", ck, "--out", "rest", "--quiet"});
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_TRUE(fs::exists(fs::path(tmp / "rest") / "summary.json"));
}
