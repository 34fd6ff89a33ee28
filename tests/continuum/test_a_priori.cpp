// The a priori test of the continuum on another run's states (continuum/drivers/a_priori_test.hpp).
// A continuum run tested against itself must give what it is: its flow is the continuum's
// Stokes response to its own c (mobility ratio 1, correlation 1) and the continuum integrated
// from its states continues it (its own rates, to the integrator's tolerance). A run whose
// recorded flow is scaled by s gives the ratio s. Bad runs are refused with exit 2.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <string>

#include "granrt/case.hpp"
#include "granrt/continuum/drivers/a_priori_test.hpp"
#include "granrt/continuum/drivers/continuum_model.hpp"
#include "granrt/diagnostics/field.hpp"
#include "granrt/diagnostics/solid_volume_map.hpp"
#include "granrt/errors.hpp"
#include "granrt/h5_file.hpp"

#include "continuum_cli_support.hpp"

namespace fs = std::filesystem;
using continuum_cli::run_granrt;
using continuum_cli::run_subcommand;

namespace {

const std::string kCase = std::string(GRANRT_SOURCE_DIR) + "/cases/self_induced_H20_R1.5.toml";
const std::string kGrid = " --set continuum.nx=32 --set continuum.nz=16";

class APriori : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    base_ = continuum_cli::scratch("granrt_test_a_priori");
    fs::remove_all(base_);
    // A source with growing rolls: 30 s of the flagship case, strongly seeded so that its
    // transverse flow is well above round-off when its snapshots (every 0.5 s from 24 s) are
    // tested; tight tolerances so that two integrations from the same state agree far below the
    // rates measured (dSI/dt ~ 0.015 1/s there).
    source_ok_ = run_granrt("'" + kCase + "'" + kGrid +
                            " --set initial.noise=0.05 --set run.t_end=30 --set run.output_interval=0.5"
                            " --set continuum.rtol=1e-7 --set continuum.atol=1e-10"
                            " --set run.progress_interval_s=0 --set run.checkpoint_wall_s=0 --out '" +
                            (base_ / "source").string() + "'") == 0;
  }
  static void TearDownTestSuite() { fs::remove_all(base_); }
  static granrt::Case source_case(const std::vector<std::string>& sets = {}) {
    return granrt::load_case((base_ / "source" / "case.resolved.toml").string(), sets);
  }
  static fs::path base_;
  static bool source_ok_;
};
fs::path APriori::base_;
bool APriori::source_ok_ = false;

// The source's snapshots from 24 s on, copied into another run directory (data.h5 and the case
// with them), each flow multiplied by `scale`.
fs::path copy_late_snapshots(const fs::path& src, const fs::path& dst, double scale) {
  fs::remove_all(dst);
  fs::create_directories(dst / "fields");
  for (const char* f : {"case.resolved.toml", "data.h5", "timeseries.csv"}) fs::copy_file(src / f, dst / f);
  for (const auto& e : fs::directory_iterator(src / "fields")) {
    granrt::H5File in(e.path().string(), granrt::H5File::Mode::Read);
    const double t = in.read_double_attribute("/", "time");
    if (t < 24 - 1e-9) continue;
    granrt::H5File f((dst / "fields" / e.path().filename()).string(), granrt::H5File::Mode::Create);
    for (const char* name : {"/c", "/phi", "/u", "/w"}) {
      std::vector<size_t> dims;
      auto v = in.read(name, &dims);
      if (name[1] == 'u' || name[1] == 'w')
        for (double& x : v) x *= scale;
      f.write(name, v, dims);
    }
    f.write_attribute("/", "time", t);
    f.close();
  }
  return dst;
}

TEST_F(APriori, AContinuumRunIsItsOwnStokesResponseAndTendency) {
  ASSERT_TRUE(source_ok_);
  const fs::path run = copy_late_snapshots(base_ / "source", base_ / "late", 1.0);
  granrt::continuum::APrioriOptions o;
  o.window_s = 2.5;
  const auto iv = granrt::continuum::a_priori_intervals(run.string(), source_case(), o, {});
  ASSERT_EQ(iv.size(), 2u);  // 24-26.5 s and 26.5-29 s (29-30 s is shorter than the window)
  for (const auto& x : iv) {
    EXPECT_EQ(x.snapshots, 6);
    ASSERT_TRUE(x.response_defined);
    // The same grid and phi = 1 (a continuum run's z is the flow depth): the sampled flow is the
    // solved one, so the ratio is 1 to the Stokes solver's tolerance (warm-started iterative
    // solves converge to ~1e-10 relative).
    EXPECT_NEAR(x.mobility_ratio, 1.0, 1e-6);
    EXPECT_LT(x.mobility_ratio_standard_error, 1e-6);
    EXPECT_NEAR(x.correlation, 1.0, 1e-9);
    EXPECT_NEAR(x.depth_ratio, 1.0, 1e-12);
    EXPECT_GT(x.psi_max_run_m2_s, 0);
    EXPECT_NEAR(x.psi_max_continuum_m2_s, x.psi_max_run_m2_s, 1e-6 * x.psi_max_run_m2_s);
    // The convective flux of the run's c by its own flow and by the continuum's is the same.
    EXPECT_NE(x.flux_run_m2_s, 0.0);
    EXPECT_NEAR(x.flux_continuum_m2_s, x.flux_run_m2_s, 1e-6 * std::fabs(x.flux_run_m2_s));
    // The continuum from the run's state continues the run: its rates are the run's to the
    // integrator's error (rtol 1e-7 on c over 2.5 s), far below the rates themselves.
    EXPECT_GT(std::fabs(x.si_rate_run), 1e-3);
    EXPECT_NEAR(x.si_rate_continuum, x.si_rate_run, 1e-3 * std::fabs(x.si_rate_run));
    EXPECT_NEAR(x.a_rate_continuum, x.a_rate_run, 1e-3 * std::fabs(x.a_rate_run) + 1e-7);
    // Without segregation the stratification is lost faster (the segregation restores it).
    EXPECT_LT(x.si_rate_no_segregation, x.si_rate_continuum);
  }
}

TEST_F(APriori, AScaledFlowGivesItsScaleAsTheMobilityRatio) {
  ASSERT_TRUE(source_ok_);
  const fs::path run = copy_late_snapshots(base_ / "source", base_ / "half", 0.5);
  granrt::continuum::APrioriOptions o;
  o.window_s = 5;
  const auto iv = granrt::continuum::a_priori_intervals(run.string(), source_case(), o, {});
  ASSERT_EQ(iv.size(), 1u);
  EXPECT_NEAR(iv[0].mobility_ratio, 0.5, 1e-6);
  EXPECT_NEAR(iv[0].flux_run_m2_s, 0.5 * iv[0].flux_continuum_m2_s, 1e-6 * std::fabs(iv[0].flux_continuum_m2_s));
  EXPECT_NEAR(iv[0].correlation, 1.0, 1e-9);
  // Stokes flow is linear in 1/eta: a continuum of a uniform viscosity three times larger moves
  // a third as fast for the same buoyancy, so the same run is three times as mobile against it.
  const fs::path same = copy_late_snapshots(base_ / "source", base_ / "same", 1.0);
  auto ratio = [&](const std::string& eta) {
    const auto x = granrt::continuum::a_priori_intervals(
        same.string(), source_case({"continuum.model.viscosity=constant", "continuum.model.viscosity_value=" + eta}), o, {});
    return x.at(0).mobility_ratio;
  };
  const double a1 = ratio("20"), a3 = ratio("60");
  EXPECT_GT(a1, 0);
  EXPECT_NEAR(a3 / a1, 3.0, 1e-5);
}

TEST_F(APriori, TheCommandWritesARunDirectory) {
  ASSERT_TRUE(source_ok_);
  const fs::path run = copy_late_snapshots(base_ / "source", base_ / "cli", 1.0);
  const fs::path out = base_ / "cli_out";
  ASSERT_EQ(run_subcommand("apriori", "'" + run.string() + "' --window 2.5 --out '" + out.string() + "'"), 0);
  for (const char* f : {"case.resolved.toml", "summary.json", "timeseries.csv", "data.h5", "data.xdmf"})
    EXPECT_TRUE(fs::is_regular_file(out / f)) << f;
  std::ifstream in(out / "summary.json");
  const std::string s((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const size_t at = s.find("\"mobility_ratio_pooled\": ");
  ASSERT_NE(at, std::string::npos) << s.substr(0, 400);
  EXPECT_NEAR(std::stod(s.substr(at + 25)), 1.0, 1e-6);
  EXPECT_NE(s.find("\"convective_flux_continuum_m2_s\""), std::string::npos);
  // Bad input: no run directory, a window longer than the run, a non-positive window, too few snapshots.
  const fs::path bad = base_ / "bad_out";
  EXPECT_EQ(run_subcommand("apriori", "'" + (base_ / "nonexistent").string() + "' --out '" + bad.string() + "'"), 2);
  EXPECT_EQ(run_subcommand("apriori", "'" + run.string() + "' --window 100 --out '" + bad.string() + "'"), 2);
  EXPECT_EQ(run_subcommand("apriori", "'" + run.string() + "' --window 0 --out '" + bad.string() + "'"), 2);
  EXPECT_EQ(run_subcommand("apriori", "'" + run.string() + "' --every -1 --out '" + bad.string() + "'"), 2);
  const fs::path few = base_ / "few";
  copy_late_snapshots(base_ / "source", few, 1.0);
  int kept = 0;
  for (const auto& e : fs::directory_iterator(few / "fields"))
    if (++kept > 2) fs::remove(e.path());
  EXPECT_EQ(run_subcommand("apriori", "'" + few.string() + "' --out '" + bad.string() + "'"), 2);
}

// Drift fields written into the late snapshots, as a DEM writes them (diagnostics/species_drift.hpp):
// 4 large and 6 small grains per cell with w_large = k w_s (1 - c), w_small = -k w_s c, w_s the
// continuum's own segregation velocity for the previous snapshot's c (the state at the start of the
// interval a snapshot's drift covers), so w_large - w_small = k w_s. The
// drift ratio is then k in every interval, in the pooled summary and in every c bin.
TEST_F(APriori, GrainsDriftingAtKTimesTheLawGiveTheDriftRatioK) {
  ASSERT_TRUE(source_ok_);
  const fs::path run = copy_late_snapshots(base_ / "source", base_ / "drift", 1.0);
  const granrt::Case c = source_case();
  granrt::continuum::ContinuumModel model(c, {});
  const double k = 0.6;
  std::vector<fs::path> files;
  for (const auto& e : fs::directory_iterator(run / "fields")) files.push_back(e.path());
  std::sort(files.begin(), files.end());  // time order
  std::vector<double> c_start;            // the previous snapshot's c: the state the grains start in
  for (const auto& path : files) {
    std::map<std::string, std::vector<double>> keep;
    std::vector<size_t> dims;
    double t = 0;
    {
      granrt::H5File in(path.string(), granrt::H5File::Mode::Read);
      for (const char* n : {"/c", "/phi", "/u", "/w"}) keep[n] = in.read(n, &dims);
      t = in.read_double_attribute("/", "time");
    }
    const auto& cv = keep["/c"];
    const std::vector<double> c0 = c_start.empty() ? cv : c_start;
    const auto ws = granrt::continuum::cell_segregation_velocity(model, c0, t);
    std::vector<double> wl(cv.size()), wsm(cv.size()), nl(cv.size(), 4.0), ns(cv.size(), 6.0);
    for (size_t q = 0; q < cv.size(); ++q) {
      wl[q] = k * ws.v[q] * (1 - c0[q]);
      wsm[q] = -k * ws.v[q] * c0[q];
    }
    granrt::H5File f(path.string(), granrt::H5File::Mode::Create);
    for (const auto& [n, v] : keep) f.write(n, v, dims);
    f.write_attribute("/", "time", t);
    f.write("/w_large", wl, dims);
    f.write("/w_small", wsm, dims);
    f.write("/n_large", nl, dims);
    f.write("/n_small", ns, dims);
    f.close();
    c_start = cv;
  }
  granrt::continuum::APrioriOptions o;
  o.window_s = 2.5;
  granrt::continuum::DriftTables tables;
  const auto iv = granrt::continuum::a_priori_intervals(run.string(), c, o, {}, true, &tables);
  ASSERT_EQ(iv.size(), 2u);
  for (const auto& x : iv) {
    ASSERT_TRUE(x.drift_defined);
    EXPECT_GT(x.drift_continuum_m_s, 0);  // the large grains rise on balance
    EXPECT_NEAR(x.drift_ratio, k, 1e-9);
    EXPECT_NEAR(x.drift_run_m_s, k * x.drift_continuum_m_s, 1e-9 * x.drift_continuum_m_s);
  }
  long cells = 0;
  for (const auto& b : tables.by_c) {
    cells += b.cells;
    if (b.cells > 0) {
      EXPECT_NEAR(b.run_mean(), k * b.continuum_mean(), 1e-9 * std::fabs(b.continuum_mean()) + 1e-15);
    }
  }
  // Every cell once per snapshot that has its start state (the first, at 24 s, has none).
  EXPECT_EQ(cells, 11L * 32 * 16);
  // Snapshots without drift fields (the source itself): the drift is undefined, not zero.
  const auto plain = granrt::continuum::a_priori_intervals(copy_late_snapshots(base_ / "source", base_ / "plain", 1.0).string(), c, o, {});
  EXPECT_FALSE(plain.at(0).drift_defined);
}

// sample_by_solid_height (diagnostics/solid_volume_map.hpp) on a dilated, voided source grid:
// a field linear in the solid-height fraction zeta comes back exact at every cell, and cells
// above the bed get the top value.
TEST(SampleBySolidHeight, IsExactForAFieldLinearInTheSolidHeight) {
  granrt::diag::Grid flow{8, 10, 0.4, 0.1};  // nx, nz, W, H
  granrt::diag::Field f(flow);
  for (int i = 0; i < flow.nx; ++i)
    for (int k = 0; k < flow.nz; ++k) f(i, k) = 2.0 + 3.0 * flow.z(k) / flow.H;  // f = 2 + 3 zeta
  granrt::diag::Grid src{16, 20, 0.4, 0.15};
  granrt::diag::Field phi(src);
  for (int i = 0; i < src.nx; ++i)
    for (int k = 0; k < src.nz; ++k) phi(i, k) = k < 14 ? 0.55 + 0.01 * (k % 3) : 0.0;  // a bed under air
  const auto s = granrt::diag::sample_by_solid_height(f, phi, 2.0, 5.0);
  for (int i = 0; i < src.nx; ++i) {
    double total = 0;
    for (int k = 0; k < src.nz; ++k) total += phi(i, k) * src.dz();
    double below = 0;
    for (int k = 0; k < src.nz; ++k) {
      const double zeta = std::min(1.0, (below + 0.5 * phi(i, k) * src.dz()) / total);
      below += phi(i, k) * src.dz();
      EXPECT_NEAR(s(i, k), 2.0 + 3.0 * zeta, 1e-12) << i << " " << k;
    }
  }
  // A column without grains cannot be placed.
  EXPECT_THROW(granrt::diag::sample_by_solid_height(f, granrt::diag::Field(src), 0, 0), std::invalid_argument);
}

}  // namespace

// A bin's law mean counts only the cells whose snapshot defines the law (v and szz present): a
// snapshot without them adds to the drift's weight, not to the law's.
TEST(DriftBin, TheLawMeanIgnoresCellsWithoutTheLaw) {
  granrt::continuum::DriftBin b;
  b.add(2.0, 1e-3, 2e-3, 4e-3, true);
  b.add(3.0, 1e-3, 2e-3, 0.0, false);
  EXPECT_DOUBLE_EQ(b.law_mean(), 4e-3);
  EXPECT_DOUBLE_EQ(b.weight, 5.0);
  EXPECT_DOUBLE_EQ(b.law_weight, 2.0);
  EXPECT_DOUBLE_EQ(b.run_mean(), 1e-3);
}
