// Periodic images and the frozen base (docs/model.md §6: periodic images; the base never moves).
//
// 1. A contact across the x boundary, the y boundary or the corner gives the same forces
//    and torques as the same pair translated into the interior: the image shift only
//    changes how the separation is computed, so the difference is round-off of positions
//    of size ~W: k_n ulp(W) / F ~ 1e-11 relative. Tolerance 1e-9 relative.
// 2. A frictional sliding contact drifting across the corner of the box while its list is
//    rebuilt every few steps (skin 0.01 d), re-sorted at every rebuild (so the pair's
//    order and the periodic image change during the contact) ends with the same
//    velocities and spins as the interior copy with one list for the whole contact: the
//    spring is carried by particle identity. Tolerance 1e-9 of the speeds (round-off).
// 3. Base particles never move: grains rain onto a rough base under gravity; every base
//    coordinate is bit-identical afterwards and no base particle has a velocity.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "dem_test_support.hpp"

using namespace granrt::dem;

namespace {

struct PairState {
  double f[2][3], t[2][3], v[2][3], w[2][3];
  long long builds = 0, sorts = 0, wraps = 0;
};

/// Two touching, sliding, spinning small grains centred at (cx, cy), pair axis along `axis`.
PairState run_pair(DemParameters par, double cx, double cy, const double axis[3], const double drift[3], int steps) {
  Engine e(par);
  const double r = test::nominal_radius(par, kSmall);
  const double half = r - 2e-4 * test::kD;  // overlap 4e-4 d at the start
  const double z = 5 * test::kD;
  const double W = par.W, L = par.L;
  auto wrap = [](double x, double P) { return x - std::floor(x / P) * P; };
  e.add_particle(kSmall, r, {wrap(cx + half * axis[0], W), wrap(cy + half * axis[1], L), z + half * axis[2]},
                 {drift[0] - 0.3, drift[1] + 0.2, drift[2] + 0.05}, {10, -20, 5});  // approaching
  e.add_particle(kSmall, r, {wrap(cx - half * axis[0], W), wrap(cy - half * axis[1], L), z - half * axis[2]},
                 {drift[0] + 0.3, drift[1] - 0.2, drift[2] - 0.05}, {-5, 15, 30});
  e.step(steps);
  PairState s{};
  const Particles& p = e.particles();
  s.builds = e.counters().list_builds;
  s.sorts = e.counters().sorts;
  s.wraps = std::abs(p.image_x[0]) + std::abs(p.image_y[0]) + std::abs(p.image_x[1]) + std::abs(p.image_y[1]);
  for (std::size_t i = 0; i < 2; ++i) {
    const std::size_t k = p.id[0] == static_cast<std::int64_t>(i) ? 0 : 1;  // by identity
    const double f[3] = {p.fx[k], p.fy[k], p.fz[k]}, t[3] = {p.tx[k], p.ty[k], p.tz[k]};
    const double v[3] = {p.vx[k], p.vy[k], p.vz[k]}, w[3] = {p.wx[k], p.wy[k], p.wz[k]};
    for (int a = 0; a < 3; ++a) {
      s.f[i][a] = f[a];
      s.t[i][a] = t[a];
      s.v[i][a] = v[a];
      s.w[i][a] = w[a];
    }
  }
  return s;
}

double max_rel_diff(const double a[2][3], const double b[2][3]) {
  double scale = 0, diff = 0;
  for (int i = 0; i < 2; ++i)
    for (int k = 0; k < 3; ++k) {
      scale = std::max(scale, std::fabs(b[i][k]));
      diff = std::max(diff, std::fabs(a[i][k] - b[i][k]));
    }
  return diff / scale;
}

}  // namespace

TEST(Periodic, ContactAcrossBoundaryEqualsInteriorCopy) {
  const DemParameters par = test::paper_parameters(10, 10);
  const double W = par.W, L = par.L;
  const double axis[3] = {0.8, 0.36, 0.48};
  const double still[3] = {0, 0, 0};
  const PairState interior = run_pair(par, 0.5 * W, 0.5 * L, axis, still, 5);
  struct {
    const char* name;
    double cx, cy;
  } cases[] = {{"x boundary", 0.0, 0.5 * L}, {"y boundary", 0.5 * W, 0.0}, {"corner", 0.0, 0.0}, {"far corner", W, L}};
  for (const auto& c : cases) {
    const PairState s = run_pair(par, c.cx, c.cy, axis, still, 5);
    const double df = max_rel_diff(s.f, interior.f), dt = max_rel_diff(s.t, interior.t);
    std::printf("[periodic] %-10s: force rel. diff %.1e, torque rel. diff %.1e\n", c.name, df, dt);
    EXPECT_LT(df, 1e-9) << c.name;
    EXPECT_LT(dt, 1e-9) << c.name;
    EXPECT_GT(std::fabs(interior.t[0][0]) + std::fabs(interior.t[0][1]), 0.0);  // friction acts
  }
}

TEST(Periodic, ContactHistorySurvivesWrapsRebuildsAndSorts) {
  DemParameters fixed = test::paper_parameters(10, 10);
  fixed.skin = 0.5 * test::kD;  // one list for the whole contact
  fixed.sort_interval = 0;
  DemParameters churn = fixed;
  churn.skin = 0.01 * test::kD;  // rebuild every few steps
  churn.sort_interval = 1;       // re-sort at every rebuild
  const double axis[3] = {0.6, 0.0, 0.8};
  const double drift[3] = {3.0, 3.0, 0.0};  // crosses the corner during the contact
  const int steps = 60;                      // beyond the end of the contact (~50 steps)
  const double W = fixed.W, L = fixed.L;
  const double dist = 3.0 * steps * fixed.dt;
  const PairState interior = run_pair(fixed, 0.5 * W, 0.5 * L, axis, drift, steps);
  const PairState boundary = run_pair(churn, W - 0.5 * dist, L - 0.5 * dist, axis, drift, steps);
  const double dv = max_rel_diff(boundary.v, interior.v), dw = max_rel_diff(boundary.w, interior.w);
  std::printf("[periodic] sliding contact across the corner with rebuilds + sorts: velocity rel. diff %.1e, spin rel. diff %.1e\n",
              dv, dw);
  std::printf("[periodic]   churned run: %lld list builds, %lld sorts, %lld periodic wraps; interior run: %lld builds\n",
              boundary.builds, boundary.sorts, boundary.wraps, interior.builds);
  EXPECT_LT(dv, 1e-9);
  EXPECT_LT(dw, 1e-9);
  EXPECT_GE(boundary.builds, 5);
  EXPECT_GE(boundary.wraps, 2);
  EXPECT_EQ(interior.builds, 1);
  // The spring mattered: the spins changed by a lot during the contact.
  EXPECT_GT(std::fabs(interior.w[0][1] - (-20.0)), 1.0);

  // Without the carried spring the result would differ: zeroing it at every rebuild is
  // what a list keyed by index would do; check the engine's answer is far from that by
  // running the churned case with the fixed list but the spring disabled (k_t = 0 keeps
  // only the Coulomb/damping part).
  DemParameters nospring = fixed;
  nospring.coefficients = PairCoefficients::from_contact_time(nospring.species, nospring.contact_time,
                                                               nospring.restitution, nospring.friction, 0.0, 0.0);
  const PairState ns = run_pair(nospring, 0.5 * W, 0.5 * L, axis, drift, steps);
  EXPECT_GT(max_rel_diff(ns.w, interior.w), 1e-3);
}

TEST(Periodic, BaseParticlesNeverMove) {
  granrt::Case c;
  c.set("geometry.W", 8.0);
  c.set("geometry.L", 8.0);
  c.set("dem.threads", 1LL);
  DemParameters par = DemParameters::from_case(c);
  Engine e(par);
  const RoughBase& base = e.build_rough_base();
  std::printf("[base] %zu grains, areal compacity %.4f (target %.2f), %d relaxation sweeps\n", base.grains.size(),
              base.compacity, par.base_compacity, base.sweeps);
  // The grain count is an integer: the compacity is reachable to half a grain's area.
  const double grain = M_PI * std::pow(0.525 * test::kD, 2) / (par.W * par.L);
  EXPECT_NEAR(base.compacity, par.base_compacity, 0.5 * grain);
  Rng rng(3);
  // Layers of 6 grains on a 3 x 2 grid (spacing > large diameter), random lateral jitter.
  for (int k = 0; k < 60; ++k)
    e.add_particle(k % 3 == 0 ? kLarge : kSmall, 0.5 * test::kD * (k % 3 == 0 ? 2 : 1),
                   {(k % 3 + 0.5) * par.W / 3 + rng.uniform(-0.1, 0.1) * test::kD,
                    ((k / 3) % 2 + 0.5) * par.L / 2 + rng.uniform(-0.1, 0.1) * test::kD, (2 + 2.5 * (k / 6)) * test::kD},
                   {rng.uniform(-0.5, 0.5), rng.uniform(-0.5, 0.5), -1.0});
  e.set_gravity({0, 0, -9.81});
  const Particles& p = e.particles();
  const std::vector<double> bx(p.x.begin() + static_cast<long>(p.n_moving), p.x.end());
  const std::vector<double> by(p.y.begin() + static_cast<long>(p.n_moving), p.y.end());
  const std::vector<double> bz(p.z.begin() + static_cast<long>(p.n_moving), p.z.end());
  long long base_contacts = 0;
  for (int k = 0; k < 50; ++k) {
    e.step(200);
    for (std::size_t q = 0; q < e.neighbor_list().pairs(); ++q)
      if (e.neighbor_list().second()[q] >= static_cast<int>(p.n_moving) && e.contact_forces().pair_fz()[q] != 0.0)
        ++base_contacts;
  }
  EXPECT_GT(base_contacts, 0);
  for (std::size_t i = p.n_moving; i < p.size(); ++i) {
    const std::size_t b = i - p.n_moving;
    EXPECT_EQ(p.x[i], bx[b]);
    EXPECT_EQ(p.y[i], by[b]);
    EXPECT_EQ(p.z[i], bz[b]);
    EXPECT_EQ(p.vx[i], 0.0);
    EXPECT_EQ(p.vy[i], 0.0);
    EXPECT_EQ(p.vz[i], 0.0);
    EXPECT_EQ(p.wx[i], 0.0);
    EXPECT_EQ(p.inv_mass[i], 0.0);
  }
}
