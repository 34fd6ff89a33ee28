// Linear Rayleigh–Taylor of two superposed equal-viscosity layers: the collocation operator
// (variable-viscosity Stokes + linearised concentration, W eliminated) against the analytic
// Green's-function result (rt_two_layer_reference.hpp) for all wall pairs, within 0.5%
// (the verification tolerance of issue 6).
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
#include "rt_two_layer_reference.hpp"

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

rtref::Wall wall(const std::string& s) { return s == "no_slip" ? rtref::Wall::no_slip : rtref::Wall::free_slip; }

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
  const double gdr = kG * (kRhoL - kRhoS);
  for (double kb : {0.5, 1.0, 2.0, 2.448, 4.0, 8.0}) {
    const double k = kb / kB;
    const double ref = rtref::growth_rate(k, 2 * kB, kB, kEta, gdr, wall(w.bottom), wall(w.top));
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
  const double k_ref = rtref::fastest_k(2 * kB, kB, wall(w.bottom), wall(w.top), 0.05, 50.0);
  const double lam_ref = 2 * std::numbers::pi / k_ref;
  const double lam = d.lambda_max_over_H * 2 * kB;
  const double s_ref = rtref::growth_rate(k_ref, 2 * kB, kB, kEta, gdr, wall(w.bottom), wall(w.top));
  std::printf("[rt %s/%s] lambda_max = %.6f b (analytic %.6f b, rel.err %.2e); sigma_max = %.8g (analytic %.8g, rel.err %.2e)\n",
              w.bottom, w.top, lam / kB, lam_ref / kB, std::abs(lam - lam_ref) / lam_ref, d.sigma_max, s_ref,
              std::abs(d.sigma_max - s_ref) / s_ref);
  EXPECT_LT(std::abs(lam - lam_ref) / lam_ref, 5e-3);
  EXPECT_LT(std::abs(d.sigma_max - s_ref) / s_ref, 5e-3);
}

INSTANTIATE_TEST_SUITE_P(Walls, StabilityRT,
                         ::testing::Values(Walls{"no_slip", "no_slip"}, Walls{"free_slip", "free_slip"},
                                           Walls{"no_slip", "free_slip"}, Walls{"free_slip", "no_slip"}));

// The classical number: equal layers of thickness b between no-slip walls grow fastest at
// lambda = 2.567 b (given to 4 digits, so a tolerance of half a unit in the last digit).
TEST(StabilityRTReference, NoSlipFastestWavelengthIs2567b) {
  const double k = rtref::fastest_k(2.0, 1.0, rtref::Wall::no_slip, rtref::Wall::no_slip, 0.05, 50.0);
  const double lam = 2 * std::numbers::pi / k;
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
    const double ref = rtref::growth_rate(k, 2 * kB, kB, kEta, -kG * (kRhoL - kRhoS), rtref::Wall::no_slip,
                                          rtref::Wall::free_slip);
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
