// Segregation laws: coefficient recovery, model selection by AICc, sign change of w_s,
// pressure weakening, and the rejection when a coefficient is not determined.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>
#include <set>

#include "granrt/calibration/segregation_fit.hpp"

using namespace granrt::calibration;
using granrt::continuum::Material;
using granrt::continuum::SegregationLaw;
using granrt::continuum::SegregationLength;
using granrt::continuum::SegregationVelocity;

namespace {

// Duan-type truth with a sign change at c* = 0.5 for R_d = R_rho = 2:
// S(c) = (C_size - C_dens) ln 2 + c (C_size_c - C_dens_c) ln 2 = ln 2 (-0.04 + 0.08 c).
SegregationVelocity duan_truth() {
  SegregationVelocity s;
  s.law = SegregationLaw::duan;
  s.C_size = 0.26;
  s.C_dens = 0.30;
  s.C_size_c = 0.10;
  s.C_dens_c = 0.02;
  return s;
}

// Samples at R_d = 2, R_rho in {1, 1.5, 2}, c in (0.05, 0.95), gammadot 5-30 1/s, p from
// 0.2 to 20 rho g d. Noise sigma_rel of the typical |w| (gammadot d 0.1 (1 - c)).
std::vector<SegregationSample> samples(const SegregationVelocity& truth, std::mt19937_64& rng, double sigma_rel = 0.05,
                                       std::vector<double> ratios = {1.0, 1.5, 2.0}, int per = 80) {
  std::uniform_real_distribution<double> U(0.0, 1.0);
  std::normal_distribution<double> N(0.0, 1.0);
  std::vector<SegregationSample> out;
  for (double R : ratios) {
    Material m;
    m.density_ratio = R;
    for (int i = 0; i < per; ++i) {
      SegregationSample a;
      a.material = m;
      a.c = 0.05 + 0.9 * (i + 0.5) / per;
      a.gammadot = 5.0 + 25.0 * U(rng);
      a.p = m.rho_p(a.c) * m.gravity * m.d_bar(a.c) * 0.2 * std::pow(100.0, U(rng));
      const double w = truth.w_s(a.c, a.gammadot, a.p, m) * (1 - a.c);
      a.w_err = sigma_rel * a.gammadot * m.d_small * 0.1 * (1 - a.c);
      a.w_rel = w + a.w_err * N(rng);
      out.push_back(a);
    }
  }
  return out;
}

void expect_recovered(const FitResult& f, const SegregationVelocity& t) {
  EXPECT_LT(std::abs(f.value("C_size") - t.C_size), 4 * f.std_error("C_size"));
  EXPECT_LT(std::abs(f.value("C_dens") - t.C_dens), 4 * f.std_error("C_dens"));
  if (t.law == SegregationLaw::duan) {
    EXPECT_LT(std::abs(f.value("C_size_c") - t.C_size_c), 4 * f.std_error("C_size_c"));
    EXPECT_LT(std::abs(f.value("C_dens_c") - t.C_dens_c), 4 * f.std_error("C_dens_c"));
  }
  if (t.law == SegregationLaw::asymmetric) {
    EXPECT_LT(std::abs(f.value("beta_size") - t.beta_size), 4 * f.std_error("beta_size"));
    EXPECT_LT(std::abs(f.value("beta_dens") - t.beta_dens), 4 * f.std_error("beta_dens"));
  }
}

}  // namespace

TEST(SegregationFit, DuanTruthIsChosenAndRecoveredWithItsSignChange) {
  std::mt19937_64 rng(21);
  const SegregationVelocity t = duan_truth();
  const SegregationFit f = fit_segregation(samples(t, rng));
  const auto& ch = f.chosen();
  EXPECT_EQ(ch.candidate.law, SegregationLaw::duan) << ch.candidate.label();
  EXPECT_EQ(ch.candidate.length, SegregationLength::d_small) << ch.candidate.label();
  expect_recovered(ch.fit, t);
  // Fan cannot follow the c dependence: far worse AICc.
  for (const auto& cf : f.candidates)
    if (cf.ok && cf.candidate.law == SegregationLaw::fan) {
      EXPECT_GT(cf.fit.aicc(), ch.fit.aicc() + 10);
    }
  // Sign change: only R_rho = 2 has w_s = 0 inside (0, 1), at c* = 0.5.
  bool seen = false;
  for (const auto& sc : f.sign_changes) {
    if (sc.density_ratio == 2.0) {
      seen = true;
      ASSERT_TRUE(sc.predicted);
      EXPECT_LT(std::abs(sc.c_star - 0.5), 4 * sc.c_star_err) << sc.c_star << " +- " << sc.c_star_err;
      ASSERT_TRUE(sc.measured);
      EXPECT_NEAR(sc.c_measured, 0.5, 0.1);  // bins of width 0.1
    } else {
      EXPECT_FALSE(sc.predicted) << sc.density_ratio;
      EXPECT_FALSE(sc.measured) << sc.density_ratio;
    }
  }
  EXPECT_TRUE(seen);
}

// The convex asymmetry the segregating DEM columns show (docs/calibration.md §7): slow large
// grains among many small ones, fast small grains among many large ones, with pressure weakening.
TEST(SegregationFit, AsymmetricTruthIsChosenAndRecovered) {
  std::mt19937_64 rng(5);
  SegregationVelocity t;
  t.law = SegregationLaw::asymmetric;
  t.length = SegregationLength::d_bar;
  t.C_size = 0.12;
  t.C_dens = 0.05;
  t.beta_size = 2.5;
  t.beta_dens = 1.0;
  t.pressure_weakening = true;
  t.C_p = 2.0;
  const SegregationFit f = fit_segregation(samples(t, rng));
  const auto& ch = f.chosen();
  EXPECT_EQ(ch.candidate.label(), "asymmetric/d_bar/pressure");
  expect_recovered(ch.fit, t);
  EXPECT_LT(std::abs(ch.fit.value("C_p") - t.C_p), 4 * ch.fit.std_error("C_p"));
  // Neither the c-independent law nor the linear one follows an exponential asymmetry.
  for (const auto& cf : f.candidates)
    if (cf.ok && cf.candidate.law == SegregationLaw::fan && cf.candidate.pressure_weakening) {
      EXPECT_GT(cf.fit.aicc(), ch.fit.aicc() + 10) << cf.candidate.label();
    }
  // S > 0 at every c for every material here: no sign change predicted.
  for (const auto& sc : f.sign_changes) EXPECT_FALSE(sc.predicted) << sc.density_ratio;
}

TEST(SegregationFit, InertialNumberExponentIsRecovered) {
  std::mt19937_64 rng(11);
  SegregationVelocity t;
  t.C_size = 0.2;
  t.C_dens = 0.08;
  t.inertial_dependence = true;
  t.n_I = 0.8;
  const SegregationFit f = fit_segregation(samples(t, rng));
  const auto& ch = f.chosen();
  EXPECT_TRUE(ch.candidate.inertial_dependence) << ch.candidate.label();
  EXPECT_LT(std::abs(ch.fit.value("n_I") - t.n_I), 4 * ch.fit.std_error("n_I")) << ch.candidate.label();
  if (ch.candidate.label() == "fan/d_small/inertial") expect_recovered(ch.fit, t);
}

TEST(SegregationFit, DuanStandardErrorsMatchMonteCarloSpread) {
  std::mt19937_64 rng(33);
  const SegregationVelocity t = duan_truth();
  const SegregationCandidate cand{SegregationLaw::duan, SegregationLength::d_small, false};
  const int trials = 60;
  const char* names[4] = {"C_size", "C_dens", "C_size_c", "C_dens_c"};
  std::vector<std::vector<double>> v(4);
  double se[4] = {0, 0, 0, 0};
  for (int k = 0; k < trials; ++k) {
    const SegregationFit f = fit_segregation(samples(t, rng), {cand});
    for (int j = 0; j < 4; ++j) {
      v[static_cast<size_t>(j)].push_back(f.chosen().fit.value(names[j]));
      se[j] += f.chosen().fit.std_error(names[j]) / trials;
    }
  }
  for (int j = 0; j < 4; ++j) {
    double m = 0, s = 0;
    for (double x : v[static_cast<size_t>(j)]) m += x / trials;
    for (double x : v[static_cast<size_t>(j)]) s += (x - m) * (x - m) / (trials - 1);
    s = std::sqrt(s);
    EXPECT_GT(se[j] / s, 0.5) << names[j];
    EXPECT_LT(se[j] / s, 2.0) << names[j];
  }
}

TEST(SegregationFit, FanTruthIsChosenWithLiteratureCoefficients) {
  std::mt19937_64 rng(5);
  SegregationVelocity t;  // fan, C_size 0.26, C_dens 0.081
  const SegregationFit f = fit_segregation(samples(t, rng));
  EXPECT_EQ(f.chosen().candidate.law, SegregationLaw::fan) << f.chosen().candidate.label();
  EXPECT_FALSE(f.chosen().candidate.pressure_weakening);
  expect_recovered(f.chosen().fit, t);
  for (const auto& sc : f.sign_changes) EXPECT_FALSE(sc.predicted);
}

TEST(SegregationFit, PressureWeakeningIsDetectedAndCpRecovered) {
  std::mt19937_64 rng(8);
  SegregationVelocity t;
  t.pressure_weakening = true;
  t.C_p = 2.0;
  const SegregationFit f = fit_segregation(samples(t, rng, 0.03));
  const auto& ch = f.chosen();
  EXPECT_TRUE(ch.candidate.pressure_weakening) << ch.candidate.label();
  EXPECT_EQ(ch.candidate.length, SegregationLength::d_small) << ch.candidate.label();
  EXPECT_LT(std::abs(ch.fit.value("C_p") - 2.0), 4 * ch.fit.std_error("C_p"));
  if (ch.candidate.law == SegregationLaw::fan) expect_recovered(ch.fit, t);
}

TEST(SegregationFit, OnlyEqualDensitiesCannotDetermineTheDensityCoefficient) {
  std::mt19937_64 rng(1);
  try {
    fit_segregation(samples(SegregationVelocity{}, rng, 0.05, {1.0}));
    FAIL() << "C_dens fitted from R_rho = 1 only";
  } catch (const FitRejected& e) {
    EXPECT_NE(std::string(e.what()).find("R_rho"), std::string::npos) << e.what();
  }
}

TEST(SegregationFit, OneMaterialCannotSeparateSizeFromDensity) {
  // R_d = 2, R_rho = 1.5 only: C_size ln R_d - C_dens ln R_rho is one number.
  std::mt19937_64 rng(1);
  try {
    fit_segregation(samples(SegregationVelocity{}, rng, 0.05, {1.5}));
    FAIL();
  } catch (const FitRejected& e) {
    EXPECT_NE(std::string(e.what()).find("ill-conditioned"), std::string::npos) << e.what();
  }
}

TEST(SegregationFit, CoefficientsOutsideTheFileRangeAreNotUsable) {
  // Density lifting the large grains (C_dens < 0) cannot be written (C_dens in [0, 5]):
  // every law is rejected with the coefficient named.
  std::mt19937_64 rng(6);
  SegregationVelocity t;
  t.C_dens = -0.2;
  try {
    fit_segregation(samples(t, rng, 0.02), {{SegregationLaw::fan, SegregationLength::d_small, false}});
    FAIL() << "C_dens < 0 accepted";
  } catch (const FitRejected& e) {
    const std::string w = e.what();
    EXPECT_NE(w.find("admissible range"), std::string::npos) << w;
    EXPECT_NE(w.find("C_dens = -"), std::string::npos) << w;
    EXPECT_NE(w.find("not in [0, 5]"), std::string::npos) << w;
  }
}

// The collective-diffusion term (closures/diffusivity.hpp): a drift that also runs down the
// gradient, w_l - w_small = w_s - kappa_collective gammadot d_bar^2 dc/dz. Samples with a
// gradient uncorrelated with c (as the two starts of a column give): kappa_collective and the
// law are recovered and the "/collective" candidate is chosen; without the term in the truth,
// the fit finds kappa_collective consistent with 0 and AICc keeps the plain law.
namespace {
std::vector<SegregationSample> with_gradient(const SegregationVelocity& truth, double kappa_c, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> U(0.0, 1.0);
  auto out = samples(truth, rng, 0.05);
  for (auto& a : out) {
    a.dc_dz = (U(rng) - 0.3) * 40.0;  // 1/m: -0.07 to +0.17 per d_small, both signs
    const double d = a.material.d_bar(a.c);
    a.w_rel -= kappa_c * a.gammadot * d * d * a.dc_dz * (1.0 - a.c);
  }
  return out;
}
}  // namespace

TEST(SegregationFit, CollectiveDiffusivityIsRecoveredFromTheDriftsGradientPart) {
  std::mt19937_64 rng(17);
  SegregationVelocity t;
  t.C_size = 0.2;
  t.C_dens = 0.08;
  const double kappa_c = 0.08;
  const auto s = with_gradient(t, kappa_c, rng);
  const SegregationFit f = fit_segregation(s, all_segregation_candidates(true));
  const auto& ch = f.chosen();
  EXPECT_TRUE(ch.candidate.collective) << ch.candidate.label();
  EXPECT_LT(std::abs(ch.kappa_collective() - kappa_c), 4 * ch.fit.std_error("kappa_collective"))
      << ch.kappa_collective() << " +- " << ch.fit.std_error("kappa_collective");
  EXPECT_LT(ch.fit.std_error("kappa_collective"), 0.2 * kappa_c);  // determined, not merely allowed
  if (ch.candidate.label() == "fan/d_small/collective") expect_recovered(ch.fit, t);
  // The fitted gradient part removed, what is left is w_s (1 - c) of the truth.
  for (size_t i = 0; i < s.size(); i += 37) {
    const auto& a = s[i];
    EXPECT_NEAR(ch.segregation_part(a), t.w_s(a.c, a.gammadot, a.p, a.material) * (1 - a.c), 5 * a.w_err);
  }
  // Without the gradient term the same data are fitted far worse.
  for (const auto& cf : f.candidates)
    if (cf.ok && cf.candidate.label() == "fan/d_small") {
      EXPECT_GT(cf.fit.aicc(), ch.fit.aicc() + 10);
    }
}

TEST(SegregationFit, NoGradientTermInTheTruthKeepsThePlainLaw) {
  std::mt19937_64 rng(19);
  SegregationVelocity t;
  t.C_size = 0.2;
  t.C_dens = 0.08;
  const SegregationFit f = fit_segregation(with_gradient(t, 0.0, rng), all_segregation_candidates(true));
  EXPECT_FALSE(f.chosen().candidate.collective) << f.chosen().candidate.label();
  for (const auto& cf : f.candidates)
    if (cf.ok && cf.candidate.label() == "fan/d_small/collective") {
      EXPECT_LT(std::abs(cf.kappa_collective()), 4 * cf.fit.std_error("kappa_collective"));
    }
}

TEST(SegregationFit, GradientTermNeedsTheGradientAtEverySample) {
  std::mt19937_64 rng(23);
  SegregationVelocity t;
  t.C_size = 0.2;
  t.C_dens = 0.08;
  auto s = with_gradient(t, 0.05, rng);
  s.front().dc_dz = std::numeric_limits<double>::quiet_NaN();  // a per-cell drift sample
  const SegregationFit f = fit_segregation(s, all_segregation_candidates(true));
  EXPECT_EQ(f.candidates.size(), 72u);
  EXPECT_EQ(all_segregation_candidates().size(), 36u);
  for (const auto& cf : f.candidates)
    if (cf.candidate.collective) {
      EXPECT_FALSE(cf.ok);
      EXPECT_NE(cf.rejected.find("needs dc/dz at every sample"), std::string::npos) << cf.rejected;
    }
  EXPECT_FALSE(f.chosen().candidate.collective);
}

// The column term ("/column_si", closures/segregation_velocity.hpp; docs/calibration.md §16): the
// drift falls as the whole column separates, w_s -> w_s + C_SI sqrt(g d_small) ln(1 - SI_col).
// Samples with the column's SI spread over 0.1..0.9, drawn independently of c and gammadot (as
// samples of many intervals of several columns give): C_SI and the law are recovered and the
// "/column_si" candidate is chosen; without the term in the truth AICc keeps the plain law.
namespace {
std::vector<SegregationSample> with_column_si(const SegregationVelocity& truth, double C_SI, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> U(0.0, 1.0);
  auto out = samples(truth, rng, 0.05);
  SegregationVelocity column;
  column.C_SI = C_SI;
  for (auto& a : out) {
    a.column_si = 0.1 + 0.8 * U(rng);
    a.w_rel += column.column_drift(a.column_si, a.material) * (1.0 - a.c);  // w_l - w_mix = w_s (1 - c)
  }
  return out;
}
}  // namespace

TEST(SegregationFit, ColumnTermCoefficientIsRecovered) {
  std::mt19937_64 rng(29);
  SegregationVelocity t;
  t.C_size = 0.2;
  t.C_dens = 0.08;
  const double C_SI = 0.01;
  const auto s = with_column_si(t, C_SI, rng);
  const SegregationFit f = fit_segregation(s, all_segregation_candidates(false, true));
  const auto& ch = f.chosen();
  EXPECT_TRUE(ch.candidate.column_si) << ch.candidate.label();
  EXPECT_FALSE(ch.candidate.collective) << ch.candidate.label();
  EXPECT_NE(ch.candidate.label().find("/column_si"), std::string::npos) << ch.candidate.label();
  const double v = ch.fit.value("C_SI"), se = ch.fit.std_error("C_SI");
  std::printf("[column term] chosen %s: C_SI = %.5f +- %.5f (truth %.3f)\n", ch.candidate.label().c_str(), v, se, C_SI);
  EXPECT_LT(std::abs(v - C_SI), 4 * se) << v << " +- " << se;
  EXPECT_LT(se, 0.2 * C_SI);  // determined, not merely allowed
  EXPECT_DOUBLE_EQ(ch.closure().C_SI, v);  // the fitted closure carries it
  if (ch.candidate.label() == "fan/d_small/column_si") expect_recovered(ch.fit, t);
  // The fitted column part removed, what is left is w_s (1 - c) of the truth's local law.
  for (size_t i = 0; i < s.size(); i += 37) {
    const auto& a = s[i];
    EXPECT_NEAR(ch.segregation_part(a), t.w_s(a.c, a.gammadot, a.p, a.material) * (1 - a.c), 5 * a.w_err) << i;
  }
  // Without the column term the same data are fitted far worse.
  for (const auto& cf : f.candidates)
    if (cf.ok && cf.candidate.label() == "fan/d_small") {
      EXPECT_GT(cf.fit.aicc(), ch.fit.aicc() + 10);
    }
}

TEST(SegregationFit, NoColumnTermInTheTruthKeepsThePlainLaw) {
  std::mt19937_64 rng(31);
  SegregationVelocity t;
  t.C_size = 0.2;
  t.C_dens = 0.08;
  const SegregationFit f = fit_segregation(with_column_si(t, 0.0, rng), all_segregation_candidates(false, true));
  EXPECT_FALSE(f.chosen().candidate.column_si) << f.chosen().candidate.label();
  bool seen = false;
  for (const auto& cf : f.candidates)
    if (cf.ok && cf.candidate.label() == "fan/d_small/column_si") {
      seen = true;
      EXPECT_LT(std::abs(cf.fit.value("C_SI")), 4 * cf.fit.std_error("C_SI"));
    }
  EXPECT_TRUE(seen);
}

TEST(SegregationFit, ColumnTermNeedsTheColumnSiAtEverySample) {
  std::mt19937_64 rng(37);
  SegregationVelocity t;
  t.C_size = 0.2;
  t.C_dens = 0.08;
  auto s = with_column_si(t, 0.01, rng);
  s.front().column_si = std::numeric_limits<double>::quiet_NaN();  // a per-cell drift sample
  const SegregationFit f = fit_segregation(s, all_segregation_candidates(false, true));
  EXPECT_EQ(f.candidates.size(), 108u);
  int rejected = 0;
  for (const auto& cf : f.candidates)
    if (cf.candidate.column_si) {
      ++rejected;
      EXPECT_FALSE(cf.ok) << cf.candidate.label();
      EXPECT_NE(cf.rejected.find("column's SI"), std::string::npos) << cf.rejected;
      EXPECT_NE(cf.rejected.find(cf.candidate.label()), std::string::npos) << cf.rejected;
    }
  EXPECT_EQ(rejected, 72);
  EXPECT_FALSE(f.chosen().candidate.column_si);
}

// The candidate lists: the column term (of one strength, or of a strength growing with ln R_rho)
// triples them, alone or with the gradient term; every label is distinct and names the terms it
// holds.
TEST(SegregationFit, ColumnTermTriplesTheCandidates) {
  EXPECT_EQ(all_segregation_candidates(false, false).size(), 36u);
  EXPECT_EQ(all_segregation_candidates(true, false).size(), 72u);
  EXPECT_EQ(all_segregation_candidates(false, true).size(), 108u);
  const auto all = all_segregation_candidates(true, true);
  EXPECT_EQ(all.size(), 216u);
  std::set<std::string> labels;
  int column = 0, rho = 0, both = 0;
  for (const auto& c : all) {
    labels.insert(c.label());
    EXPECT_EQ(c.column_si, c.label().find("/column_si") != std::string::npos) << c.label();
    EXPECT_EQ(c.column_si_rho, c.label().find("/column_si_rho") != std::string::npos) << c.label();
    EXPECT_TRUE(c.column_si || !c.column_si_rho) << c.label();
    EXPECT_EQ(c.collective, c.label().find("/collective") != std::string::npos) << c.label();
    column += c.column_si;
    rho += c.column_si_rho;
    both += c.column_si && c.collective;
  }
  EXPECT_EQ(labels.size(), 216u);
  EXPECT_EQ(column, 144);
  EXPECT_EQ(rho, 72);
  EXPECT_EQ(both, 72);
  for (const auto& c : all_segregation_candidates(false, false)) EXPECT_FALSE(c.column_si) << c.label();
}

// The column term's strength growing with the density ratio ("/column_si_rho"):
// w_s -> w_s + (C_SI + C_SI_rho ln R_rho) sqrt(g d_small) ln(1 - SI_col). With a truth whose
// strength is 0.004 at R_rho = 1 and 0.004 + 0.01 ln 2 at R_rho = 2 (samples at 1, 1.5, 2), both
// coefficients are recovered and the growing form is chosen over the one-strength form; with one
// density ratio alone the slope is not identifiable and its candidates are refused, naming why.
TEST(SegregationFit, ColumnTermDensityRatioSlopeIsRecovered) {
  std::mt19937_64 rng(41);
  SegregationVelocity t;
  t.C_size = 0.2;
  t.C_dens = 0.08;
  std::uniform_real_distribution<double> U(0.0, 1.0);
  auto s = samples(t, rng, 0.05);
  SegregationVelocity column;
  column.C_SI = 0.004;
  column.C_SI_rho = 0.01;
  for (auto& a : s) {
    a.column_si = 0.1 + 0.8 * U(rng);
    a.w_rel += column.column_drift(a.column_si, a.material) * (1.0 - a.c);
  }
  const SegregationFit f = fit_segregation(s, all_segregation_candidates(false, true));
  const auto& ch = f.chosen();
  std::printf("[column term, slope in ln R_rho] chosen %s\n", ch.candidate.label().c_str());
  EXPECT_TRUE(ch.candidate.column_si_rho) << ch.candidate.label();
  const double a = ch.fit.value("C_SI"), sa = ch.fit.std_error("C_SI");
  const double b = ch.fit.value("C_SI_rho"), sb = ch.fit.std_error("C_SI_rho");
  std::printf("[column term, slope in ln R_rho] C_SI = %.5f +- %.5f (truth 0.004), C_SI_rho = %.5f +- %.5f (truth 0.01)\n", a,
              sa, b, sb);
  EXPECT_LT(std::abs(a - 0.004), 4 * sa);
  EXPECT_LT(std::abs(b - 0.01), 4 * sb);
  EXPECT_LT(sb, 0.3 * 0.01);
  EXPECT_DOUBLE_EQ(ch.closure().C_SI_rho, b);
  Material m2;
  m2.density_ratio = 2.0;
  EXPECT_NEAR(ch.closure().column_coefficient(m2), a + b * std::log(2.0), 1e-15);
  // The one-strength law on the same data is worse by AICc.
  for (const auto& cf : f.candidates)
    if (cf.ok && cf.candidate.label() == ch.candidate.label().substr(0, ch.candidate.label().size() - 4)) {
      EXPECT_GT(cf.fit.aicc(), ch.fit.aicc() + 10) << cf.candidate.label();
    }
  // One density ratio: the slope's candidates are refused, naming why (at one mixture C_size and
  // C_dens are not separable either, so every candidate is refused and the fit throws).
  auto one = samples(t, rng, 0.05, {1.5});
  for (auto& x : one) x.column_si = 0.1 + 0.8 * U(rng);
  std::string why;
  try {
    fit_segregation(one, all_segregation_candidates(false, true));
  } catch (const FitRejected& e) {
    why = e.what();
  }
  EXPECT_NE(why.find("asymmetric/d_small/pressure/inertial/column_si_rho' rejected: the column term's density-ratio slope "
                     "C_SI_rho needs runs at two or more density ratios"),
            std::string::npos)
      << why.substr(0, 400);
}

// The basal wall term ("/wall", docs/calibration.md §19): samples at heights 0.5-20 d above the
// base carry C_wall sqrt(g d) exp(-zeta / (l_wall d)) on top of a fan law; the "/wall" candidate is
// chosen and recovers both coefficients within 4 standard errors; without the term in the truth
// AICc keeps the plain law; a sample without a height rejects every wall candidate, naming why.
namespace {
std::vector<SegregationSample> with_wall(const SegregationVelocity& truth, double C_wall, double l_wall,
                                         std::mt19937_64& rng) {
  std::uniform_real_distribution<double> U(0.0, 1.0);
  auto out = samples(truth, rng, 0.05);
  SegregationVelocity wall;
  wall.C_wall = C_wall;
  wall.l_wall = l_wall;
  for (auto& a : out) {
    // Heights weighted toward the base, as a column's layers near it are (0.5-20 d).
    a.height_above_base = a.material.d_small * (0.5 + 19.5 * std::pow(U(rng), 2.0));
    a.w_rel += wall.wall_drift(a.height_above_base, a.material) * (1.0 - a.c);
  }
  return out;
}
}  // namespace

TEST(SegregationFit, WallTermCoefficientsAreRecovered) {
  std::mt19937_64 rng(41);
  SegregationVelocity t;
  t.C_size = 0.2;
  t.C_dens = 0.08;
  const double C_wall = 0.1, l_wall = 1.2;
  const auto s = with_wall(t, C_wall, l_wall, rng);
  const SegregationFit f = fit_segregation(s, all_segregation_candidates(false, false, true));
  EXPECT_EQ(f.candidates.size(), 72u);
  const auto& ch = f.chosen();
  EXPECT_TRUE(ch.candidate.wall) << ch.candidate.label();
  EXPECT_NE(ch.candidate.label().find("/wall"), std::string::npos) << ch.candidate.label();
  const double c = ch.fit.value("C_wall"), cse = ch.fit.std_error("C_wall");
  const double l = ch.fit.value("l_wall"), lse = ch.fit.std_error("l_wall");
  std::printf("[wall term] chosen %s: C_wall = %.4f +- %.4f (truth %.2f), l_wall = %.3f +- %.3f (truth %.2f)\n",
              ch.candidate.label().c_str(), c, cse, C_wall, l, lse, l_wall);
  EXPECT_LT(std::abs(c - C_wall), 4 * cse);
  EXPECT_LT(std::abs(l - l_wall), 4 * lse);
  EXPECT_LT(cse, 0.2 * C_wall);
  EXPECT_LT(lse, 0.2 * l_wall);
  EXPECT_DOUBLE_EQ(ch.closure().C_wall, c);
  EXPECT_DOUBLE_EQ(ch.closure().l_wall, l);
  for (size_t i = 0; i < s.size(); i += 37) {
    const auto& a = s[i];
    EXPECT_NEAR(ch.segregation_part(a), t.w_s(a.c, a.gammadot, a.p, a.material) * (1 - a.c), 5 * a.w_err) << i;
  }
}

TEST(SegregationFit, NoWallTermInTheTruthKeepsThePlainLaw) {
  std::mt19937_64 rng(43);
  SegregationVelocity t;
  t.C_size = 0.2;
  t.C_dens = 0.08;
  const SegregationFit f = fit_segregation(with_wall(t, 0.0, 1.0, rng), all_segregation_candidates(false, false, true));
  EXPECT_FALSE(f.chosen().candidate.wall) << f.chosen().candidate.label();
}

TEST(SegregationFit, WallTermNeedsTheHeightAtEverySample) {
  std::mt19937_64 rng(47);
  SegregationVelocity t;
  t.C_size = 0.2;
  t.C_dens = 0.08;
  auto s = with_wall(t, 0.1, 1.0, rng);
  s.front().height_above_base = std::numeric_limits<double>::quiet_NaN();  // a per-cell drift sample
  const SegregationFit f = fit_segregation(s, all_segregation_candidates(false, false, true));
  int rejected = 0;
  for (const auto& cf : f.candidates)
    if (cf.candidate.wall) {
      ++rejected;
      EXPECT_FALSE(cf.ok) << cf.candidate.label();
      EXPECT_NE(cf.rejected.find("height above the base"), std::string::npos) << cf.rejected;
    }
  EXPECT_EQ(rejected, 36);
  EXPECT_FALSE(f.chosen().candidate.wall);
}
