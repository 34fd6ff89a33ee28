// Segregation samples from the per-cell species drift (calibration/cell_drift_samples.hpp) on
// synthetic field snapshots with a known law: c varies across the flow (plumes), the grains'
// drifts are the law's plus per-grain noise. The samples' w_rel scatter about the law with the
// errors they report (chi^2 per sample ~ 1), and `granrt calibrate --cells` recovers the law's
// predictions. Runs without drift fields, or a window without snapshots, are refused.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <numbers>
#include <random>

#include "granrt/calibration/calibrate_runs.hpp"
#include "granrt/calibration/cell_drift_samples.hpp"
#include "granrt/errors.hpp"
#include "granrt/h5_file.hpp"
#include "synthetic_dem_run.hpp"

namespace fs = std::filesystem;
using granrt::calibration::testing::SyntheticRunSpec;
using granrt::calibration::testing::SyntheticTruth;

namespace {

constexpr int kNx = 24;
constexpr double kSigma = 4e-3;  // per-grain displacement-rate noise (m/s)

// Field snapshots every 0.25 s (t = 0.25 ... 2.5 s) on the run's grid (nx = 24 columns, the
// layers' rows, height 1.25 H): c = c_layer(z) + 0.25 cos(2 pi x / W) (clipped), phi = 0.58 below
// H, v with dv/dz = gammadot(z, c) of the synthetic flow, sigma_zz = p, and per cell 3 large and
// 5 small grains drifting at w_s (1 - c) and -w_s c (w_s of the truth) plus noise kSigma / sqrt(n);
// with `variance`, their displacement variance: per species and cell the unbiased variance of n
// Gaussian steps of variance 2 D dt (D = kappa gammadot d_bar^2 of the truth), i.e. D chi^2_{n-1} / (n - 1).
void write_cell_fields(const std::string& dir, const SyntheticTruth& truth, double c0, double c_slope, unsigned seed,
                       bool variance = true) {
  const granrt::Case cs = granrt::load_case(dir + "/case.resolved.toml");
  const auto m = granrt::continuum::Material::from_case(cs);
  const double H = cs.length_m("geometry.H"), W = cs.length_m("geometry.W");
  const int nz = static_cast<int>(std::lround(1.25 * H / m.d_small));
  const double dz = 1.25 * H / nz, th = m.theta;
  const double I = truth.mu_of_i.I_of_slope(th);
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> N01(0.0, 1.0);
  fs::create_directories(fs::path(dir) / "fields");
  for (int k = 1; k <= 10; ++k) {
    const size_t n = static_cast<size_t>(kNx) * nz;
    std::vector<double> c(n, 0), phi(n, 0), v(n, 0), szz(n, 0), wl(n, 0), ws(n, 0), nl(n, 0), ns(n, 0);
    std::vector<double> Dzl(n, 0), Dzs(n, 0), Dxl(n, 0), Dxs(n, 0);
    auto sample_D = [&](double D, int grains) {
      double ss = 0;
      for (int g = 0; g < grains - 1; ++g) ss += std::pow(N01(rng), 2);
      return D * ss / (grains - 1);
    };
    for (int i = 0; i < kNx; ++i) {
      double vel = 0, gd_below = 0;
      for (int j = 0; j < nz; ++j) {
        const size_t q = static_cast<size_t>(i) + static_cast<size_t>(kNx) * j;
        const double z = (j + 0.5) * dz, x = (i + 0.5) * W / kNx;
        if (z > H) continue;
        const double cc = std::clamp(c0 + c_slope * (z / H - 0.5) + 0.25 * std::cos(2 * std::numbers::pi * x / W), 0.05, 0.95);
        const double rho_p = m.rho_p(cc);
        const double p = 0.58 * rho_p * m.gravity * std::cos(th) * (H - z);
        const double gd = I * std::sqrt(p / rho_p) / m.d_bar(cc);
        vel += 0.5 * (gd_below + gd) * dz;  // trapezoid: the central difference of v is gammadot to O(dz^2)
        gd_below = gd;
        c[q] = cc;
        phi[q] = 0.58;
        v[q] = vel;
        szz[q] = p;
        const double w = truth.seg.w_s(cc, gd, p, m);
        nl[q] = 3;
        ns[q] = 5;
        wl[q] = w * (1 - cc) + kSigma / std::sqrt(3.0) * N01(rng);
        ws[q] = -w * cc + kSigma / std::sqrt(5.0) * N01(rng);
        const double d2 = m.d_bar(cc) * m.d_bar(cc);
        Dzl[q] = sample_D(truth.kappa_z * gd * d2, 3);
        Dzs[q] = sample_D(truth.kappa_z * gd * d2, 5);
        Dxl[q] = sample_D(truth.kappa_x * gd * d2, 3);
        Dxs[q] = sample_D(truth.kappa_x * gd * d2, 5);
      }
    }
    char name[32];
    std::snprintf(name, sizeof name, "/fields/%06d.h5", k);
    granrt::H5File f(dir + name);
    const std::vector<size_t> dims = {static_cast<size_t>(nz), static_cast<size_t>(kNx)};
    f.write("/c", c, dims);
    f.write("/phi", phi, dims);
    f.write("/v", v, dims);
    f.write("/szz", szz, dims);
    f.write("/w_large", wl, dims);
    f.write("/w_small", ws, dims);
    f.write("/n_large", nl, dims);
    f.write("/n_small", ns, dims);
    if (variance) {
      f.write("/Dz_large", Dzl, dims);
      f.write("/Dz_small", Dzs, dims);
      f.write("/Dx_large", Dxl, dims);
      f.write("/Dx_small", Dxs, dims);
    }
    f.write_attribute("/", "time", 0.25 * k);
    f.close();
  }
}

class CellDrift : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    root_ = fs::temp_directory_path() / ("granrt_cell_drift_" + std::to_string(::getpid()));
    fs::remove_all(root_);
    int seed = 3;
    for (double R : {1.0, 2.0}) {
      SyntheticRunSpec s;
      s.overrides = {"geometry.H=20", "geometry.W=24", "geometry.theta_deg=25", "material.density_ratio=" + std::to_string(R),
                     "initial.large_fraction=0.5"};
      s.c_slope = 0.5;
      s.n_out = 11;
      s.seed = static_cast<unsigned>(seed);
      const std::string d = (root_ / ("seg_" + std::to_string(static_cast<int>(R)))).string();
      granrt::calibration::testing::write_synthetic_run(d, s, truth_);
      write_cell_fields(d, truth_, 0.5, 0.5, static_cast<unsigned>(seed + 100));
      dirs_.push_back(d);
      ++seed;
    }
  }
  static void TearDownTestSuite() { fs::remove_all(root_); }
  static inline fs::path root_;
  static inline std::vector<std::string> dirs_;
  static inline SyntheticTruth truth_;
};

TEST_F(CellDrift, SamplesScatterAboutTheLawWithTheirErrors) {
  for (const auto& d : dirs_) {
    const granrt::Case cs = granrt::load_case(d + "/case.resolved.toml");
    const auto m = granrt::continuum::Material::from_case(cs);
    const auto samples = granrt::calibration::cell_drift_samples(d, m, cs.length_m("geometry.H"));
    ASSERT_GT(samples.size(), 20u) << d;
    double chi2 = 0;
    for (const auto& s : samples) {
      // The literature fan law has no c dependence of w_s at fixed gammadot and p, and the group's
      // weighted means are the law's arguments up to their spread inside a row and c bin.
      const double truth = (1 - s.c) * truth_.seg.w_s(s.c, s.gammadot, s.p, m);
      chi2 += std::pow((s.w_rel - truth) / s.w_err, 2);
      EXPECT_GT(s.w_err, 0);
    }
    chi2 /= static_cast<double>(samples.size());
    std::printf("[cell drift] %s: %zu samples, chi^2 per sample %.2f\n", d.c_str(), samples.size(), chi2);
    // Each error comes from its group's own scatter (>= 8 cells, nu >= 7 degrees of freedom), so
    // the expected chi^2 per sample is E[nu / chi^2_nu] = nu / (nu - 2), 1.1-1.4 here, not 1.
    EXPECT_GT(chi2, 0.7);
    EXPECT_LT(chi2, 1.6);
    // A window after the last snapshot gives nothing.
    granrt::calibration::CellSampleOptions late;
    late.from_s = 10;
    EXPECT_TRUE(granrt::calibration::cell_drift_samples(d, m, cs.length_m("geometry.H"), late).empty());
  }
}

TEST_F(CellDrift, CalibrateFromTheCellsRecoversTheLawsPredictions) {
  granrt::calibration::CalibrationOptions o;
  o.fit = {"segregation"};
  o.base = "default";
  o.segregation_from_cells = true;
  const auto rep = granrt::calibration::calibrate_runs(dirs_, o);
  ASSERT_FALSE(rep.segregation.empty());
  const auto& best = rep.segregation_fit.chosen();
  const auto law = best.closure();
  // The fitted law predicts the true w_s over the sampled states (to a few per cent: 2 runs x
  // 10 snapshots of noisy grains).
  double num = 0, den = 0;
  for (const auto& s : rep.segregation) {
    const auto m = s.material;
    num += std::pow(law.w_s(s.c, s.gammadot, s.p, m) - truth_.seg.w_s(s.c, s.gammadot, s.p, m), 2);
    den += std::pow(truth_.seg.w_s(s.c, s.gammadot, s.p, m), 2);
  }
  const double rel = std::sqrt(num / den);
  std::printf("[cell drift] calibrate --cells: %s, relative rms error of w_s %.3f\n", best.candidate.label().c_str(), rel);
  EXPECT_LT(rel, 0.05);
  // Runs without the drift fields (the layers only) are refused, naming the run.
  granrt::calibration::CalibrationOptions none = o;
  none.from_s = 100;
  try {
    granrt::calibration::calibrate_runs(dirs_, none);
    ADD_FAILURE() << "a window without snapshots was accepted";
  } catch (const granrt::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("per-cell species drift"), std::string::npos) << e.what();
  }
}

// The diffusion from the cells: kappa_x and kappa_z of the truth within their standard errors
// (the pooled variance is the model's in every group, so the fit is unbiased; each sample's
// error is the chi^2 spread of its nu degrees of freedom), and the species' own D_z reported.
TEST_F(CellDrift, CalibrateFromTheCellsRecoversTheDiffusivities) {
  granrt::calibration::CalibrationOptions o;
  o.fit = {"diffusion"};
  o.base = "default";
  o.segregation_from_cells = true;
  const auto rep = granrt::calibration::calibrate_runs(dirs_, o);
  ASSERT_GT(rep.disp_z.size(), 20u);
  const double kx = rep.kappa_x.fit.value("kappa"), kz = rep.kappa_z.fit.value("kappa");
  const double ex = rep.kappa_x.fit.std_error("kappa"), ez = rep.kappa_z.fit.std_error("kappa");
  std::printf("[cell diffusion] kappa_x %.5f +- %.5f (truth %.3f), kappa_z %.5f +- %.5f (truth %.3f), %zu samples\n", kx, ex,
              truth_.kappa_x, kz, ez, truth_.kappa_z, rep.disp_z.size());
  EXPECT_NEAR(kx, truth_.kappa_x, 4 * ex);
  EXPECT_NEAR(kz, truth_.kappa_z, 4 * ez);
  EXPECT_LT(ez, 0.05 * truth_.kappa_z);  // the test resolves a 20 % error in kappa
  // The truth's kappa has no c dependence: every c bin pools to it (bins of >= 500 degrees of
  // freedom: relative error sqrt(2 / nu) <= 6 %, tested at 4 of it).
  const auto bins = granrt::calibration::kappa_by_c(rep.disp_z);
  ASSERT_GE(bins.size(), 5u);
  for (const auto& b : bins) {
    if (b.dof < 500) continue;
    EXPECT_NEAR(b.kappa, truth_.kappa_z, 4 * truth_.kappa_z * std::sqrt(2 / b.dof)) << "c " << b.c_lo << "-" << b.c_hi;
  }
  bool noted = false;
  for (const auto& n : rep.notes) noted = noted || n.find("species' own D_z") != std::string::npos;
  EXPECT_TRUE(noted);
}

// A run whose snapshots carry the drift but not the variance: --cells cannot measure the
// diffusion, and says so (the segregation alone still can).
TEST(CellDriftNoVariance, DiffusionFromTheCellsIsRefusedWithoutTheVarianceFields) {
  const fs::path root = fs::temp_directory_path() / ("granrt_cell_drift_novar_" + std::to_string(::getpid()));
  fs::remove_all(root);
  SyntheticTruth truth;
  SyntheticRunSpec s;
  s.overrides = {"geometry.H=20", "geometry.W=24", "geometry.theta_deg=25", "material.density_ratio=1.5",
                 "initial.large_fraction=0.5"};
  s.c_slope = 0.5;
  s.n_out = 11;
  const std::string d = (root / "run").string();
  granrt::calibration::testing::write_synthetic_run(d, s, truth);
  write_cell_fields(d, truth, 0.5, 0.5, 11, false);
  granrt::calibration::CalibrationOptions o;
  o.fit = {"diffusion"};
  o.base = "default";
  o.segregation_from_cells = true;
  try {
    granrt::calibration::calibrate_runs({d}, o);
    ADD_FAILURE() << "diffusion from cells without variance fields was accepted";
  } catch (const granrt::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("--fit segregation"), std::string::npos) << e.what();
  }
  fs::remove_all(root);
}

}  // namespace
