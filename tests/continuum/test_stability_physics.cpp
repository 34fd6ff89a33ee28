// Physics of the linear stability analysis beyond the two-layer benchmark:
//  - no density contrast (R_rho = 1, phi independent of c) -> no growing mode at any k or time;
//  - resolution convergence of sigma_max with n_cheb on a segregated (unstable) base state;
//  - the base column conserves the large-grain volume (it is the continuum's FV scheme);
//  - the onset integral is exact for constant and linear sigma_max(t);
//  - the column term of w_s (C_SI != 0): frozen profiles, the SI response S, and the rank-one part
//    of the linearised flux against the continuum's FV right-hand side;
//  - bad input: wavelength range, theta outside the steady-flow range -> InputError;
//  - `granrt stability` writes the run-directory contract.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <regex>
#include <sstream>

#include "granrt/atomic_file.hpp"
#include "granrt/case.hpp"
#include "granrt/continuum/closures/calibration_file.hpp"
#include "granrt/continuum/stability/base_state.hpp"
#include "granrt/continuum/transport/transport_operator.hpp"
#include "granrt/diagnostics/segregation.hpp"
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

/// The continuum's own right-hand side of a column (segregation and advection with no transverse
/// flow, plus diffusion) with the closures `coef`, at the cells cc.
std::vector<double> continuum_column_rhs(const granrt::continuum::ClosureCoefficients& coef, const granrt::diag::Grid& g,
                                         const std::vector<double>& cc) {
  granrt::continuum::TransportOperator T(g);
  granrt::continuum::FaceVelocity uw(g);
  granrt::continuum::TransportCoefficients tc;
  coef(cc, 0.0, tc);
  std::vector<double> a, b;
  T.explicit_rhs(cc, uw, tc.ws, a);
  T.diffusion_rhs(cc, tc.Dx, tc.Dz, b);
  for (size_t q = 0; q < a.size(); ++q) a[q] += b[q];
  return a;
}

/// The cells c0 +- eps chat(z_k) of a column, and the cell centres z_k (central differences).
struct PerturbedCells {
  std::vector<double> plus, minus, z;
};
PerturbedCells perturbed_cells(const granrt::diag::Grid& g, const std::vector<double>& c0,
                               const std::function<double(double)>& chat, double eps) {
  PerturbedCells p{c0, c0, {}};
  for (int k = 0; k < g.nz; ++k) {
    p.plus[static_cast<size_t>(k)] += eps * chat(g.z(k));
    p.minus[static_cast<size_t>(k)] -= eps * chat(g.z(k));
    p.z.push_back(g.z(k));
  }
  return p;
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
    const double eps = 1e-5;
    const PerturbedCells pc = perturbed_cells(g, col.c(), chat, eps);
    const auto rp = continuum_column_rhs(coef, g, pc.plus), rm = continuum_column_rhs(coef, g, pc.minus);
    const Eigen::VectorXd lin_cells = fp.grid.interpolation(pc.z) * lin;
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

// The column term of w_s (C_SI != 0) in the frozen profiles: w_s0 = w_s(c0, gammadot0, p0) +
// column_drift(SI0) at every node, dws_dsi = dcolumn_drift_dsi(SI0), and SI' = S c' is the
// derivative of the column's SI (solid-volume weighted by the base flow's phi, which moves with c)
// with respect to the node values. With C_SI = 0: no S, dws_dsi = 0, and the same profiles otherwise.
TEST(StabilityPhysics, ColumnTermFrozenProfilesAndSiResponse) {
  const auto c = self_induced({});
  const auto model0 = st::ColumnModel::from_case(c);
  ASSERT_EQ(model0.calibration.segregation.C_SI, 0.0);
  auto model1 = model0;
  model1.calibration.segregation.C_SI = 0.01;
  const int nz = 200;
  st::BaseColumn col(c, model0, nz);
  col.advance(10.0);
  const auto prof = st::profile_from_cells(col.grid(), col.c());
  st::FreezeOptions fo;
  fo.n_cheb = 64;
  const auto f0 = st::freeze_profiles(model0, prof, 10.0, fo, &col.c());
  const auto f1 = st::freeze_profiles(model1, prof, 10.0, fo, &col.c());
  const Eigen::Index n = f1.grid.points();
  const auto& m = model1.material;
  const auto& seg = model1.calibration.segregation;
  // SI0: the base column's own SI (phi(c) of the calibration), in (0, 1 - 1e-3): no clamp.
  EXPECT_NEAR(f1.si, col.segregation_index(), 1e-12);
  EXPECT_NEAR(f0.si, f1.si, 1e-15);
  ASSERT_GT(f1.si, 0.05);
  ASSERT_LT(f1.si, 1.0 - 1e-3);
  // Without the term.
  EXPECT_EQ(f0.S.size(), 0);
  EXPECT_EQ(f0.dws_dsi, 0.0);
  // With it.
  ASSERT_EQ(f1.S.size(), n);
  EXPECT_DOUBLE_EQ(f1.dws_dsi, seg.dcolumn_drift_dsi(f1.si, m));
  EXPECT_LT(f1.dws_dsi, 0.0);  // C_SI > 0: a further separated column drifts slower
  const double shift = seg.column_drift(f1.si, m);
  EXPECT_LT(shift, 0.0);
  const double wmax = f0.ws.cwiseAbs().maxCoeff();
  for (Eigen::Index j = 0; j < n; ++j) {
    EXPECT_NEAR(f1.ws(j), f0.ws(j) + shift, 16 * 2.2e-16 * (wmax + std::abs(shift))) << "node " << j;
    EXPECT_EQ(f1.dws_dc(j), f0.dws_dc(j)) << "node " << j;  // the local law's derivatives are unchanged
    EXPECT_EQ(f1.dws_dgd(j), f0.dws_dgd(j)) << "node " << j;
    EXPECT_EQ(f1.dws_dp(j), f0.dws_dp(j)) << "node " << j;
  }
  EXPECT_EQ((f1.G - f0.G).cwiseAbs().maxCoeff(), 0.0);
  EXPECT_EQ((f1.P - f0.P).cwiseAbs().maxCoeff(), 0.0);
  // S against a central difference of the column's SI under a perturbation c' given on the nodes:
  // the cells get the same perturbation through the grid's node -> cell interpolation (the one S
  // is built with), and the SI is weighted by the phi of the base flow of the perturbed cells.
  // S is a one-sided difference with step 1e-7 (frozen_profiles.hpp): each entry carries the
  // round-off of the SI over that step, ~1e-15 / 1e-7 = 1e-8 absolute (~1e-6 of an entry), so
  // the sum S c' agrees to 1e-5 of the sum of its terms' magnitudes, sum_j |S_j c'_j| (which is
  // |S c'| unless the terms cancel). Two perturbations: one lifting the large grains (a large SI
  // response, no cancellation) and one with little net effect on the SI (cancelling terms).
  const double H = model1.H;
  std::vector<double> zc;
  for (int k = 0; k < nz; ++k) zc.push_back(col.grid().z(k));
  const Eigen::MatrixXd to_cells = f1.grid.interpolation(zc);
  const auto flow = model1.base_flow(nz);
  auto si_of = [&](const std::vector<double>& cells) {
    granrt::continuum::BaseFlowState s;
    flow->compute(cells, s);
    granrt::diag::Field cf(granrt::diag::Grid{1, nz, 1.0, H}), ph(cf.grid);
    cf.v = cells;
    ph.v = s.phi;
    return granrt::diag::segregation_index(cf, &ph);
  };
  const std::vector<std::function<double(double)>> perturbations = {
      [&](double z) { return -0.05 * std::cos(M_PI * z / H); },
      [&](double z) { return 0.05 * std::cos(2 * M_PI * z / H) + 0.03 * std::sin(3 * M_PI * z / H); }};
  for (const auto& chat : perturbations) {
    Eigen::VectorXd ch(n);
    for (Eigen::Index j = 0; j < n; ++j) ch(j) = chat(f1.grid.z()(j));
    const double lin = f1.S.dot(ch), terms = f1.S.cwiseAbs().dot(ch.cwiseAbs());
    const Eigen::VectorXd dcell = to_cells * ch;
    const double eps = 1e-5;
    std::vector<double> cp = col.c(), cm = col.c();
    for (int k = 0; k < nz; ++k) {
      cp[static_cast<size_t>(k)] += eps * dcell(k);
      cm[static_cast<size_t>(k)] -= eps * dcell(k);
    }
    const double fd = (si_of(cp) - si_of(cm)) / (2 * eps);
    std::printf("[column term] SI0 = %.4f, S c' = %.8e (sum of |terms| %.3e), central difference %.8e\n", f1.si, lin,
                terms, fd);
    ASSERT_NE(fd, 0.0);
    EXPECT_NEAR(lin, fd, 1e-5 * terms);
  }
}

// The rank-one part of the linearised flux (perturbation_operator.cpp): the change of the column
// operator that C_SI != 0 brings, -D [w_col (1 - 2 c0) c' + c0 (1 - c0) dws_dsi S c'], is the
// derivative of the change of the continuum's nonlinear FV right-hand side (ClosureCoefficients
// with and without the column term, same base column), within the bound of
// LinearisedColumnIsDerivativeOfContinuumRHS (5% of the largest interior value), on a perturbation
// that lifts the large grains (the SI response is then ~2/3 of the change). Dropping the rank-one
// part misses by more than ten times the error. The order in nz of that test is not required here:
// the difference of the two operators is ~10x smaller than either, and its error (~1e-3 of it,
// measured over nz = 100..1600 and n_cheb = 64..192) sits at the fixed floor of the Chebyshev
// representation of the base profile and of the difference quotient through the limiter, not on the
// FV truncation error.
TEST(StabilityPhysics, ColumnTermLinearisationIsDerivativeOfContinuumRHS) {
  const auto c = self_induced({});
  const auto model0 = st::ColumnModel::from_case(c);
  auto model1 = model0;
  model1.calibration.segregation.C_SI = 0.01;
  const double H = model0.H;
  std::vector<double> errs, errs_local;
  for (int nz : {200, 400}) {
    st::BaseColumn col(c, model0, nz);
    col.advance(10.0);
    const auto prof = st::profile_from_cells(col.grid(), col.c());
    st::FreezeOptions fo;
    fo.n_cheb = 96;
    const auto f0 = st::freeze_profiles(model0, prof, 10.0, fo, &col.c());
    const auto f1 = st::freeze_profiles(model1, prof, 10.0, fo, &col.c());
    auto f1_local = f1;  // the column term's base shift kept, its SI response dropped
    f1_local.S.resize(0);
    const st::PerturbationOperator op0(f0), op1(f1), op1_local(f1_local);
    auto chat = [&](double z) { return -0.05 * std::cos(M_PI * z / H); };  // lifts the large grains: SI' > 0
    Eigen::VectorXd ch(f1.grid.points());
    for (Eigen::Index j = 0; j < ch.size(); ++j) ch(j) = chat(f1.grid.z()(j));
    const Eigen::VectorXd dlin = op1.column_operator() * ch - op0.column_operator() * ch;
    const Eigen::VectorXd dlin_local = op1_local.column_operator() * ch - op0.column_operator() * ch;
    const auto& g = col.grid();
    granrt::continuum::ClosureCoefficients coef0(g, model0.material, model0.calibration, model0.base_flow(nz), model0.switches),
        coef1(g, model1.material, model1.calibration, model1.base_flow(nz), model1.switches);
    const double eps = 1e-5;
    const PerturbedCells pc = perturbed_cells(g, col.c(), chat, eps);
    const auto rp0 = continuum_column_rhs(coef0, g, pc.plus), rm0 = continuum_column_rhs(coef0, g, pc.minus);
    const auto rp1 = continuum_column_rhs(coef1, g, pc.plus), rm1 = continuum_column_rhs(coef1, g, pc.minus);
    const Eigen::MatrixXd to_cells = f1.grid.interpolation(pc.z);
    const Eigen::VectorXd dlin_cells = to_cells * dlin, dlin_local_cells = to_cells * dlin_local;
    double num = 0, num_local = 0, den = 0;
    for (int k = 0; k < nz; ++k) {
      if (g.z(k) < 0.1 * H || g.z(k) > 0.9 * H) continue;  // walls: boundary rows differ by construction
      const size_t q = static_cast<size_t>(k);
      const double dfd = ((rp1[q] - rm1[q]) - (rp0[q] - rm0[q])) / (2 * eps);
      num = std::max(num, std::abs(dfd - dlin_cells(k)));
      num_local = std::max(num_local, std::abs(dfd - dlin_local_cells(k)));
      den = std::max(den, std::abs(dfd));
    }
    errs.push_back(num / den);
    errs_local.push_back(num_local / den);
    std::printf("[column term linearisation] nz = %d: SI0 = %.4f, max interior error / max = %.3e (without the "
                "rank-one part %.3e)\n", nz, f1.si, num / den, num_local / den);
  }
  for (size_t r = 0; r < errs.size(); ++r) {
    EXPECT_LT(errs[r], 0.05) << r;
    EXPECT_GT(errs_local[r], 10 * errs[r]) << r;  // the SI response is checked to better than a tenth of itself
  }
}
