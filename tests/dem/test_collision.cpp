// Head-on binary collisions (docs/model.md §6: a head-on collision gives e and t_c).
// A linear spring-dashpot pair with k_n = m_eff (pi^2 + ln^2 e)/t_c^2 and
// gamma_n = -2 m_eff ln e / t_c is a damped oscillator of damped frequency pi/t_c: the
// contact lasts exactly t_c and the normal speed ratio is exactly e (at nominal size).
//
// Discretisation (theory, velocity Verlet at dt = t_c/50, as LAMMPS): the dashpot force
// jumps at the start (to +gamma_n |v_in|) and at the end (from -gamma_n v_out) of a
// contact. The step that straddles a jump applies it for a whole step instead of the
// straddled fraction, so one collision's speed ratio is off by up to
//   |de/e| <= gamma_n dt / m_eff = 2 |ln e| dt / t_c = 0.557%   (plus the O((w dt)^2/24)
// = 0.016% Verlet phase error), depending on where the contact starts within a step;
// averaged over entry phases it cancels. Finding: a single collision can therefore miss the
// 0.5% tolerance on e (measured worst case +0.51%, for ~10% of phases); the phase average is
// within 0.05%. The test checks: the average over 20 uniformly spaced entry phases within
// the 0.5% tolerance (e) and 1% (t_c), and every single collision within the theoretical
// bound 0.557% + 0.016% (e) and 1% (t_c).
//
// Measurement: the surface gap s(t) = |r_i - r_j| - (R_i + R_j) is linear in time in free
// flight, so the contact start and end are the zero crossings of the free-flight lines
// extrapolated from the two steps before contact and the two steps after it; the normal
// speeds in and out are the slopes of those lines.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "dem_test_support.hpp"

using namespace granrt::dem;

namespace {

struct CollisionResult {
  double restitution = 0, duration = 0;
};

/// Two moving particles (or one moving and one base particle when b == kBase, or the
/// floor when floor == true) approaching head-on along unit direction u at speed v0.
CollisionResult collide(Species a, Species b, bool floor, const double u_in[3], double entry_phase = 0.0) {
  DemParameters par = test::paper_parameters();
  par.floor = floor;
  Engine e(par);
  const double ra = test::nominal_radius(par, a);
  const double rb = floor ? 0.0 : test::nominal_radius(par, b);
  const double un = std::sqrt(u_in[0] * u_in[0] + u_in[1] * u_in[1] + u_in[2] * u_in[2]);
  double u[3] = {u_in[0] / un, u_in[1] / un, u_in[2] / un};
  const double v0 = 0.5;  // m/s relative approach speed
  const double gap0 = 0.05 * test::kD + entry_phase * v0 * par.dt;
  const double c[3] = {10 * test::kD, 10 * test::kD, 10 * test::kD};
  if (floor || b == kBase) {
    // The immovable partner below; the moving particle above, falling along -z.
    u[0] = 0;
    u[1] = 0;
    u[2] = 1;
    const double zb = 0.0;
    if (!floor) e.add_particle(kBase, rb, {c[0], c[1], zb});
    e.add_particle(a, ra, {c[0], c[1], zb + ra + rb + gap0}, {0, 0, -v0});
  } else {
    const double sep = ra + rb + gap0;
    // Centre of mass at rest.
    const double ma = par.species[a].nominal_mass(), mb = par.species[b].nominal_mass();
    const double va = v0 * mb / (ma + mb), vb = v0 * ma / (ma + mb);
    e.add_particle(a, ra, {c[0] + 0.5 * sep * u[0], c[1] + 0.5 * sep * u[1], c[2] + 0.5 * sep * u[2]},
                   {-va * u[0], -va * u[1], -va * u[2]});
    e.add_particle(b, rb, {c[0] - 0.5 * sep * u[0], c[1] - 0.5 * sep * u[1], c[2] - 0.5 * sep * u[2]},
                   {vb * u[0], vb * u[1], vb * u[2]});
  }
  const Particles& p = e.particles();
  auto gap = [&]() {
    if (floor) return p.z[0] - p.radius[0];
    const double dx = p.x[0] - p.x[1], dy = p.y[0] - p.y[1], dz = p.z[0] - p.z[1];
    return std::sqrt(dx * dx + dy * dy + dz * dz) - p.radius[0] - p.radius[1];
  };
  std::vector<double> t{0.0}, s{gap()};
  int phase = 0;  // 0 approaching, 1 in contact, 2 separated
  std::size_t last_free_in = 0, first_free_out = 0;
  while (phase < 2 || t.size() < first_free_out + 3) {
    e.step(1);
    t.push_back(e.time());
    s.push_back(gap());
    if (phase == 0 && s.back() < 0) {
      phase = 1;
      last_free_in = s.size() - 2;
    } else if (phase == 1 && s.back() > 0) {
      phase = 2;
      first_free_out = s.size() - 1;
    }
    if (t.size() > 100000) ADD_FAILURE() << "collision never ended";
    if (t.size() > 100000) break;
  }
  // Free-flight lines: in through (k-1, k), out through (m, m+1).
  const std::size_t k = last_free_in, m = first_free_out;
  const double vin = (s[k] - s[k - 1]) / (t[k] - t[k - 1]);
  const double vout = (s[m + 1] - s[m]) / (t[m + 1] - t[m]);
  const double t_in = t[k] - s[k] / vin;
  const double t_out = t[m] - s[m] / vout;
  return {-vout / vin, t_out - t_in};
}

void check(const char* name, Species a, Species b, bool floor) {
  const DemParameters par = test::paper_parameters();
  const double u[3] = {0.48, -0.6, 0.64};  // oblique to the axes (3D geometry), head-on
  const int phases = 20;
  const double bound_e = 2.0 * std::fabs(std::log(par.restitution)) * par.dt / par.contact_time +
                         std::pow(M_PI * par.dt / par.contact_time, 2) / 24.0;
  double mean_e = 0, mean_t = 0, worst_e = 0, worst_t = 0;
  for (int k = 0; k < phases; ++k) {
    const CollisionResult r = collide(a, b, floor, u, static_cast<double>(k) / phases);
    const double de = r.restitution / par.restitution - 1, dt = r.duration / par.contact_time - 1;
    mean_e += r.restitution / phases;
    mean_t += r.duration / phases;
    if (std::fabs(de) > std::fabs(worst_e)) worst_e = de;
    if (std::fabs(dt) > std::fabs(worst_t)) worst_t = dt;
    EXPECT_LE(std::fabs(de), bound_e) << name << " entry phase " << k;
    EXPECT_LE(std::fabs(dt), 0.01) << name << " entry phase " << k;
  }
  std::printf("[collision] %-12s mean e = %.6f (rel. err %+.2e, worst %+.2e)  mean t_c = %.6e s (rel. err %+.2e, worst %+.2e)\n",
              name, mean_e, mean_e / par.restitution - 1, worst_e, mean_t, mean_t / par.contact_time - 1, worst_t);
  EXPECT_NEAR(mean_e / par.restitution, 1.0, 0.005) << name;
  EXPECT_NEAR(mean_t / par.contact_time, 1.0, 0.01) << name;
}

}  // namespace

TEST(HeadOnCollision, SmallSmall) { check("small-small", kSmall, kSmall, false); }
TEST(HeadOnCollision, SmallLarge) { check("small-large", kSmall, kLarge, false); }
TEST(HeadOnCollision, LargeLarge) { check("large-large", kLarge, kLarge, false); }
TEST(HeadOnCollision, SmallBase) { check("small-base", kSmall, kBase, false); }
TEST(HeadOnCollision, LargeBase) { check("large-base", kLarge, kBase, false); }
TEST(HeadOnCollision, SmallFloor) { check("small-floor", kSmall, kBase, true); }
TEST(HeadOnCollision, LargeFloor) { check("large-floor", kLarge, kBase, true); }
