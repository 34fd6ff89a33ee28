// Pair coefficients (model.md §2): k_n = m_eff (pi^2 + ln^2 e)/t_c^2 and
// gamma_n = -2 m_eff ln e / t_c reproduce the paper's small–small values
// k_n = 7.32e4 N/m and gamma_n = 0.206 kg/s, and the base pairs use the moving
// particle's mass (m_eff doubles for a small grain on the base).
// Finding: with d = 6 mm, rho = 1308 kg/m^3, e = 0.87, t_c = 1e-4 s the formula gives
// k_n = 7.3145e4 N/m exactly, which rounds to 7.31e4; the quoted 7.32e4 is 0.076% higher
// (double rounding 7.3145 -> 7.315 -> 7.32). The test therefore checks the formula to
// round-off and the quoted value to 0.1% (k_n) and half a unit of the last digit (gamma_n).
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "dem_test_support.hpp"
#include "granrt/errors.hpp"

using namespace granrt::dem;

TEST(PairCoefficients, SmallSmallReproducesPaperValues) {
  const DemParameters p = test::paper_parameters();
  const PairCoefficient& c = p.coefficients(kSmall, kSmall);
  const double m_eff = 0.5 * 1308.0 * std::numbers::pi * std::pow(6e-3, 3) / 6.0;
  const double lne = std::log(0.87);
  EXPECT_NEAR(c.k_n, m_eff * (std::numbers::pi * std::numbers::pi + lne * lne) / 1e-8, 1e-10 * c.k_n);
  EXPECT_NEAR(c.k_n, 7.3145e4, 0.5);
  EXPECT_NEAR(c.k_n / 7.32e4, 1.0, 1e-3);
  EXPECT_NEAR(c.gamma_n, 0.206, 0.0005);
  EXPECT_NEAR(c.k_t / c.k_n, 2.0 / 7.0, 1e-15);
  EXPECT_DOUBLE_EQ(c.mu, 0.7);
}

TEST(PairCoefficients, EffectiveMassesPerSpeciesPair) {
  const DemParameters p = test::paper_parameters();
  const double ms = 1308.0 * std::numbers::pi * std::pow(6e-3, 3) / 6.0;
  const double ml = 1.5 * 1308.0 * std::numbers::pi * std::pow(12e-3, 3) / 6.0;
  EXPECT_NEAR(p.coefficients(kSmall, kSmall).m_eff, ms / 2, 1e-15);
  EXPECT_NEAR(p.coefficients(kSmall, kLarge).m_eff, ms * ml / (ms + ml), 1e-15);
  EXPECT_NEAR(p.coefficients(kLarge, kLarge).m_eff, ml / 2, 1e-15);
  EXPECT_NEAR(p.coefficients(kSmall, kBase).m_eff, ms, 1e-15);
  EXPECT_NEAR(p.coefficients(kLarge, kBase).m_eff, ml, 1e-15);
  EXPECT_EQ(p.coefficients(kBase, kBase).k_n, 0.0);  // base–base never interacts
  // Same t_c and e for every pair: k_n / m_eff is the same.
  const double w2 = p.coefficients(kSmall, kSmall).k_n / p.coefficients(kSmall, kSmall).m_eff;
  for (auto [a, b] : {std::pair{kSmall, kLarge}, {kLarge, kLarge}, {kSmall, kBase}, {kLarge, kBase}})
    EXPECT_NEAR(p.coefficients(a, b).k_n / p.coefficients(a, b).m_eff / w2, 1.0, 1e-14);
}

TEST(PairCoefficients, UnstableTimeStepIsRejected) {
  granrt::Case c;
  c.set("dem.dt_over_contact_time", 0.9);  // omega dt ~ pi 0.9 / 0.95^1.5 > 2
  EXPECT_THROW(DemParameters::from_case(c), granrt::InputError);
  c.set("dem.allow_unstable_dt", true);
  EXPECT_NO_THROW(DemParameters::from_case(c));
}

TEST(PairCoefficients, BoxTooSmallForLargestParticlePlusSkin) {
  granrt::Case c;
  c.set("geometry.L", 5.0);  // < 3 (2 r_max + skin) = 3 (2.1 + 0.25) d
  EXPECT_THROW(DemParameters::from_case(c), granrt::InputError);
}
