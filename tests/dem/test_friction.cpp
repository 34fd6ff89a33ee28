// Friction (docs/model.md §6: the Coulomb limit): the Cundall–Strack tangential law with Coulomb limit.
//
// 1. Coulomb limit per step: |F_t| <= mu |F_n| at every step of oblique impacts (pair and
//    floor), with equality while the contact slides.
// 2. Oblique impact on the floor (fixed normal z): with gross slip throughout, the
//    tangential impulse equals mu sum |F_n| dt exactly (the discrete impulse, to round-off);
//    with a small tangential speed the contact sticks and the impulse stays below it.
// 3. A sphere on a flat incline (floor, gravity tilted by theta). Newton + Euler for a
//    solid sphere (I = 2/5 m r^2) give: rolling without slip, a = 5/7 g sin(theta), needs a
//    friction force 2/7 m g sin(theta) <= mu m g cos(theta), i.e. tan(theta) <= 7/2 mu (the
//    contact point sticks); above, it slides with a = g (sin(theta) - mu cos(theta)) and
//    angular acceleration 5 mu g cos(theta) / (2 r).
//    The undamped tangential spring oscillates around the static friction force at
//    omega_t = sqrt(3.5 k_t/m) = pi/t_c with a velocity amplitude ~ (2/7) g sin(theta)/omega_t
//    = 4e-5 m/s; the acceleration from a least-squares fit over 0.01 s is then accurate to
//    ~2e-3 relative: tolerance 0.5%. The contact-point slip speed while rolling stays below
//    4 x that amplitude.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>

#include "dem_test_support.hpp"

using namespace granrt::dem;

namespace {

double slope_of(const std::vector<double>& t, const std::vector<double>& v) {
  double mt = 0, mv = 0;
  for (std::size_t k = 0; k < t.size(); ++k) {
    mt += t[k];
    mv += v[k];
  }
  mt /= t.size();
  mv /= v.size();
  double num = 0, den = 0;
  for (std::size_t k = 0; k < t.size(); ++k) {
    num += (t[k] - mt) * (v[k] - mv);
    den += (t[k] - mt) * (t[k] - mt);
  }
  return num / den;
}

struct FloorImpact {
  double tangential_impulse = 0;  ///< |m dv_y| (N s)
  double coulomb_impulse = 0;     ///< mu sum |F_n| dt (N s)
  double worst_ratio = 0;         ///< max |F_t| / (mu |F_n|) over contact steps
};

FloorImpact floor_impact(double vt, double vn) {
  DemParameters par = test::paper_parameters();
  par.floor = true;
  Engine e(par);
  const double r = test::nominal_radius(par, kSmall);
  e.add_particle(kSmall, r, {0.05, 0.05, r + 0.01 * test::kD}, {0, vt, -vn});
  const Particles& p = e.particles();
  const double m = p.mass[0];
  const double vy0 = vt;
  FloorImpact out;
  bool touched = false;
  for (int k = 0; k < 5000; ++k) {
    e.step(1);
    const double fn = e.contact_forces().floor_fz()[0];
    const double ftx = e.contact_forces().floor_fx()[0], fty = e.contact_forces().floor_fy()[0];
    if (fn != 0.0 || fty != 0.0) {
      touched = true;
      out.coulomb_impulse += par.friction * std::fabs(fn) * par.dt;
      out.worst_ratio = std::max(out.worst_ratio, std::hypot(ftx, fty) / (par.friction * std::fabs(fn)));
    } else if (touched) {
      break;
    }
  }
  EXPECT_TRUE(touched);
  out.tangential_impulse = std::fabs(m * (p.vy[0] - vy0));
  return out;
}

struct InclineResult {
  double a = 0, alpha = 0, slip = 0, v = 0;
};

InclineResult incline(double mu, double theta_deg) {
  DemParameters par = test::paper_parameters();
  par.floor = true;
  par.friction = mu;
  test::recompute_coefficients(par);
  Engine e(par);
  const double r = test::nominal_radius(par, kSmall);
  const double th = theta_deg * std::numbers::pi / 180.0;
  const double m = par.species[kSmall].nominal_mass();
  const double g = par.gravity;
  const double z_eq = r - m * g * std::cos(th) / par.coefficients(kSmall, kBase).k_n;
  e.add_particle(kSmall, r, {0.05, 0.05, z_eq});
  e.set_gravity({0.0, g * std::sin(th), -g * std::cos(th)});
  const Particles& p = e.particles();
  e.step(5000);  // 0.01 s: let the static spring load
  std::vector<double> t, vy, wx;
  for (int k = 0; k < 5000; ++k) {
    e.step(1);
    t.push_back(e.time());
    vy.push_back(p.vy[0]);
    wx.push_back(p.wx[0]);
  }
  InclineResult res;
  res.a = slope_of(t, vy);
  res.alpha = slope_of(t, wx);
  res.v = p.vy[0];
  res.slip = p.vy[0] + p.radius[0] * p.wx[0];  // contact-point velocity along y
  return res;
}

}  // namespace

TEST(Friction, CoulombLimitEveryStepOfObliquePairImpact) {
  for (double vt : {5.0, 0.5, 0.01}) {
    DemParameters par = test::paper_parameters();
    Engine e(par);
    const double r = test::nominal_radius(par, kSmall);
    const double c = 10 * test::kD;
    // Touching (gap 1e-4 d): the contact starts within a step, before the spheres shear apart.
    e.add_particle(kSmall, r, {c, c, c + r + 5e-5 * test::kD}, {0.5 * vt, 0.0, -0.25});
    e.add_particle(kSmall, r, {c, c, c - r - 5e-5 * test::kD}, {-0.5 * vt, 0.0, 0.25});
    const Particles& p = e.particles();
    int contact_steps = 0, sliding_steps = 0;
    for (int k = 0; k < 600; ++k) {
      e.step(1);
      if (e.contact_forces().pair_fx().empty()) continue;
      const double fx = e.contact_forces().pair_fx()[0], fy = e.contact_forces().pair_fy()[0],
                   fz = e.contact_forces().pair_fz()[0];
      if (fx == 0 && fy == 0 && fz == 0) continue;
      const int i = e.neighbor_list().first()[0], j = e.neighbor_list().second()[0];
      double n[3] = {p.x[i] - p.x[j], p.y[i] - p.y[j], p.z[i] - p.z[j]};
      const double nn = std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
      for (double& q : n) q /= nn;
      const double fn = fx * n[0] + fy * n[1] + fz * n[2];
      const double ft = std::sqrt(std::pow(fx - fn * n[0], 2) + std::pow(fy - fn * n[1], 2) + std::pow(fz - fn * n[2], 2));
      EXPECT_LE(ft, par.friction * std::fabs(fn) * (1 + 1e-12) + 1e-15) << "vt " << vt << " step " << k;
      ++contact_steps;
      sliding_steps += ft > par.friction * std::fabs(fn) * (1 - 1e-9);
    }
    EXPECT_GT(contact_steps, 40);
    std::printf("[friction] pair impact v_t = %.2f m/s: %d contact steps, %d at the Coulomb limit\n", vt, contact_steps,
                sliding_steps);
    if (vt == 5.0) {
      EXPECT_EQ(sliding_steps, contact_steps);  // gross slip
    } else if (vt == 0.01) {
      EXPECT_LT(sliding_steps, contact_steps);  // sticks for part of the contact
    }
  }
}

TEST(Friction, SlidingImpactImpulseEqualsCoulombLimit) {
  const FloorImpact s = floor_impact(5.0, 0.5);
  std::printf("[friction] sliding floor impact: J_t = %.9e, mu sum|F_n| dt = %.9e N s (rel %.1e), max |F_t|/mu|F_n| = %.15f\n",
              s.tangential_impulse, s.coulomb_impulse, s.tangential_impulse / s.coulomb_impulse - 1, s.worst_ratio);
  EXPECT_NEAR(s.tangential_impulse / s.coulomb_impulse, 1.0, 1e-9);
  EXPECT_LE(s.worst_ratio, 1.0 + 1e-12);
  const FloorImpact k = floor_impact(0.01, 0.5);
  std::printf("[friction] sticking floor impact: J_t / (mu sum|F_n| dt) = %.4f\n",
              k.tangential_impulse / k.coulomb_impulse);
  EXPECT_LT(k.tangential_impulse, k.coulomb_impulse);
  EXPECT_LE(k.worst_ratio, 1.0 + 1e-12);
}

TEST(Friction, SphereRollsWithoutSlipBelowThreshold) {
  const double g = 9.81;
  for (auto [mu, th] : {std::pair{0.7, 23.0}, {0.1, 18.0}}) {
    const InclineResult r = incline(mu, th);
    const double t = th * std::numbers::pi / 180.0;
    const double a = 5.0 / 7.0 * g * std::sin(t);
    const double amp = 2.0 / 7.0 * g * std::sin(t) / (std::numbers::pi / 1e-4);
    std::printf("[friction] incline mu = %.2f theta = %.0f: a = %.6f (rolling 5/7 g sin = %.6f, rel %+.1e), slip %.1e m/s\n",
                mu, th, r.a, a, r.a / a - 1, r.slip);
    EXPECT_NEAR(r.a / a, 1.0, 0.005);
    EXPECT_LT(std::fabs(r.slip), 4 * amp);  // the contact point sticks
  }
}

TEST(Friction, SphereSlidesAboveThreshold) {
  const double g = 9.81, mu = 0.1;
  for (double th : {21.0, 30.0}) {
    const InclineResult r = incline(mu, th);
    const double t = th * std::numbers::pi / 180.0;
    const double a = g * (std::sin(t) - mu * std::cos(t));
    const double r0 = 3e-3;
    const double alpha = -5.0 * mu * g * std::cos(t) / (2.0 * r0);  // about -x for motion along +y
    std::printf("[friction] incline mu = %.2f theta = %.0f: a = %.6f (sliding g(sin - mu cos) = %.6f, rel %+.1e), "
                "alpha = %.3f (%.3f), slip %.3e m/s\n",
                mu, th, r.a, a, r.a / a - 1, r.alpha, alpha, r.slip);
    EXPECT_NEAR(r.a / a, 1.0, 0.005);
    EXPECT_NEAR(r.alpha / alpha, 1.0, 0.005);
    EXPECT_GT(r.slip, 0.0);  // the contact point slides downslope
  }
}
