// Closures: mu(I) and its inverse, packing/density, segregation-velocity conventions, diffusivity.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "granrt/continuum/closures/diffusivity.hpp"
#include "granrt/continuum/closures/mu_of_i.hpp"
#include "granrt/continuum/closures/packing.hpp"
#include "granrt/continuum/closures/segregation_velocity.hpp"
#include "granrt/continuum/closures/material.hpp"
#include "granrt/errors.hpp"

using namespace granrt::continuum;

TEST(MuOfI, LimitsAndInverseRoundTrip) {
  MuOfI r;  // Jop 2006
  EXPECT_DOUBLE_EQ(r.mu(0.0), r.mu_s);
  EXPECT_NEAR(r.mu(1e12), r.mu_2, 1e-10);
  EXPECT_DOUBLE_EQ(r.mu(r.I_0), 0.5 * (r.mu_s + r.mu_2));  // half-way at I = I_0
  for (double I : {1e-4, 0.01, 0.1, 0.279, 1.0, 10.0}) {
    // round-off amplified by the conditioning of (mu - mu_s)/(mu_2 - mu): <= ~1e-12 relative here
    EXPECT_NEAR(r.inverse(r.mu(I)), I, 1e-11 * I) << "I = " << I;
    // derivative against a central difference (truncation ~ h^2 mu''' ~ 1e-10)
    const double h = 1e-5 * I;
    EXPECT_NEAR(r.dmu_dI(I), (r.mu(I + h) - r.mu(I - h)) / (2 * h), 1e-6 * r.dmu_dI(I));
  }
  EXPECT_THROW(r.inverse(r.mu_s), granrt::InputError);
  EXPECT_THROW(r.inverse(r.mu_2), granrt::InputError);
  EXPECT_THROW(r.inverse(0.1), granrt::InputError);
}

TEST(MuOfI, SlopeRangeIsRefusedWithTheAdmissibleAngles) {
  MuOfI r;
  const double deg = std::numbers::pi / 180.0;
  const double I = r.I_of_slope(23.0 * deg);
  EXPECT_NEAR(I, r.I_0 * (std::tan(23 * deg) - r.mu_s) / (r.mu_2 - std::tan(23 * deg)), 1e-15);
  try {
    r.I_of_slope(20.0 * deg);  // tan 20 = 0.364 < mu_s
    FAIL() << "expected InputError";
  } catch (const granrt::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("geometry.theta_deg"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("20.9"), std::string::npos) << e.what();  // atan(0.383) = 20.96 deg
  }
  EXPECT_THROW(r.I_of_slope(33.0 * deg), granrt::InputError);  // tan 33 = 0.649 > mu_2
}

TEST(Packing, QuadraticExcessAndBulkDensity) {
  Packing p{0.60, 0.58, 0.02};
  EXPECT_DOUBLE_EQ(p.phi(0.0), 0.60);
  EXPECT_DOUBLE_EQ(p.phi(1.0), 0.58);
  EXPECT_DOUBLE_EQ(p.phi(0.5), 0.59 + 0.02);
  Material m;  // rho_s 1308, R_rho 1.5
  EXPECT_DOUBLE_EQ(p.bulk_density(0.0, m), 0.60 * 1308.0);
  EXPECT_DOUBLE_EQ(p.bulk_density(1.0, m), 0.58 * 1.5 * 1308.0);
  EXPECT_DOUBLE_EQ(p.bulk_density(0.25, m), p.phi(0.25) * (0.75 * 1308.0 + 0.25 * 1962.0));
  EXPECT_NO_THROW(p.validate("test"));
  Packing bad{0.60, 0.60, 0.2};  // phi(1/2) = 0.8 > 0.74
  EXPECT_THROW(bad.validate("test"), granrt::InputError);
}

TEST(SegregationVelocity, FanLawValuesSignAndFluxConvention) {
  Material m;
  m.size_ratio = 2.0;
  m.density_ratio = 1.5;
  SegregationVelocity s;  // fan, C_size 0.26, C_dens 0.081, length d_small
  const double gd = 10.0;
  const double expected = gd * m.d_small * (0.26 * std::log(2.0) - 0.081 * std::log(1.5));
  EXPECT_DOUBLE_EQ(s.w_s(0.3, gd, 100.0, m), expected);
  EXPECT_GT(expected, 0.0);  // size wins at R_d = 2, R_rho = 1.5 (model.md §1)
  // The (1 - c) lives in the flux: F = w_s c (1 - c), no extra factor inside w_s.
  EXPECT_DOUBLE_EQ(s.w_s(0.0, gd, 0.0, m), s.w_s(0.9, gd, 0.0, m));
  EXPECT_DOUBLE_EQ(s.flux(0.3, gd, 0.0, m), expected * 0.3 * 0.7);
  // Density alone moves large (dense) grains down; size and density cancel at
  // ln R_rho / ln R_d = 0.26 / 0.081.
  m.size_ratio = 1.0;
  EXPECT_LT(s.w_s(0.5, gd, 0.0, m), 0.0);
  m.size_ratio = 2.0;
  m.density_ratio = std::exp(0.26 / 0.081 * std::log(2.0));
  EXPECT_NEAR(s.w_s(0.5, gd, 0.0, m), 0.0, 1e-15);
}

TEST(SegregationVelocity, DuanLawChangesSignWithConcentration) {
  Material m;
  SegregationVelocity s;
  s.law = SegregationLaw::duan;
  s.C_size_c = -0.5;  // size effect weakens with c
  const double A = 0.26 * std::log(2.0) - 0.081 * std::log(1.5), B = -0.5 * std::log(2.0);
  const double cstar = -A / B;
  ASSERT_GT(cstar, 0.0);
  ASSERT_LT(cstar, 1.0);
  EXPECT_GT(s.w_s(cstar - 0.05, 1.0, 0.0, m), 0.0);
  EXPECT_LT(s.w_s(cstar + 0.05, 1.0, 0.0, m), 0.0);
  EXPECT_NEAR(s.w_s(cstar, 1.0, 0.0, m), 0.0, 1e-16);
  // dws/dc against a central difference (w_s is linear in c: exact up to round-off)
  EXPECT_NEAR(s.dws_dc(0.4, 3.0, 0.0, m), (s.w_s(0.41, 3.0, 0.0, m) - s.w_s(0.39, 3.0, 0.0, m)) / 0.02, 1e-12);
}

TEST(SegregationVelocity, AsymmetricLawIsConvexAndReducesToFan) {
  Material m;  // R_d = 2, R_rho = 1.5
  SegregationVelocity fan, s;
  s.law = SegregationLaw::asymmetric;
  // beta = 0: the fan law at every c.
  for (double c : {0.0, 0.3, 0.8, 1.0}) EXPECT_DOUBLE_EQ(s.w_s(c, 4.0, 0.0, m), fan.w_s(c, 4.0, 0.0, m));
  // C_size, C_dens are the coefficients at c = 1/2 whatever beta.
  s.beta_size = 2.5;
  s.beta_dens = -1.0;
  EXPECT_NEAR(s.w_s(0.5, 4.0, 0.0, m), fan.w_s(0.5, 4.0, 0.0, m), 1e-15);
  // Size only (R_rho = 1): w_s(c) / w_s(1/2) = exp(beta_size (c - 1/2)), positive and convex.
  Material size_only = m;
  size_only.density_ratio = 1.0;
  const double w_half = s.w_s(0.5, 4.0, 0.0, size_only);
  for (double c : {0.1, 0.9})
    EXPECT_NEAR(s.w_s(c, 4.0, 0.0, size_only) / w_half, std::exp(2.5 * (c - 0.5)), 1e-13);
  const double h = 1e-3;
  EXPECT_GT(s.w_s(0.3 + h, 4.0, 0.0, size_only) + s.w_s(0.3 - h, 4.0, 0.0, size_only),
            2 * s.w_s(0.3, 4.0, 0.0, size_only));
  // dS/dc and dws/dc (with d_bar and pressure weakening) against central differences.
  s.length = SegregationLength::d_bar;
  s.pressure_weakening = true;
  s.C_p = 0.8;
  for (double c : {0.05, 0.4, 0.93}) {
    const double e = 1e-6;
    EXPECT_NEAR(s.dS_dc(c, m), (s.S(c + e, m) - s.S(c - e, m)) / (2 * e), 1e-8);
    const double fd = (s.w_s(c + e, 6.0, 450.0, m) - s.w_s(c - e, 6.0, 450.0, m)) / (2 * e);
    EXPECT_NEAR(s.dws_dc(c, 6.0, 450.0, m), fd, 1e-7 * std::fabs(fd) + 1e-12) << "c = " << c;
  }
}

TEST(SegregationVelocity, InertialNumberDependenceIsAPowerOfIAndClamped) {
  Material m;
  SegregationVelocity plain, s;
  s.inertial_dependence = true;
  s.n_I = 1.5;
  const double c = 0.3, p = 400.0, I_ref = SegregationVelocity::I_ref;
  // The shear rate where I = I_ref: no change there; w_s ∝ gammadot^(1 - n_I) at fixed p.
  const double gd_ref = I_ref * std::sqrt(p / m.rho_p(c)) / m.d_bar(c);
  EXPECT_NEAR(s.w_s(c, gd_ref, p, m), plain.w_s(c, gd_ref, p, m), 1e-15);
  EXPECT_NEAR(s.w_s(c, 4 * gd_ref, p, m) / s.w_s(c, gd_ref, p, m), std::pow(4.0, 1.0 - 1.5), 1e-12);
  // p -> 0 (free surface): I is clamped at I_max, the factor stays finite.
  const double at_surface = s.w_s(c, gd_ref, 0.0, m);
  EXPECT_TRUE(std::isfinite(at_surface));
  EXPECT_NEAR(at_surface / plain.w_s(c, gd_ref, 0.0, m), std::pow(SegregationVelocity::I_max / I_ref, -1.5), 1e-12);
  // dws/dc (d_bar and rho_p move I with c) against a central difference, with the other laws on.
  s.law = SegregationLaw::asymmetric;
  s.beta_size = 2.0;
  s.beta_dens = 1.0;
  s.length = SegregationLength::d_bar;
  s.pressure_weakening = true;
  for (double cc : {0.1, 0.5, 0.85}) {
    const double e = 1e-6;
    const double fd = (s.w_s(cc + e, 7.0, p, m) - s.w_s(cc - e, 7.0, p, m)) / (2 * e);
    EXPECT_NEAR(s.dws_dc(cc, 7.0, p, m), fd, 1e-7 * std::fabs(fd) + 1e-12) << "c = " << cc;
  }
}

TEST(SegregationVelocity, SizeOnlyWeakeningLetsTheDensityTermWinAtDepth) {
  Material m;  // R_d = 2, R_rho = 1.5: size wins at p = 0
  SegregationVelocity s;
  s.pressure_weakening = true;
  s.weaken_size_only = true;
  s.C_p = 1.0;
  const double c = 0.4, gd = 5.0, l = m.d_small;
  const double p_ref = m.rho_p(c) * m.gravity * m.d_bar(c);
  const double size = 0.26 * std::log(2.0), dens = 0.081 * std::log(1.5);
  EXPECT_NEAR(s.w_s(c, gd, 0.0, m), gd * l * (size - dens), 1e-15);
  // At p = p_ref the size term is halved, the density term is not.
  EXPECT_NEAR(s.w_s(c, gd, p_ref, m), gd * l * (0.5 * size - dens), 1e-15);
  // Deep enough, the dense large grains sink: w_s changes sign at p* = p_ref (size/dens - 1).
  const double p_star = p_ref * (size / dens - 1.0);
  EXPECT_GT(s.w_s(c, gd, 0.9 * p_star, m), 0.0);
  EXPECT_LT(s.w_s(c, gd, 1.1 * p_star, m), 0.0);
  // Exact derivative with every option on.
  s.law = SegregationLaw::asymmetric;
  s.beta_size = 1.5;
  s.beta_dens = 2.5;
  s.length = SegregationLength::d_bar;
  s.inertial_dependence = true;
  s.n_I = 0.7;
  for (double cc : {0.15, 0.5, 0.9}) {
    const double e = 1e-6;
    const double fd = (s.w_s(cc + e, gd, 350.0, m) - s.w_s(cc - e, gd, 350.0, m)) / (2 * e);
    EXPECT_NEAR(s.dws_dc(cc, gd, 350.0, m), fd, 1e-7 * std::fabs(fd) + 1e-12) << "c = " << cc;
  }
}

TEST(SegregationVelocity, PressureWeakeningHalvesAtTheReferencePressure) {
  Material m;
  SegregationVelocity s;
  s.pressure_weakening = true;
  s.C_p = 2.0;
  const double c = 0.4, p_ref = 2.0 * m.rho_p(c) * m.gravity * m.d_bar(c);
  SegregationVelocity plain;
  EXPECT_NEAR(s.w_s(c, 5.0, p_ref, m), 0.5 * plain.w_s(c, 5.0, p_ref, m), 1e-15);
  s.length = SegregationLength::d_bar;
  const double h = 1e-6;
  EXPECT_NEAR(s.dws_dc(c, 5.0, 300.0, m), (s.w_s(c + h, 5.0, 300.0, m) - s.w_s(c - h, 5.0, 300.0, m)) / (2 * h),
              1e-8 * std::fabs(s.dws_dc(c, 5.0, 300.0, m)));
}

TEST(Diffusivity, ShearRateTimesMixtureDiameterSquared) {
  Material m;  // d = 6 mm, R_d = 2
  Diffusivity D{0.04, 0.02};
  const double dbar = 0.25 * 12e-3 + 0.75 * 6e-3;
  EXPECT_DOUBLE_EQ(D.D_x(0.25, 8.0, m), 0.04 * 8.0 * dbar * dbar);
  EXPECT_DOUBLE_EQ(D.D_z(0.25, 8.0, m), 0.02 * 8.0 * dbar * dbar);
  EXPECT_DOUBLE_EQ(D.dDz_dc(0.25, 8.0, m), 0.02 * 8.0 * 2 * dbar * 6e-3);
}

// The collective part of D_z vanishes in both pure phases, weighs c (1 - c) in between, and its
// derivative (the linear stability's dD_z/dc) matches a centred difference of D_z.
TEST(Diffusivity, CollectivePartWeighsCTimesOneMinusC) {
  Material m;
  Diffusivity D{0.04, 0.03, -0.05};
  Diffusivity self{0.04, 0.03, 0.0};
  for (double c : {0.0, 1.0}) EXPECT_DOUBLE_EQ(D.D_z(c, 8.0, m), self.D_z(c, 8.0, m));
  const double dbar = m.d_bar(0.4);
  EXPECT_NEAR(D.D_z(0.4, 8.0, m), (0.03 - 0.05 * 0.24) * 8.0 * dbar * dbar, 1e-18);
  EXPECT_DOUBLE_EQ(D.D_x(0.4, 8.0, m), self.D_x(0.4, 8.0, m));  // measured along z only
  for (double c : {0.05, 0.3, 0.5, 0.77, 0.95}) {
    const double h = 1e-5, fd = (D.D_z(c + h, 8.0, m) - D.D_z(c - h, 8.0, m)) / (2 * h);
    EXPECT_NEAR(D.dDz_dc(c, 8.0, m), fd, 1e-7 * std::fabs(fd) + 1e-16) << c;
  }
}

// The column term of w_s (closures/segregation_velocity.hpp; docs/calibration.md §16):
//   column_drift(SI) = C_SI sqrt(g d_small) ln(1 - max(SI, 0)),  1 - SI clamped to >= 1e-3.
// Zero without the term and for a mixed or reversed column; the formula itself at SI = 1/2 (from
// the Material's g and d_small, not from the code's constants); finite and flat past the clamp;
// its derivative against a central difference; and it is additive: the local law w_s is unchanged.
TEST(SegregationVelocity, ColumnTermIsCsiSqrtGdLogOneMinusSi) {
  Material m;
  m.d_small = 4e-3;  // not the default: the term must read the Material
  m.gravity = 9.7;
  SegregationVelocity off, s;
  s.C_SI = 0.01;
  EXPECT_FALSE(off.has_column_term());
  EXPECT_TRUE(s.has_column_term());
  // C_SI = 0: no term at any SI, and no derivative.
  for (double si : {-0.5, 0.0, 0.3, 0.9, 1.0}) {
    EXPECT_EQ(off.column_drift(si, m), 0.0) << si;
    EXPECT_EQ(off.dcolumn_drift_dsi(si, m), 0.0) << si;
  }
  // SI <= 0 (mixed, or reversed: max(SI, 0) = 0): ln 1 = 0.
  for (double si : {-1.0, -0.4, 0.0}) EXPECT_EQ(s.column_drift(si, m), 0.0) << si;
  // The formula at SI = 1/2: C_SI sqrt(g d_small) ln(1/2) < 0 (C_SI > 0 slows a separated column).
  const double v = std::sqrt(9.7 * 4e-3);
  EXPECT_NEAR(s.column_drift(0.5, m), 0.01 * v * std::log(0.5), 1e-15);
  EXPECT_LT(s.column_drift(0.5, m), 0.0);
  // Clamp: 1 - SI >= 1e-3, so every SI >= 1 - 1e-3 gives C_SI sqrt(g d) ln(1e-3), finite.
  const double clamped = 0.01 * v * std::log(1e-3);
  for (double si : {1.0 - 1e-3, 1.0 - 1e-4, 1.0, 1.5}) {
    EXPECT_TRUE(std::isfinite(s.column_drift(si, m))) << si;
    EXPECT_NEAR(s.column_drift(si, m), clamped, 1e-15) << si;
  }
  // The derivative against a central difference (relative truncation h^2 / (3 (1 - SI)^2) < 1e-9 here).
  for (double si : {0.3, 0.8}) {
    const double h = 1e-5, fd = (s.column_drift(si + h, m) - s.column_drift(si - h, m)) / (2 * h);
    EXPECT_NEAR(s.dcolumn_drift_dsi(si, m), fd, 1e-6 * std::fabs(fd)) << si;
    EXPECT_NEAR(s.dcolumn_drift_dsi(si, m), -0.01 * v / (1.0 - si), 1e-15) << si;  // d/dSI ln(1 - SI) = -1/(1 - SI)
  }
  // Flat where clamped or where max(SI, 0) = 0.
  EXPECT_EQ(s.dcolumn_drift_dsi(1.0, m), 0.0);
  EXPECT_EQ(s.dcolumn_drift_dsi(-0.2, m), 0.0);
  // Additive and non-local: the local law w_s(c, gammadot, p) does not contain it.
  for (double c : {0.1, 0.5, 0.9}) {
    EXPECT_EQ(s.w_s(c, 5.0, 200.0, m), off.w_s(c, 5.0, 200.0, m)) << c;
    EXPECT_EQ(s.dws_dc(c, 5.0, 200.0, m), off.dws_dc(c, 5.0, 200.0, m)) << c;
  }
}

// The basal wall term (closures/segregation_velocity.hpp; docs/calibration.md §19):
//   wall_drift(zeta) = C_wall sqrt(g d_small) exp(-zeta / (l_wall d_small)).
// Zero without it; the formula at the base and one decay length up (from the Material's g and
// d_small); a height below the base counts as the base; additive: the local law is unchanged.
TEST(SegregationVelocity, WallTermDecaysExponentiallyAboveTheBase) {
  Material m;
  m.d_small = 4e-3;
  m.gravity = 9.7;
  SegregationVelocity off, s;
  s.C_wall = 0.08;
  s.l_wall = 1.5;
  EXPECT_FALSE(off.has_wall_term());
  EXPECT_TRUE(s.has_wall_term());
  for (double z : {0.0, 2e-3, 1e-2}) EXPECT_EQ(off.wall_drift(z, m), 0.0) << z;
  const double v = 0.08 * std::sqrt(9.7 * 4e-3);
  EXPECT_NEAR(s.wall_drift(0.0, m), v, 1e-15);
  EXPECT_NEAR(s.wall_drift(1.5 * 4e-3, m), v / std::exp(1.0), 1e-15);
  EXPECT_NEAR(s.wall_drift(6e-3, m) / s.wall_drift(12e-3, m), std::exp(6e-3 / 6e-3), 1e-12);
  EXPECT_EQ(s.wall_drift(-1e-3, m), s.wall_drift(0.0, m));
  for (double c : {0.1, 0.5, 0.9}) {
    EXPECT_EQ(s.w_s(c, 5.0, 200.0, m), off.w_s(c, 5.0, 200.0, m)) << c;
    EXPECT_EQ(s.dws_dc(c, 5.0, 200.0, m), off.dws_dc(c, 5.0, 200.0, m)) << c;
  }
}

// The column term's strength grows with the density ratio when C_SI_rho != 0:
// C_col = C_SI + C_SI_rho ln R_rho, the drift and its derivative scaled by it, one strength for
// every mixture when C_SI_rho = 0, and the term present when either coefficient is.
TEST(SegregationVelocity, ColumnTermStrengthGrowsWithLnDensityRatio) {
  Material m1, m2;
  m1.density_ratio = 1.0;
  m2.density_ratio = 2.0;
  SegregationVelocity s;
  s.C_SI = 0.004;
  s.C_SI_rho = 0.01;
  EXPECT_DOUBLE_EQ(s.column_coefficient(m1), 0.004);
  EXPECT_NEAR(s.column_coefficient(m2), 0.004 + 0.01 * std::log(2.0), 1e-15);
  const double v = std::sqrt(m2.gravity * m2.d_small);
  EXPECT_NEAR(s.column_drift(0.5, m2), (0.004 + 0.01 * std::log(2.0)) * v * std::log(0.5), 1e-15);
  EXPECT_NEAR(s.dcolumn_drift_dsi(0.5, m2), -(0.004 + 0.01 * std::log(2.0)) * v / 0.5, 1e-15);
  SegregationVelocity slope_only;
  slope_only.C_SI_rho = 0.01;
  EXPECT_TRUE(slope_only.has_column_term());
  EXPECT_EQ(slope_only.column_drift(0.5, m1), 0.0);  // ln 1 = 0: no term for equal densities
  EXPECT_LT(slope_only.column_drift(0.5, m2), 0.0);
  SegregationVelocity flat;
  flat.C_SI = 0.004;
  EXPECT_DOUBLE_EQ(flat.column_coefficient(m1), flat.column_coefficient(m2));
}
