// Linear Rayleigh–Taylor of two superposed equal-viscosity layers: the collocation operator
// (variable-viscosity Stokes + linearised concentration, W eliminated) against the analytic
// layered-Stokes result (benchmarks/rt_linear_equal_viscosity/rt_analytic.hpp, the 8x8 interface system) for all wall
// pairs, within 0.5% (the required accuracy; the measured errors are in docs/stability.md,
// Verification).
//
// Why the numbers must agree: with segregation and diffusion off, sigma c^ = -W dc0/dz, and a
// density step smoothed as tanh((z - z_i)/delta) differs from the sharp interface by
// O((k delta)^2) (the weight dc0/dz is symmetric about z_i, so the O(k delta) term vanishes):
// with delta = 1e-3 b and k b <= 8 that is < 1e-4, far below 0.5%. Collocation (sinh-clustered,
// N = 64) converges spectrally.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "granrt/case.hpp"
#include "granrt/continuum/stability/column_model.hpp"
#include "granrt/continuum/stability/dispersion.hpp"
#include "granrt/continuum/stability/frozen_profiles.hpp"
#include "granrt/continuum/stability/perturbation_operator.hpp"
#include "rt_linear_equal_viscosity/rt_analytic.hpp"
#include "granrt/continuum/stokes/staggered_grid.hpp"

namespace st = granrt::continuum::stability;

namespace {

const double kB = 1.0;          // layer thickness b, m
const double kEta = 1000.0;     // Pa s
const double kRhoS = 1000.0, kRhoL = 1100.0, kG = 9.81;
const double kDelta = 1e-3;     // smoothing width, m

granrt::Case rt_case(const std::string& bottom, const std::string& top) {
  const std::string text = R"(
[geometry]
length_unit = "m"
H = 2.0
W = 20.0
theta_deg = 0.0
gravity = 9.81
[continuum]
bottom_bc = ")" + bottom + R"("
top_bc = ")" + top + R"("
[continuum.model]
viscosity = "constant"
viscosity_value = 1000.0
segregation = false
diffusion = false
density = "linear"
density_small = 1000.0
density_large = 1100.0
)";
  return granrt::parse_case_text(text, "rt-test");
}

st::ColumnProfile tanh_profile() {
  return {[](double z) { return 0.5 * (1 + std::tanh((z - kB) / kDelta)); },
          [](double z) {
            const double t = std::tanh((z - kB) / kDelta);
            return 0.5 * (1 - t * t) / kDelta;
          }};
}

namespace rt = granrt::continuum::rt;
using granrt::continuum::WallBc;

WallBc wall(const std::string& s) { return s == "no_slip" ? WallBc::no_slip : WallBc::free_slip; }

/// Equal layers of thickness b, heavy (rho_l) on top, for the analytic reference.
rt::TwoLayerSetup setup(WallBc bottom, WallBc top, double sign = 1.0) {
  rt::TwoLayerSetup s;
  s.thickness_bottom = s.thickness_top = kB;
  s.viscosity_bottom = s.viscosity_top = kEta;
  s.density_bottom = sign > 0 ? kRhoS : kRhoL;
  s.density_top = sign > 0 ? kRhoL : kRhoS;
  s.gravity = kG;
  s.bottom = bottom;
  s.top = top;
  return s;
}

struct Walls {
  const char* bottom;
  const char* top;
};

}  // namespace

class StabilityRT : public ::testing::TestWithParam<Walls> {};

TEST_P(StabilityRT, GrowthRateAndFastestWavelengthMatchAnalytic) {
  const Walls w = GetParam();
  const auto model = st::ColumnModel::from_case(rt_case(w.bottom, w.top));
  st::FreezeOptions fo;
  fo.n_cheb = 64;
  const auto base = st::freeze_profiles(model, tanh_profile(), 0.0, fo);
  ASSERT_TRUE(base.grid.mapped()) << "a front of width 1e-3 H must be clustered";
  const st::PerturbationOperator op(base);
  const rt::TwoLayerSetup ref_setup = setup(wall(w.bottom), wall(w.top));
  for (double kb : {0.5, 1.0, 2.0, 2.448, 4.0, 8.0}) {
    const double k = kb / kB;
    const double ref = rt::growth_rate(ref_setup, k);
    const auto sg = op.leading_growth_rate(k);
    const double rel = std::abs(sg.real() - ref) / ref;
    std::printf("[rt %s/%s] k b = %5.3f  sigma = %.10g 1/s  analytic = %.10g 1/s  rel.err = %.2e\n", w.bottom, w.top,
                kb, sg.real(), ref, rel);
    EXPECT_GT(ref, 0.0);
    EXPECT_LT(rel, 5e-3) << "k b = " << kb;
    EXPECT_NEAR(sg.imag(), 0.0, 1e-9 * ref) << "RT modes are non-oscillatory";
  }
  // Fastest-growing wavelength.
  st::DispersionSettings ds;
  ds.lambda_min_over_H = 0.4;
  ds.lambda_max_over_H = 10.0;
  ds.n_k = 24;
  ds.k_tolerance = 1e-5;
  const auto d = st::dispersion(op, ds, 2 * kB);
  ASSERT_TRUE(d.interior);
  const rt::FastestGrowingMode fm = rt::fastest_growing_mode(ref_setup, 0.05, 50.0);
  const double lam_ref = 2 * std::numbers::pi / fm.wavenumber;
  const double lam = d.lambda_max_over_H * 2 * kB;
  const double s_ref = fm.growth_rate;
  std::printf("[rt %s/%s] lambda_max = %.6f b (analytic %.6f b, rel.err %.2e); sigma_max = %.8g (analytic %.8g, rel.err %.2e)\n",
              w.bottom, w.top, lam / kB, lam_ref / kB, std::abs(lam - lam_ref) / lam_ref, d.sigma_max, s_ref,
              std::abs(d.sigma_max - s_ref) / s_ref);
  EXPECT_LT(std::abs(lam - lam_ref) / lam_ref, 5e-3);
  EXPECT_LT(std::abs(d.sigma_max - s_ref) / s_ref, 5e-3);
  if (std::string(w.bottom) == "no_slip" && std::string(w.top) == "no_slip") {
    EXPECT_NEAR(lam / kB, 2.567, 5e-3 * 2.567);
  }
}

INSTANTIATE_TEST_SUITE_P(Walls, StabilityRT,
                         ::testing::Values(Walls{"no_slip", "no_slip"}, Walls{"free_slip", "free_slip"},
                                           Walls{"no_slip", "free_slip"}, Walls{"free_slip", "no_slip"}));

// The classical number: equal layers of thickness b between no-slip walls grow fastest at
// lambda = 2.567 b (given to 4 digits, so a tolerance of half a unit in the last digit).
TEST(StabilityRTReference, NoSlipFastestWavelengthIs2567b) {
  const double lam = 2 * std::numbers::pi / rt::fastest_growing_mode(setup(WallBc::no_slip, WallBc::no_slip), 0.05, 50.0).wavenumber;
  std::printf("[rt reference] no-slip/no-slip lambda_max = %.5f b\n", lam);
  EXPECT_NEAR(lam, 2.567, 0.0005);
}

// A stably stratified pair (light on top) has no growing mode: the same operator, flipped profile.
TEST(StabilityRTReference, StableStratificationDecays) {
  const auto model = st::ColumnModel::from_case(rt_case("no_slip", "free_slip"));
  st::FreezeOptions fo;
  fo.n_cheb = 48;
  st::ColumnProfile flipped = {[](double z) { return 0.5 * (1 - std::tanh((z - kB) / kDelta)); },
                               [](double z) {
                                 const double t = std::tanh((z - kB) / kDelta);
                                 return -0.5 * (1 - t * t) / kDelta;
                               }};
  const auto base = st::freeze_profiles(model, flipped, 0.0, fo);
  const st::PerturbationOperator op(base);
  for (double k : {0.5, 2.0, 6.0}) {
    const double ref = rt::growth_rate(setup(WallBc::no_slip, WallBc::free_slip, -1.0), k);
    const auto sg = op.leading_growth_rate(k);
    // All eigenvalues <= 0; the interface mode is the only non-zero one and decays at the analytic rate,
    // the other modes are neutral (sigma = 0: no dynamics away from the interface).
    EXPECT_LE(sg.real(), 1e-9 * std::abs(ref));
    const Eigen::VectorXcd ev = Eigen::EigenSolver<Eigen::MatrixXd>(op.matrix(k), false).eigenvalues();
    double most_negative = 0;
    for (Eigen::Index j = 0; j < ev.size(); ++j) most_negative = std::min(most_negative, ev(j).real());
    EXPECT_LT(std::abs(most_negative - ref) / std::abs(ref), 5e-3);
  }
}
