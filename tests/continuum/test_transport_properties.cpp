// Transport invariants: divergence-free faces, mass conservation to round-off over many
// adaptive IMEX steps with the calibrated closures, and bounds 0 <= c <= 1 on a sharp
// front with strong segregation and advection (no clipping anywhere in the code).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <numbers>

#include "granrt/continuum/closures/calibration_file.hpp"
#include "granrt/continuum/transport/imex_integrator.hpp"
#include "granrt/diagnostics/segregation.hpp"

using namespace granrt::continuum;
using granrt::diag::Grid;

namespace {
constexpr double pi = std::numbers::pi;
constexpr double eps = 2.220446049250313e-16;

FaceVelocity rolls(const Grid& g, double A, int nwaves) {
  return FaceVelocity::from_streamfunction(g, [&](double x, double z) {
    return A * std::sin(2 * pi * nwaves * x / g.W) * std::sin(pi * z / g.H);
  });
}

std::vector<double> sharp_two_layer(const Grid& g, double amp) {
  std::vector<double> c(g.size());
  for (int k = 0; k < g.nz; ++k)
    for (int i = 0; i < g.nx; ++i)
      c[g.index(i, k)] = g.z(k) > 0.5 * g.H + amp * g.H * std::sin(2 * pi * g.x(i) / g.W) ? 1.0 : 0.0;
  return c;
}
}  // namespace

TEST(FaceVelocity, StreamfunctionFieldIsDivergenceFreeWithImpermeableWalls) {
  Grid g{24, 12, 2.0, 1.0};
  const FaceVelocity uw = rolls(g, 0.3, 2);
  EXPECT_GT(uw.max_speed(), 0.5);
  EXPECT_LT(uw.max_divergence(), 1e-13 * uw.max_speed() / g.dz());
  for (int i = 0; i < g.nx; ++i) {
    EXPECT_EQ(uw.Wz(i, 0), 0.0);
    EXPECT_EQ(uw.Wz(i, g.nz), 0.0);
  }
}

TEST(Transport, MassConservedToRoundOffWithCalibratedClosures) {
  const CalibrationFile cal = load_calibration("default");
  Material m;
  m.theta = 23.0 * pi / 180.0;
  const double d = m.d_small;
  Grid g{40, 16, 80 * d, 20 * d};
  auto bf = std::make_shared<ColumnBaseFlow>(g, m, cal.mu_of_i, cal.packing, cal.viscosity.surface_layer);
  ClosureCoefficients coef(g, m, cal, bf, {});
  TransportProblem pb;
  pb.grid = g;
  pb.coefficients = coef;
  pb.coefficients_depend_on_c = coef.depends_on_c();
  const FaceVelocity base = rolls(g, 2e-4, 2);  // |w| ~ 5e-3 m/s ~ w_s
  pb.velocity = [base](const std::vector<double>&, double t, FaceVelocity& uw) {
    uw = base;
    const double s = std::cos(0.3 * t);
    for (double& x : uw.u) x *= s;
    for (double& x : uw.w) x *= s;
  };
  ImexIntegrator integ(pb, ImexOptions{});  // case defaults: rtol 1e-4, atol 1e-7, max_dt 0.5 s
  std::vector<double> c0(g.size());
  for (int k = 0; k < g.nz; ++k)
    for (int i = 0; i < g.nx; ++i)
      c0[g.index(i, k)] = 0.5 + 0.45 * std::tanh((g.z(k) - 0.5 * g.H - 2 * d * std::cos(2 * pi * g.x(i) / g.W)) / (2 * d));
  integ.initialize(0.0, c0);
  const TransportOperator& op = integ.transport();
  const double V0 = op.large_volume(c0), Vs0 = g.W * g.H - V0;
  double worst = 0.0, worst_small = 0.0;
  for (int n = 1; n <= 20; ++n) {
    integ.advance(3.0 * n);
    const double V = op.large_volume(integ.state());
    worst = std::max(worst, std::fabs(V - V0) / V0);
    double Vs = 0.0;
    for (double c : integ.state()) Vs += (1.0 - c) * g.dx() * g.dz();
    worst_small = std::max(worst_small, std::fabs(Vs - Vs0) / Vs0);
  }
  const IntegratorStats st = integ.stats();
  std::printf("steps %ld, newton %ld, gmres %ld; relative mass error large %.2e small %.2e\n", st.steps, st.newton_iters,
              st.linear_iters, worst, worst_small);
  EXPECT_GE(st.steps, 100);  // "many steps"
  EXPECT_LT(worst, 1e-12);
  EXPECT_LT(worst_small, 1e-12);
  // The flow did something: segregation moved the interface.
  double change = 0.0;
  for (size_t j = 0; j < c0.size(); ++j) change = std::max(change, std::fabs(integ.state()[j] - c0[j]));
  EXPECT_GT(change, 0.1);
}

TEST(Transport, ForwardEulerAtTheCflLimitKeepsBoundsExactly) {
  // Sharp front, large grains pushed down through the small ones (w_s < 0) while rolls
  // fold the interface: the semi-discrete operator with forward Euler at
  // dt = (1/2) / rate must keep 0 <= c <= 1 up to round-off of the divergence.
  Grid g{64, 32, 2.0, 1.0};
  TransportOperator op(g, Limiter::koren);
  const FaceVelocity uw = rolls(g, 0.25, 1);
  std::vector<double> ws(g.size() + g.nx, -0.8);
  std::vector<double> c = sharp_two_layer(g, 0.1), r;
  const double dt = op.explicit_stable_dt(uw, ws, 0.5);
  double lo = 0.0, hi = 1.0;
  int steps = 0;
  for (double t = 0; t < 2.0; t += dt, ++steps) {
    op.explicit_rhs(c, uw, ws, r);
    for (size_t j = 0; j < c.size(); ++j) c[j] += dt * r[j];
    lo = std::min(lo, *std::min_element(c.begin(), c.end()));
    hi = std::max(hi, *std::max_element(c.begin(), c.end()));
  }
  std::printf("forward Euler, %d steps at the CFL limit: min c = %.3e, max c - 1 = %.3e\n", steps, lo, hi - 1.0);
  EXPECT_GE(lo, -8 * eps);
  EXPECT_LE(hi, 1.0 + 8 * eps);
  double mixed = 0;
  for (double x : c) mixed += x > 0.05 && x < 0.95;
  EXPECT_GT(mixed, 50);  // the front did move and fold
}

// Adaptive ARKODE runs on the same sharp front. Explicit only (no diffusion): SSPRK(3,3)
// is a convex combination of forward-Euler steps, so the bound is exact (round-off).
// IMEX with diffusion: ARK3(2)4L is not SSP; the bound holds to the temporal error, which
// the error control keeps below atol here (a finding, not a guarantee: see transport/imex_integrator.hpp).
TEST(Transport, AdaptiveIntegrationKeepsBoundsOnASharpFront) {
  for (bool diffusion : {false, true}) {
    Grid g{64, 32, 2.0, 1.0};
    TransportProblem pb;
    pb.grid = g;
    pb.coefficients = constant_coefficients(g, -0.8, diffusion ? 1e-4 : 0.0, diffusion ? 1e-4 : 0.0);
    pb.coefficients_depend_on_c = false;
    pb.diffusion = diffusion;
    const FaceVelocity uw = rolls(g, 0.25, 1);
    pb.velocity = [uw](const std::vector<double>&, double, FaceVelocity& out) { out = uw; };
    ImexOptions opt;
    opt.rtol = 1e-4;
    opt.atol = 1e-7;
    ImexIntegrator integ(pb, opt);
    integ.initialize(0.0, sharp_two_layer(g, 0.1));
    double lo = 0.0, hi = 1.0;
    for (int n = 1; n <= 40; ++n) {
      integ.advance(0.05 * n);
      lo = std::min(lo, *std::min_element(integ.state().begin(), integ.state().end()));
      hi = std::max(hi, *std::max_element(integ.state().begin(), integ.state().end()));
    }
    std::printf("%s, %ld steps: min c = %.3e, max c - 1 = %.3e\n", diffusion ? "IMEX ARK3(2)4L" : "SSPRK(3,3)",
                integ.stats().steps, lo, hi - 1.0);
    if (!diffusion) {
      EXPECT_GE(lo, -8 * eps);
      EXPECT_LE(hi, 1.0 + 8 * eps);
    } else {
      EXPECT_GE(lo, -opt.atol);
      EXPECT_LE(hi, 1.0 + opt.atol);
    }
  }
}

// The column term of w_s (closures/segregation_velocity.hpp): at every interior z-face of column
// i the closure adds column_drift(SI_i), SI_i the segregation index of column i alone weighted by
// the base flow's solid fraction, and nothing else changes. Three columns: mixed (SI = 0: no
// shift), fully separated (SI = 1: the clamped value), and a partly segregated tanh profile
// (0 < SI < 1, where the phi weighting changes SI, so the check sees which weighting is used).
TEST(ClosureCoefficients, ColumnTermShiftsEveryInteriorFaceOfAColumnByItsColumnDrift) {
  const CalibrationFile cal0 = load_calibration("default");
  ASSERT_EQ(cal0.segregation.C_SI, 0.0);
  CalibrationFile cal1 = cal0;
  cal1.segregation.C_SI = 0.01;
  Material m;
  m.theta = 23.0 * pi / 180.0;
  const double d = m.d_small;
  const Grid g{3, 20, 3 * 4 * d, 20 * d};
  auto bf = std::make_shared<ColumnBaseFlow>(g, m, cal0.mu_of_i, cal0.packing, cal0.viscosity.surface_layer);
  const ClosureCoefficients coef0(g, m, cal0, bf, {}), coef1(g, m, cal1, bf, {});
  std::vector<double> c(g.size());
  for (int k = 0; k < g.nz; ++k) {
    c[g.index(0, k)] = 0.5;
    c[g.index(1, k)] = g.z(k) > 0.5 * g.H ? 1.0 : 0.0;
    c[g.index(2, k)] = 0.5 + 0.45 * std::tanh((g.z(k) - 0.5 * g.H) / (3 * d));
  }
  TransportCoefficients t0, t1;
  coef0(c, 0.0, t0);
  coef1(c, 0.0, t1);
  // The expected SI: the base flow of this c, its phi as the weights.
  BaseFlowState st;
  bf->compute(c, st);
  granrt::diag::Field cf(g), phi(g);
  cf.v = c;
  phi.v = st.phi;
  const std::vector<double> si = granrt::diag::column_segregation_index(cf, &phi);
  ASSERT_EQ(si.size(), 3u);
  EXPECT_NEAR(si[0], 0.0, 1e-12);
  EXPECT_NEAR(si[1], 1.0, 1e-12);  // pure phases: phi uniform within each, z_l - z_s = H/2
  EXPECT_GT(si[2], 0.2);
  EXPECT_LT(si[2], 0.99);
  const SegregationVelocity& seg = cal1.segregation;
  const double expected[3] = {seg.column_drift(si[0], m), seg.column_drift(si[1], m), seg.column_drift(si[2], m)};
  EXPECT_EQ(expected[0], 0.0);
  EXPECT_NEAR(expected[1], 0.01 * std::sqrt(m.gravity * d) * std::log(1e-3), 1e-15);  // clamped
  // The phi weighting matters for column 2: the unweighted SI would shift w_s by a different amount.
  const double unweighted = seg.column_drift(granrt::diag::column_segregation_index(cf)[2], m);
  EXPECT_GT(std::fabs(unweighted - expected[2]), 1e-9) << "the check cannot tell the weightings apart";
  double wmax = 0;
  for (double w : t0.ws) wmax = std::max(wmax, std::fabs(w));
  const double tol = 64 * eps * (wmax + std::fabs(expected[1]));  // round-off of one addition
  for (int i = 0; i < g.nx; ++i) {
    for (int k = 1; k < g.nz; ++k) {
      const size_t f = static_cast<size_t>(i) + static_cast<size_t>(g.nx) * k;
      EXPECT_NEAR(t1.ws[f] - t0.ws[f], expected[i], tol) << "column " << i << " face " << k;
      EXPECT_EQ(t1.Dz[f], t0.Dz[f]);  // the term is in w_s only
    }
    // The walls carry no flux: nothing stored there either.
    for (int k : {0, g.nz}) {
      const size_t f = static_cast<size_t>(i) + static_cast<size_t>(g.nx) * k;
      EXPECT_EQ(t1.ws[f], t0.ws[f]) << "column " << i << " wall face " << k;
    }
  }
  EXPECT_EQ(t1.Dx, t0.Dx);
}

// The basal wall term of w_s (closures/segregation_velocity.hpp): at every interior z-face, at the
// height z_k = k dz above the base, the closure adds C_wall sqrt(g d_small) exp(-z_k / (l_wall d_small))
// in every column alike, whatever c is; the walls carry no flux and D is untouched.
TEST(ClosureCoefficients, WallTermShiftsEachFaceByItsHeightAboveTheBase) {
  const CalibrationFile cal0 = load_calibration("default");
  ASSERT_EQ(cal0.segregation.C_wall, 0.0);
  CalibrationFile cal1 = cal0;
  cal1.segregation.C_wall = 0.05;
  cal1.segregation.l_wall = 1.5;
  Material m;
  m.theta = 23.0 * pi / 180.0;
  const double d = m.d_small;
  const Grid g{2, 20, 2 * 4 * d, 20 * d};
  auto bf = std::make_shared<ColumnBaseFlow>(g, m, cal0.mu_of_i, cal0.packing, cal0.viscosity.surface_layer);
  const ClosureCoefficients coef0(g, m, cal0, bf, {}), coef1(g, m, cal1, bf, {});
  std::vector<double> c(g.size());
  for (int k = 0; k < g.nz; ++k) c[g.index(0, k)] = 0.5, c[g.index(1, k)] = g.z(k) > 0.5 * g.H ? 0.9 : 0.1;
  TransportCoefficients t0, t1;
  coef0(c, 0.0, t0);
  coef1(c, 0.0, t1);
  double wmax = 0;
  for (double w : t0.ws) wmax = std::max(wmax, std::fabs(w));
  for (int i = 0; i < g.nx; ++i) {
    for (int k = 1; k < g.nz; ++k) {
      const size_t f = static_cast<size_t>(i) + static_cast<size_t>(g.nx) * k;
      const double expected = 0.05 * std::sqrt(m.gravity * d) * std::exp(-k * g.dz() / (1.5 * d));  // from the formula
      EXPECT_NEAR(t1.ws[f] - t0.ws[f], expected, 64 * eps * (wmax + expected)) << "column " << i << " face " << k;
      EXPECT_EQ(t1.Dz[f], t0.Dz[f]);
    }
    for (int k : {0, g.nz}) {
      const size_t f = static_cast<size_t>(i) + static_cast<size_t>(g.nx) * k;
      EXPECT_EQ(t1.ws[f], t0.ws[f]) << "wall face " << k;
    }
  }
  EXPECT_EQ(t1.Dx, t0.Dx);
}
