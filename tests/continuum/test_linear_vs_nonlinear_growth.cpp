// The nonlinear continuum solver's early exponential growth against the linear stability code's
// sigma(k), on the same base state and wavenumber (docs/stability.md, Nonlinear continuum vs
// sigma(k); tolerance 3%).
//
// The continuum is assembled from the same library pieces, in the same way, as `granrt continuum`
// (drivers/continuum_run.cpp steps 1 and 3–5: make_base_flow, ClosureCoefficients, TransverseFlow with the
// PETSc Stokes solve, TransportProblem, ImexIntegrator / ARKODE), so that the initial condition can be
// the base column plus a small multiple of the linear code's leading eigenfunction:
//   c(x, z, 0) = c_b(z) + eps Re[c^(z) e^{ikx}],   W = 2 pi / k (one wavelength in the box).
// Measured: the L2 norm over z of the x-Fourier coefficient of c at k,
//   M(t) = ( sum_k |c_k(z_k, t)|^2 dz )^{1/2},   c_k(z) = (2 / nx) sum_i c(x_i, z) e^{-i k x_i},
// sampled every `sample` seconds; sigma_nonlinear = least-squares slope of ln M over the window
// [t_fit0, t_end] (after the projection transient of the interpolated eigenfunction onto the FV grid).
// The first and second halves of the window must give the same rate (exponential, still linear).
//
// 1. Two equal-viscosity layers (segregation and diffusion off, linear density, theta = 0, no-slip
//    walls), interface smoothed as c_b = (1 + tanh((z - b)/delta))/2 with delta resolved by the FV grid;
//    the continuum's base cells are the exact cell averages of that profile (initial.smoothing_width).
//    Nothing moves the x-uniform base, so it is steady in the solver as it is.
// 2. The self-induced flagship physics (cases/self_induced_H20_R1.5.toml: segregation, diffusion, mu(I)
//    viscosity, R_rho = 1.5, R_d = 2, H = 20 d) frozen at t* = 35 s: the base column is the stability
//    code's BaseColumn (the continuum's own FV column scheme) on the continuum's nz cells, integrated to
//    t*; the linear code is given exactly those cells (PCHIP profile, base flow evaluated on the cells).
//    The solver holds the base fixed with transport/frozen_base.hpp (dc/dt = F(c) - F(c_b)).
// 3. FrozenBase: the frozen-base source alone: the base column at t* = 35 s stays put to round-off
//    under the full solver, and moves without it.
//
// GRANRT_GROWTH_SCAN=1 additionally runs the resolution scans quoted in docs/stability.md.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <complex>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <memory>
#include <numbers>
#include <string>
#include <vector>

#include "granrt/case.hpp"
#include "granrt/continuum/base_flow/base_flow.hpp"
#include "granrt/continuum/closures/calibration_file.hpp"
#include "granrt/continuum/drivers/continuum_run.hpp"
#include "granrt/continuum/transport/frozen_base.hpp"
#include "granrt/continuum/transport/imex_integrator.hpp"
#include "granrt/continuum/transport/initial_condition.hpp"
#include "granrt/continuum/closures/material.hpp"
#include "granrt/continuum/stokes/petsc_session.hpp"
#include "granrt/continuum/stability/base_state.hpp"
#include "granrt/continuum/stability/column_model.hpp"
#include "granrt/continuum/stability/dispersion.hpp"
#include "granrt/continuum/stability/frozen_profiles.hpp"
#include "granrt/continuum/stability/perturbation_operator.hpp"
#include "granrt/continuum/transport/transport_coefficients.hpp"
#include "granrt/continuum/stokes/transverse_flow.hpp"
#include "granrt/errors.hpp"

namespace st = granrt::continuum::stability;
using namespace granrt::continuum;
namespace diag = granrt::diag;

namespace {

std::string source(const std::string& rel) { return std::string(GRANRT_SOURCE_DIR) + "/" + rel; }

bool scan_requested() {
  const char* e = std::getenv("GRANRT_GROWTH_SCAN");
  return e && std::string(e) == "1";
}

struct GrowthRun {
  double sigma = 0, sigma_early = 0, sigma_late = 0;  ///< 1/s
  double m0 = 0, m_end = 0;                            ///< M(t) at 0 and at the end
  double mean_drift = 0;                               ///< max_z |mean_x c - c_b| at the end
  double pert_max = 0;                                 ///< max |c - mean_x c| at the end
  double wall_s = 0;
  long steps = 0, stokes_solves = 0;
};

struct GrowthSettings {
  double eps = 1e-4;      ///< amplitude of the eigenfunction (max |c^| = 1)
  double t_end = 20.0;    ///< s after the start
  double t_fit0 = 4.0;    ///< s: start of the fit window
  double sample = 1.0;    ///< s
  bool freeze_base = false;
  double rtol = 1e-6, atol = 1e-10, max_dt = 0.5;
};

/// The continuum solver (as run_continuum builds it) on case `c`, started from c_b + eps Re[c^ e^{ikx}],
/// and the growth rate of the k-mode norm M(t).
GrowthRun nonlinear_growth(const granrt::Case& c, const std::vector<double>& column, const st::Mode& mode,
                           const st::ChebyshevGrid& cheb, const GrowthSettings& gs) {
  const auto wall0 = std::chrono::steady_clock::now();
  const CalibrationFile cal = load_calibration(c.str("continuum.calibration"));
  const diag::Grid g = continuum_grid(c);
  const Material mat = Material::from_case(c);
  const auto sw = ClosureCoefficients::Switches::from_case(c);
  const bool mu_I = c.str("continuum.model.viscosity") == "mu_I";
  const bool need_base = mu_I || sw.segregation || (sw.diffusion && !sw.diffusivity_value);
  std::shared_ptr<const BaseFlow> base;
  if (need_base) base = std::shared_ptr<const BaseFlow>(make_base_flow(c, cal, g));
  PetscSession::ensure_initialized();
  auto closures = std::make_shared<ClosureCoefficients>(g, mat, cal, base, sw);
  TransverseFlow flow(c, cal, g, base, {});
  TransportProblem pb;
  pb.grid = g;
  pb.coefficients = [closures](const std::vector<double>& cc, double tt, TransportCoefficients& out) {
    (*closures)(cc, tt, out);
  };
  pb.coefficients_depend_on_c = closures->depends_on_c();
  pb.diffusion = sw.diffusion;
  pb.velocity = [&flow](const std::vector<double>& cc, double, FaceVelocity& uw) { flow.solve(cc, uw); };

  // Base cells (x-uniform) and the perturbation.
  std::vector<double> cb(g.size()), c0(g.size());
  for (int k = 0; k < g.nz; ++k)
    for (int i = 0; i < g.nx; ++i) cb[g.index(i, k)] = column[static_cast<size_t>(k)];
  if (gs.freeze_base) pb.source = frozen_base_source(pb, cb);
  std::vector<double> zc(static_cast<size_t>(g.nz));
  for (int k = 0; k < g.nz; ++k) zc[static_cast<size_t>(k)] = g.z(k);
  const Eigen::MatrixXd to_cells = cheb.interpolation(zc);
  const Eigen::VectorXd cr = to_cells * mode.c_hat.real(), ci = to_cells * mode.c_hat.imag();
  const double kx = mode.k;
  for (int k = 0; k < g.nz; ++k)
    for (int i = 0; i < g.nx; ++i) {
      const double x = g.x(i);
      c0[g.index(i, k)] = cb[g.index(i, k)] + gs.eps * (cr(k) * std::cos(kx * x) - ci(k) * std::sin(kx * x));
    }

  auto norm_k = [&](const std::vector<double>& cc) {
    double s = 0;
    for (int k = 0; k < g.nz; ++k) {
      std::complex<double> a = 0;
      for (int i = 0; i < g.nx; ++i) a += cc[g.index(i, k)] * std::exp(std::complex<double>(0, -kx * g.x(i)));
      a *= 2.0 / g.nx;
      s += std::norm(a) * g.dz();
    }
    return std::sqrt(s);
  };

  ImexOptions o;
  o.rtol = gs.rtol;
  o.atol = gs.atol;
  o.max_dt = gs.max_dt;
  o.min_dt = 1e-10;
  o.coupling = VelocityCoupling::every_rhs;
  ImexIntegrator integ(pb, o);
  integ.initialize(0.0, c0);
  std::vector<double> ts, ys;
  GrowthRun r;
  r.m0 = norm_k(c0);
  for (double t = gs.sample; t <= gs.t_end + 1e-9; t += gs.sample) {
    integ.advance(t);
    const double m = norm_k(integ.state());
    if (t >= gs.t_fit0 - 1e-9) {
      ts.push_back(t);
      ys.push_back(std::log(m));
    }
    r.m_end = m;
  }
  auto slope = [&](size_t a, size_t b) {  // least squares over [a, b)
    double st_ = 0, sy = 0, stt = 0, sty = 0;
    const double n = static_cast<double>(b - a);
    for (size_t j = a; j < b; ++j) {
      st_ += ts[j];
      sy += ys[j];
      stt += ts[j] * ts[j];
      sty += ts[j] * ys[j];
    }
    return (n * sty - st_ * sy) / (n * stt - st_ * st_);
  };
  const size_t n = ts.size(), h = n / 2;
  r.sigma = slope(0, n);
  r.sigma_early = slope(0, h + 1);
  r.sigma_late = slope(h, n);
  for (int k = 0; k < g.nz; ++k) {
    double mean = 0;
    for (int i = 0; i < g.nx; ++i) mean += integ.state()[g.index(i, k)] / g.nx;
    r.mean_drift = std::max(r.mean_drift, std::abs(mean - cb[g.index(0, k)]));
    for (int i = 0; i < g.nx; ++i) r.pert_max = std::max(r.pert_max, std::abs(integ.state()[g.index(i, k)] - mean));
  }
  r.steps = integ.stats().steps;
  r.stokes_solves = flow.stats().solves;
  r.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  return r;
}

// ---------------------------------------------------------------------------------------------
// 1. Two-layer
// ---------------------------------------------------------------------------------------------
const double kH = 1.0, kB = 0.5;  // m; layers of thickness b

granrt::Case two_layer_case(int nx, int nz, double W, double delta) {
  const std::string text = R"(
[geometry]
length_unit = "m"
H = 1.0
W = )" + std::to_string(W) + R"(
theta_deg = 0.0
gravity = 1.0
[initial]
kind = "two_layer"
interface_height = 0.5
smoothing_width = )" + std::to_string(delta) + R"(
noise = 0.0
[continuum]
nx = )" + std::to_string(nx) + R"(
nz = )" + std::to_string(nz) + R"(
bottom_bc = "no_slip"
top_bc = "no_slip"
stokes_solver = "direct"
[continuum.model]
viscosity = "constant"
viscosity_value = 1.0
segregation = false
diffusion = false
density = "linear"
density_small = 1000.0
density_large = 1001.0
)";
  return granrt::parse_case_text(text, "two-layer-growth");
}

struct TwoLayerResult {
  double sigma_lin, sigma_nl, k;
  GrowthRun run;
};

TwoLayerResult two_layer(int nx, int nz, double delta, int n_cheb = 96) {
  // Linear: the same tanh profile, at the fastest-growing k of that smoothed base.
  const granrt::Case probe = two_layer_case(nx, nz, 1.0, delta);
  const auto model = st::ColumnModel::from_case(probe);
  const st::ColumnProfile prof{[delta](double z) { return 0.5 * (1 + std::tanh((z - kB) / delta)); },
                               [delta](double z) {
                                 const double t = std::tanh((z - kB) / delta);
                                 return 0.5 * (1 - t * t) / delta;
                               }};
  st::FreezeOptions fo;
  fo.n_cheb = n_cheb;
  const auto fp = st::freeze_profiles(model, prof, 0.0, fo);
  const st::PerturbationOperator op(fp);
  st::DispersionSettings ds;
  ds.lambda_min_over_H = 0.5;
  ds.lambda_max_over_H = 4.0;
  ds.n_k = 16;
  ds.k_tolerance = 1e-5;
  const auto d = st::dispersion(op, ds, kH);
  const st::Mode mode = op.leading_mode(d.k_max);
  const double W = 2 * std::numbers::pi / d.k_max;

  // Nonlinear: base cells = exact cell averages of the same tanh (the case's initial condition, unperturbed).
  const granrt::Case c = two_layer_case(nx, nz, W, delta);
  diag::Grid g;
  g.nx = nx;
  g.nz = nz;
  g.W = W;
  g.H = kH;
  const auto init = initial_concentration(c, g);
  std::vector<double> column(static_cast<size_t>(nz));
  for (int k = 0; k < nz; ++k) column[static_cast<size_t>(k)] = init(0, k);
  GrowthSettings gs;
  gs.t_end = 40.0;  // sigma ~ 0.035 1/s: growth e^1.1 over the window; linear (eps e^1.4 = 4e-4)
  gs.t_fit0 = 8.0;
  gs.sample = 2.0;
  gs.max_dt = 0.5;
  TwoLayerResult r{mode.sigma.real(), 0, d.k_max, nonlinear_growth(c, column, mode, fp.grid, gs)};
  r.sigma_nl = r.run.sigma;
  std::printf("[two-layer] delta %.4f H, grid %d x %d, lambda %.5f H: sigma_linear %.6e, sigma_nonlinear %.6e 1/s "
              "(%+.3f%%); early %.6e late %.6e; M %.3e -> %.3e; %ld steps, %.1f s wall\n",
              delta / kH, nx, nz, W / kH, r.sigma_lin, r.sigma_nl, 100 * (r.sigma_nl / r.sigma_lin - 1),
              r.run.sigma_early, r.run.sigma_late, r.run.m0, r.run.m_end, r.run.steps, r.run.wall_s);
  return r;
}

}  // namespace

TEST(LinearVsNonlinearGrowth, TwoLayerEqualViscosity) {
  if (scan_requested()) {
    for (auto [nx, nz] : {std::pair{16, 32}, std::pair{32, 64}, std::pair{48, 96}}) (void)two_layer(nx, nz, 0.05);
    // a thinner interface (delta = 0.025 H): 1.6 and 3.2 cells per delta
    for (auto [nx, nz] : {std::pair{32, 64}, std::pair{64, 128}}) (void)two_layer(nx, nz, 0.025);
  }
  const auto r = two_layer(32, 64, 0.05);
  EXPECT_GT(r.sigma_lin, 0.0);
  EXPECT_NEAR(r.sigma_nl / r.sigma_lin, 1.0, 0.03);
  EXPECT_NEAR(r.run.sigma_early / r.run.sigma_late, 1.0, 0.01) << "exponential, not yet nonlinear";
}

// ---------------------------------------------------------------------------------------------
// 2. Frozen self-induced base state
// ---------------------------------------------------------------------------------------------
namespace {


struct SelfInducedResult {
  double sigma_lin, sigma_nl, k, lambda_over_H, si, sigma_lin_fine;
  GrowthRun run;
};

SelfInducedResult self_induced(int nx, int nz, int n_cheb = 64, const char* label = "",
                               const std::function<void(GrowthSettings&)>& tweak = {}, double t_star = 35.0) {
  const std::string file = source("cases/self_induced_H20_R1.5.toml");
  // Literature closures (calibration/default.toml): the regimes and numbers verified here were chosen with them.
  const std::vector<std::string> grid = {"continuum.nx=" + std::to_string(nx), "continuum.nz=" + std::to_string(nz),
                                         "continuum.calibration=default"};
  const granrt::Case probe = granrt::load_case(file, grid);
  const auto model = st::ColumnModel::from_case(probe);
  // The base column on the continuum's own nz cells (what the continuum evolves as its x-mean while no
  // lateral structure grows), frozen at t*.
  st::BaseColumn col(probe, model, nz);
  col.advance(t_star);
  st::FreezeOptions fo;
  fo.n_cheb = n_cheb;
  const auto fp = st::freeze_profiles(model, st::profile_from_cells(col.grid(), col.c()), t_star, fo, &col.c());
  const st::PerturbationOperator op(fp);
  st::DispersionSettings ds;
  ds.n_k = 24;
  ds.k_tolerance = 1e-5;
  const auto d = st::dispersion(op, ds, model.H);
  const st::Mode mode = op.leading_mode(d.k_max);
  // Reference only: sigma at the same k on a fine base column (the base state's own resolution error).
  st::BaseColumn fine(probe, model, 200);
  fine.advance(t_star);
  const auto fpf = st::freeze_profiles(model, st::profile_from_cells(fine.grid(), fine.c()), t_star, fo, &fine.c());
  const double sigma_fine = st::PerturbationOperator(fpf).leading_growth_rate(d.k_max).real();

  const double d_small = probe.real("material.d_small");
  const double W = 2 * std::numbers::pi / d.k_max;
  char wset[64];
  std::snprintf(wset, sizeof wset, "geometry.W=%.12g", W / d_small);
  std::vector<std::string> sets = grid;
  sets.push_back(wset);
  const granrt::Case c = granrt::load_case(file, sets);
  GrowthSettings gs;
  gs.freeze_base = true;
  gs.t_end = 16.0;
  gs.t_fit0 = 4.0;
  gs.sample = 0.5;
  if (tweak) tweak(gs);
  SelfInducedResult r{mode.sigma.real(), 0, d.k_max, d.lambda_max_over_H, col.segregation_index(), sigma_fine,
                      nonlinear_growth(c, col.c(), mode, fp.grid, gs)};
  r.sigma_nl = r.run.sigma;
  std::printf("[self-induced%s t* = %.0f s, SI %.3f] grid %d x %d (N = %d), lambda %.4f H: sigma_linear %.6e, "
              "sigma_nonlinear %.6e 1/s (%+.3f%%); early %.6e late %.6e; M %.3e -> %.3e; base drift %.1e (max|c'| %.1e); %ld steps, "
              "%ld Stokes solves, %.1f s wall; [fine base nz = 200: sigma_linear(k) %.6e]\n",
              label, t_star, r.si, nx, nz, n_cheb, r.lambda_over_H, r.sigma_lin, r.sigma_nl,
              100 * (r.sigma_nl / r.sigma_lin - 1), r.run.sigma_early, r.run.sigma_late, r.run.m0, r.run.m_end,
              r.run.mean_drift, r.run.pert_max, r.run.steps, r.run.stokes_solves, r.run.wall_s, r.sigma_lin_fine);
  return r;
}

}  // namespace

TEST(LinearVsNonlinearGrowth, FrozenSelfInducedBaseState) {
  if (scan_requested()) {
    for (auto [nx, nz] : {std::pair{16, 16}, std::pair{24, 32}, std::pair{48, 64}})
      for (int n : {64, 128}) (void)self_induced(nx, nz, n);
    // sensitivity of the measurement itself (time error, amplitude, fit window)
    (void)self_induced(24, 32, 64, " rtol 1e-8", [](GrowthSettings& s) { s.rtol = 1e-8; s.atol = 1e-12; });
    (void)self_induced(24, 32, 64, " eps 1e-3", [](GrowthSettings& s) { s.eps = 1e-3; });
    (void)self_induced(24, 32, 64, " window 8-24 s", [](GrowthSettings& s) { s.t_fit0 = 8; s.t_end = 24; });
    // the flagship demo resolution: dx = W/64 = 3.1 d (10.4 cells per wavelength here), dz = 1.25 d, rtol 1e-4
    (void)self_induced(10, 16, 64, " flagship resolution (rtol 1e-4)", [](GrowthSettings& s) {
      s.rtol = 1e-4;
      s.atol = 1e-7;
    });
    (void)self_induced(24, 32, 64, " base evolving (no freeze)", [](GrowthSettings& s) { s.freeze_base = false; });
    (void)self_induced(24, 32, 64, "", {}, 25.0);
  }
  // t* = 35 s (SI 0.87, sigma ~ 0.23 1/s) and t* = 45 s (SI 0.93, sigma ~ 0.27 1/s): both segregated and unstable.
  for (double t_star : {35.0, 45.0}) {
    const auto r = self_induced(24, 32, 64, "", {}, t_star);
    EXPECT_GT(r.sigma_lin, 0.0);
    EXPECT_NEAR(r.sigma_nl / r.sigma_lin, 1.0, 0.03) << "t* = " << t_star;
    EXPECT_NEAR(r.run.sigma_early / r.run.sigma_late, 1.0, 0.01) << "exponential, not yet nonlinear; t* = " << t_star;
    // The base is held: its x-mean moves only by the quadratic mean-field correction of the perturbation
    // (measured drift / max|c'|^2 = 1.3 at t* = 35 s, 1.1 at 45 s), not by the O(1) evolution of the base (0.34 over the
    // same 16 s without the frozen-base source).
    EXPECT_LT(r.run.mean_drift, 10 * r.run.pert_max * r.run.pert_max) << "t* = " << t_star;
  }
}

// The frozen-base source makes the base column an exact steady state of the solver (segregation,
// diffusion, mu(I) Stokes all active), while the same column without it keeps evolving; the source sums to
// zero (the large-grain volume is conserved); a base of the wrong size is refused.
TEST(FrozenBase, BaseColumnIsSteadyState) {
  const granrt::Case c = granrt::load_case(source("cases/self_induced_H20_R1.5.toml"),
                                           {"continuum.nx=8", "continuum.nz=16", "geometry.W=32",
                                            "continuum.calibration=default"});
  const auto model = st::ColumnModel::from_case(c);
  st::BaseColumn col(c, model, 16);
  col.advance(35.0);
  const CalibrationFile cal = load_calibration(c.str("continuum.calibration"));
  diag::Grid g;
  g.nx = 8;
  g.nz = 16;
  g.W = c.length_m("geometry.W");
  g.H = c.length_m("geometry.H");
  std::shared_ptr<const BaseFlow> base(make_base_flow(c, cal, g));
  PetscSession::ensure_initialized();
  auto closures =
      std::make_shared<ClosureCoefficients>(g, Material::from_case(c), cal, base, ClosureCoefficients::Switches::from_case(c));
  TransverseFlow flow(c, cal, g, base, {});
  TransportProblem pb;
  pb.grid = g;
  pb.coefficients = [closures](const std::vector<double>& cc, double tt, TransportCoefficients& out) { (*closures)(cc, tt, out); };
  pb.diffusion = true;
  pb.velocity = [&flow](const std::vector<double>& cc, double, FaceVelocity& uw) { flow.solve(cc, uw); };
  std::vector<double> cb(g.size());
  for (int k = 0; k < g.nz; ++k)
    for (int i = 0; i < g.nx; ++i) cb[g.index(i, k)] = col.c()[static_cast<size_t>(k)];
  EXPECT_THROW(frozen_base_source(pb, std::vector<double>(3, 0.5)), granrt::InputError);

  std::vector<double> s(g.size(), 0.0);
  const SourceFn src = frozen_base_source(pb, cb);
  src(0.0, s);
  double sum = 0, smax = 0;
  for (double x : s) {
    sum += x;
    smax = std::max(smax, std::abs(x));
  }
  EXPECT_GT(smax, 1e-4) << "the base column is far from steady (it is still segregating)";
  EXPECT_LT(std::abs(sum), 1e-12 * smax * static_cast<double>(s.size()));

  auto drift = [&](bool freeze) {
    TransportProblem p = pb;
    if (freeze) p.source = src;
    ImexOptions o;
    ImexIntegrator integ(p, o);
    integ.initialize(0.0, cb);
    integ.advance(5.0);
    double d = 0;
    for (size_t j = 0; j < cb.size(); ++j) d = std::max(d, std::abs(integ.state()[j] - cb[j]));
    return d;
  };
  const double frozen = drift(true), free = drift(false);
  std::printf("[frozen base] max |c(5 s) - c_b|: %.2e with the source, %.2e without; max|F(c_b)| %.2e 1/s\n", frozen,
              free, smax);
  EXPECT_LT(frozen, 1e-12);
  EXPECT_GT(free, 1e-3);
}
