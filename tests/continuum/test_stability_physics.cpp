// Physics of the linear stability analysis beyond the two-layer benchmark:
//  - no density contrast (R_rho = 1, phi independent of c) -> no growing mode at any k or time;
//  - resolution convergence of sigma_max with n_cheb on a segregated (unstable) base state;
//  - the base column conserves the large-grain volume (it is the continuum's FV scheme);
//  - the onset integral is exact for constant and linear sigma_max(t);
//  - bad input: wavelength range, theta outside the steady-flow range -> InputError;
//  - `granrt stability` writes the run-directory contract.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>

#include "granrt/atomic_file.hpp"
#include "granrt/case.hpp"
#include "granrt/continuum/closures/calibration_file.hpp"
#include "granrt/continuum/stability/base_state.hpp"
#include "granrt/continuum/transport/transport_operator.hpp"
#include "granrt/continuum/stability/linear_map_point.hpp"
#include "granrt/continuum/stability/stability_analysis.hpp"
#include "granrt/continuum/stability/stability_run.hpp"
#include "granrt/errors.hpp"
#include "granrt/run_options.hpp"

namespace st = granrt::continuum::stability;
namespace fs = std::filesystem;

namespace {

std::string source(const std::string& rel) { return std::string(GRANRT_SOURCE_DIR) + "/" + rel; }

/// The default calibration with phi(c) made independent of c (mix_excess = 0), written to a temp file.
std::string flat_packing_calibration() {
  std::string text = granrt::read_file(granrt::continuum::default_calibration_path());
  const std::regex entry(R"((\[packing\.mix_excess\]\s*\nvalue\s*=\s*)[0-9.eE+-]+)");
  text = std::regex_replace(text, entry, "$010.0");
  const fs::path p = fs::temp_directory_path() / ("granrt_flat_packing_" + std::to_string(::getpid()) + ".toml");
  std::ofstream(p) << text;
  return p.string();
}

granrt::Case self_induced(const std::vector<std::string>& extra) {
  // Literature closures (calibration/default.toml, read below): the numbers checked here were measured with them.
  std::vector<std::string> sets = {"run.t_end=60", "stability.n_times=7", "stability.n_k=16", "stability.n_cheb=48",
                                   "stability.base_nz=100", "continuum.calibration=default"};
  sets.insert(sets.end(), extra.begin(), extra.end());
  return granrt::load_case(source("cases/self_induced_H20_R1.5.toml"), sets);
}

}  // namespace

// With R_rho = 1 and phi independent of c the bulk density does not depend on c: the buoyancy of
// a perturbation vanishes, W = 0, and the concentration operator is a 1D Fokker–Planck operator
// d/dz(D dc/dz - a c) - k^2 D_x c with no-flux walls (all its w_s, D responses to c' are local
// here: rho_p and p do not change, gammadot changes through d_bar only). Such an operator is
// similar to a self-adjoint negative one: every eigenvalue is real and < 0 for k > 0.
TEST(StabilityPhysics, NoDensityContrastNoGrowingMode) {
  const std::string cal = flat_packing_calibration();
  const auto c = self_induced({"material.density_ratio=1.0", "continuum.calibration=" + cal});
  const auto r = st::analyse_stability(c, st::StabilitySettings::from_case(c));
  fs::remove(cal);
  for (const auto& f : r.times) {
    double scale = 0;
    for (double s : f.dispersion.sigma) scale = std::max(scale, std::abs(s));
    std::printf("[R_rho = 1] t = %5.1f s  SI = %.4f  sigma_max = %.4e 1/s\n", f.t, f.si, f.dispersion.sigma_max);
    // "Within round-off": the operator's entries are O(max|sigma|) and it is solved in double precision.
    EXPECT_LE(f.dispersion.sigma_max, 1e-10 * scale) << "t = " << f.t;
  }
  EXPECT_FALSE(r.unstable);
  EXPECT_FALSE(r.linearly_unstable);
  EXPECT_FALSE(r.onset_time_s.has_value());
}

// sigma_max on a segregated base state (R_rho = 1.5, t = 30 s) converges with n_cheb: the
// successive differences shrink (a spectral method on profiles with a sqrt(H - z) free-surface
// behaviour of gammadot converges algebraically, at least first order: each doubling of N must
// at least halve the difference), and the finest two agree to 1%.
TEST(StabilityPhysics, GrowthRateConvergesWithResolution) {
  const auto c = self_induced({});
  const auto model = st::ColumnModel::from_case(c);
  st::BaseColumn col(c, model, 200);
  col.advance(30.0);
  const auto prof = st::profile_from_cells(col.grid(), col.c());
  std::vector<int> Ns = {24, 48, 96};
  std::vector<double> sig;
  for (int N : Ns) {
    st::FreezeOptions fo;
    fo.n_cheb = N;
    const auto fp = st::freeze_profiles(model, prof, 30.0, fo, &col.c());
    const st::PerturbationOperator op(fp);
    st::DispersionSettings ds;
    ds.n_k = 16;
    ds.k_tolerance = 1e-5;
    const auto d = st::dispersion(op, ds, model.H);
    sig.push_back(d.sigma_max);
    std::printf("[convergence] N = %3d  sigma_max = %.8e 1/s  lambda/H = %.5f%s\n", N, d.sigma_max, d.lambda_max_over_H,
                fp.grid.mapped() ? " (clustered)" : "");
  }
  ASSERT_GT(sig.back(), 0.0) << "the segregated R_rho = 1.5 column is unstable";
  const double d1 = std::abs(sig[1] - sig[0]), d2 = std::abs(sig[2] - sig[1]);
  std::printf("[convergence] |s48 - s24| = %.3e, |s96 - s48| = %.3e, ratio %.2f\n", d1, d2, d1 / d2);
  EXPECT_LT(d2, 0.5 * d1);
  EXPECT_LT(d2 / std::abs(sig[2]), 1e-2);
}

// The base column is the continuum's conservative FV scheme: large-grain volume to round-off.
TEST(StabilityPhysics, BaseColumnConservesLargeGrains) {
  const auto c = self_induced({});
  const auto model = st::ColumnModel::from_case(c);
  st::BaseColumn col(c, model, 80);
  const double v0 = col.large_volume(), si0 = col.segregation_index();
  col.advance(20.0);
  EXPECT_LT(std::abs(col.large_volume() - v0) / v0, 1e-12);
  EXPECT_NEAR(si0, 0.0, 1e-12);
  EXPECT_GT(col.segregation_index(), 0.5) << "size segregation lifts the large grains (R_d = 2 beats R_rho = 1.5)";
  for (double x : col.c()) {
    EXPECT_GE(x, 0.0);
    EXPECT_LE(x, 1.0);
  }
}

// G(t) = int sigma dt inverted exactly: constant sigma -> t = L / sigma; linear sigma = a t -> t = sqrt(2 L / a).
TEST(StabilityPhysics, OnsetIntegralExact) {
  const double L = std::log(0.1 / 1e-3);
  auto t1 = st::onset_from_growth({0.0, 10.0, 20.0}, {0.5, 0.5, 0.5}, 20.0, L, false);
  ASSERT_TRUE(t1.has_value());
  EXPECT_NEAR(*t1, L / 0.5, 1e-12);
  auto t2 = st::onset_from_growth({0.0, 20.0, 40.0}, {0.0, 0.2, 0.4}, 40.0, L, false);
  ASSERT_TRUE(t2.has_value());
  EXPECT_NEAR(*t2, std::sqrt(2 * L / 0.01), 1e-9);
  // Negative growth first: signed accumulation delays the onset, positive-part does not.
  std::vector<double> t = {0.0, 10.0, 20.0, 30.0}, s = {-0.5, -0.5, 1.0, 1.0};
  auto signed_t = st::onset_from_growth(t, s, 30.0, L, false), pos_t = st::onset_from_growth(t, s, 30.0, L, true);
  ASSERT_TRUE(signed_t && pos_t);
  EXPECT_GT(*signed_t, *pos_t);
  EXPECT_FALSE(st::onset_from_growth({0.0, 10.0}, {0.1, 0.1}, 10.0, L, false).has_value()) << "G(10) = 1 < L";
  // A steady base state (one frozen time): G = sigma t.
  auto t3 = st::onset_from_growth({0.0}, {0.25}, 100.0, L, false);
  ASSERT_TRUE(t3.has_value());
  EXPECT_NEAR(*t3, L / 0.25, 1e-12);
}

// stability.seed = "grains": A_noise is the lateral rms one Fourier mode of c_bar gets from the
// grains' composition noise, sqrt(2 K / (W H)) with K = c(1-c)[(1-c) v_l + c v_s] / (phi L) —
// by hand for the flagship case's grains (d = 6 mm, R_d = 2, c = 1/2) and box (W = 200 d, H = 20 d,
// its L) and the default calibration's phi(1/2); it scales as L^(-1/2).
TEST(StabilityPhysics, GrainSeedIsTheGrainsNoiseOfTheBox) {
  const granrt::Case c = self_induced({"stability.seed=grains"});
  const auto cal = granrt::continuum::load_calibration("default");
  const double phi = cal.packing.phi(0.5), d = 0.006;
  const double v_s = M_PI / 6 * d * d * d, v_l = 8 * v_s;
  const double L = c.length_m("geometry.L");
  const double K = 0.25 * (0.5 * v_l + 0.5 * v_s) / (phi * L);
  const double expected = std::sqrt(2 * K / (c.length_m("geometry.W") * 20 * d));
  const auto s = st::StabilitySettings::from_case(c);
  EXPECT_NEAR(s.noise_amplitude, expected, 1e-12 * expected);
  const granrt::Case longer =
      self_induced({"stability.seed=grains", "geometry.L=" + std::to_string(4 * c.real("geometry.L"))});
  EXPECT_NEAR(st::StabilitySettings::from_case(longer).noise_amplitude, expected / 2, 1e-12 * expected);
  // The onset estimate is that of the same amplitude given explicitly.
  char buf[64];
  std::snprintf(buf, sizeof buf, "stability.noise_amplitude=%.17g", expected);
  const auto a = st::analyse_stability(c, s);
  const granrt::Case explicit_case = self_induced({buf});
  const auto b = st::analyse_stability(explicit_case, st::StabilitySettings::from_case(explicit_case));
  ASSERT_TRUE(a.onset_time_s.has_value() && b.onset_time_s.has_value());
  EXPECT_NEAR(*a.onset_time_s, *b.onset_time_s, 1e-9);
}

TEST(StabilityBadInput, WavelengthRangeInvalid) {
  // The case itself refuses lambda_min >= lambda_max (cross-key check of Case::resolve) ...
  EXPECT_THROW(self_induced({"stability.lambda_min=5", "stability.lambda_max=2"}), granrt::InputError);
  // ... and so do the analysis settings, whatever their origin (maps may vary either key).
  const auto c = self_induced({});
  auto s = st::StabilitySettings::from_case(c);
  s.dispersion.lambda_min_over_H = 5;
  s.dispersion.lambda_max_over_H = 2;
  EXPECT_THROW(st::analyse_stability(c, s), granrt::InputError);
  s.dispersion.lambda_min_over_H = -1;
  EXPECT_THROW(s.validate(), granrt::InputError);
  granrt::RunOptions o;
  o.out_dir = (fs::temp_directory_path() / ("granrt_bad_lambda_" + std::to_string(::getpid()))).string();
  o.quiet = true;
  const auto bad_theta = self_induced({"geometry.theta_deg=15"});
  EXPECT_THROW(st::run_stability(bad_theta, o), granrt::InputError);
  EXPECT_FALSE(fs::exists(o.out_dir)) << "nothing is written for bad input";
  // n_k = 1 with a range is also refused (no wavenumber range can be scanned with one point).
  const auto c1 = self_induced({"stability.n_k=1"});
  EXPECT_THROW(st::analyse_stability(c1, st::StabilitySettings::from_case(c1)), granrt::InputError);
}

TEST(StabilityBadInput, SlopeOutsideSteadyFlowRange) {
  // Default mu(I): mu_s = 0.383 (20.96 deg), mu_2 = 0.643 (32.74 deg).
  for (const char* th : {"geometry.theta_deg=15", "geometry.theta_deg=40"}) {
    const auto c = self_induced({th});
    try {
      st::analyse_stability(c, st::StabilitySettings::from_case(c));
      ADD_FAILURE() << th << " must be refused";
    } catch (const granrt::InputError& e) {
      EXPECT_NE(std::string(e.what()).find("theta"), std::string::npos) << e.what();
    }
    EXPECT_THROW(st::linear_map_point(c, ""), granrt::InputError);
  }
}

// `granrt stability` writes the run directory: summary.json with the contract keys, stability.h5,
// timeseries.csv with SI(t).
TEST(StabilityRun, WritesRunDirectory) {
  const auto c = self_induced({"stability.n_times=4", "stability.n_k=8", "stability.n_cheb=32"});
  granrt::RunOptions o;
  o.out_dir = (fs::temp_directory_path() / ("granrt_stability_run_" + std::to_string(::getpid()))).string();
  o.quiet = true;
  o.force = true;
  ASSERT_EQ(st::run_stability(c, o), 0);
  for (const char* f : {"summary.json", "stability.h5", "timeseries.csv", "data.h5", "case.resolved.toml", "log.txt"})
    EXPECT_TRUE(fs::exists(fs::path(o.out_dir) / f)) << f;
  const std::string s = granrt::read_file((fs::path(o.out_dir) / "summary.json").string());
  for (const char* k : {"\"unstable\"", "\"onset_time_s\"", "\"wavelength_over_H\"", "\"growth_rate_max_per_s\"", "\"final\""})
    EXPECT_NE(s.find(k), std::string::npos) << k;
  const std::string ts = granrt::read_file((fs::path(o.out_dir) / "timeseries.csv").string());
  EXPECT_EQ(ts.rfind("t,si,", 0), 0u);
  fs::remove_all(o.out_dir);
}

// The linearised column operator -D Q (segregation flux with dw_s/dc, the non-local shear-rate
// and overburden response G, P, diffusion with dD/dc) is the derivative of the continuum's own
// nonlinear 1D right-hand side (TransportOperator + ClosureCoefficients, the FV scheme the
// continuum integrates). Both discretise the same PDE, so they agree to the FV truncation error:
// at least first order in h (the Koren limiter is first order at extrema), so doubling nz must at
// least halve the interior difference (ratio <= 0.5 up to pre-asymptotic slack: we require <= 0.6).
TEST(StabilityPhysics, LinearisedColumnIsDerivativeOfContinuumRHS) {
  const auto c = self_induced({});
  const auto model = st::ColumnModel::from_case(c);
  const double H = model.H;
  std::vector<double> errs;
  for (int nz : {200, 400}) {
    st::BaseColumn col(c, model, nz);
    col.advance(10.0);
    const auto prof = st::profile_from_cells(col.grid(), col.c());
    st::FreezeOptions fo;
    fo.n_cheb = 96;
    const auto fp = st::freeze_profiles(model, prof, 10.0, fo, &col.c());
    const st::PerturbationOperator op(fp);
    auto chat = [&](double z) { return 0.05 * std::cos(2 * M_PI * z / H) + 0.03 * std::sin(3 * M_PI * z / H); };
    Eigen::VectorXd ch(fp.grid.points());
    for (Eigen::Index j = 0; j < ch.size(); ++j) ch(j) = chat(fp.grid.z()(j));
    const Eigen::VectorXd lin = op.column_operator() * ch;
    // Nonlinear FV right-hand side of the continuum, differentiated by central differences.
    const auto& g = col.grid();
    granrt::continuum::ClosureCoefficients coef(g, model.material, model.calibration, model.base_flow(nz), model.switches);
    granrt::continuum::TransportOperator T(g);
    granrt::continuum::FaceVelocity uw(g);
    auto rhs = [&](const std::vector<double>& cc) {
      granrt::continuum::TransportCoefficients tc;
      coef(cc, 0.0, tc);
      std::vector<double> a, b;
      T.explicit_rhs(cc, uw, tc.ws, a);
      T.diffusion_rhs(cc, tc.Dx, tc.Dz, b);
      for (size_t q = 0; q < a.size(); ++q) a[q] += b[q];
      return a;
    };
    const double eps = 1e-5;
    std::vector<double> cp = col.c(), cm = col.c(), zc;
    for (int k = 0; k < nz; ++k) {
      cp[static_cast<size_t>(k)] += eps * chat(g.z(k));
      cm[static_cast<size_t>(k)] -= eps * chat(g.z(k));
      zc.push_back(g.z(k));
    }
    const auto rp = rhs(cp), rm = rhs(cm);
    const Eigen::VectorXd lin_cells = fp.grid.interpolation(zc) * lin;
    double num = 0, den = 0;
    for (int k = 0; k < nz; ++k) {
      if (g.z(k) < 0.1 * H || g.z(k) > 0.9 * H) continue;  // walls: boundary rows differ by construction
      const double fd = (rp[static_cast<size_t>(k)] - rm[static_cast<size_t>(k)]) / (2 * eps);
      num = std::max(num, std::abs(fd - lin_cells(k)));
      den = std::max(den, std::abs(fd));
    }
    errs.push_back(num / den);
    std::printf("[linearisation] nz = %d: max interior |FV derivative - (-D Q) c^| / max = %.3e\n", nz, num / den);
  }
  EXPECT_LT(errs[1], 0.6 * errs[0]);
  EXPECT_LT(errs[1], 0.05);
}
