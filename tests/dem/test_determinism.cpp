// Reproducibility (same case and seed, same particles; the basis of the exact restart of
// dem_run.hpp).
//
// 1. The same case and seed give bit-identical particles after preparation (rough base,
//    random placement, settling, tilt) and after a stretch of chute flow; another seed
//    gives a different bed.
// 2. The force sums run in a fixed order (per particle: its pairs as first particle in list
//    order, then as second particle in list order; no atomics), so 1, 2 and 3 OpenMP
//    threads give bit-identical states, with the boundary ghosts chosen by timing, forced on
//    and forced off. (3 threads: the middle range reads ghosts of both neighbours and fills
//    ghosts for both, see contact_forces.cpp.)
// 3. An engine restored from state() at step n and run n more steps ends bit-identical to
//    the uninterrupted 2n-step run (the pair list is saved as built, so the summation order
//    and rebuild schedule continue unchanged).
// Bit-identical means every double compared with ==, not within a tolerance.
#include <gtest/gtest.h>

#include <cstdio>

#include "dem_test_support.hpp"

using namespace granrt::dem;

namespace {

DemParameters small_chute(int threads, long long seed) {
  granrt::Case c;
  c.set("geometry.W", 8.0);
  c.set("geometry.L", 8.0);
  c.set("geometry.H", 3.0);
  c.set("geometry.theta_deg", 25.0);
  c.set("dem.threads", static_cast<long long>(threads));
  c.set("dem.sort_interval", 500LL);
  // Softer contacts (t_c = 3e-4 s) and a denser placement keep the test short; the
  // determinism argument does not depend on the stiffness.
  c.set("dem.contact_time", 3e-4);
  c.set("dem.placement_fraction", 0.45);
  c.set("dem.settle_ke_threshold", 1e-6);  // a quick settle: bit-identity does not need a quiet bed
  c.set("initial.seed", seed);
  DemParameters p = DemParameters::from_case(c);
  p.min_particles_per_thread = 1;  // really use 2 threads on this small system
  return p;
}

bool identical(const Particles& a, const Particles& b, std::string* what) {
  if (a.size() != b.size() || a.n_moving != b.n_moving) {
    *what = "particle counts";
    return false;
  }
  const std::pair<const std::vector<double>*, const std::vector<double>*> fields[] = {
      {&a.x, &b.x},   {&a.y, &b.y},   {&a.z, &b.z},   {&a.vx, &b.vx}, {&a.vy, &b.vy}, {&a.vz, &b.vz},
      {&a.wx, &b.wx}, {&a.wy, &b.wy}, {&a.wz, &b.wz}, {&a.fx, &b.fx}, {&a.fy, &b.fy}, {&a.fz, &b.fz},
      {&a.radius, &b.radius}, {&a.hwx, &b.hwx}};
  for (const auto& [u, v] : fields)
    for (std::size_t i = 0; i < u->size(); ++i)
      if (!((*u)[i] == (*v)[i])) {
        *what = "particle index " + std::to_string(i);
        return false;
      }
  if (a.id != b.id || a.species != b.species || a.image_x != b.image_x || a.image_y != b.image_y) {
    *what = "ids, species or images";
    return false;
  }
  return true;
}

}  // namespace

TEST(Determinism, SameSeedSameBedAndFlowAcrossThreadCounts) {
  Engine a(small_chute(1, 42)), b(small_chute(1, 42)), c(small_chute(2, 42)), e(small_chute(3, 42));
  a.prepare();
  b.prepare();
  c.prepare();
  e.prepare();
  std::string what;
  EXPECT_TRUE(identical(a.particles(), b.particles(), &what)) << "after prepare, same seed: " << what;
  EXPECT_TRUE(identical(a.particles(), c.particles(), &what)) << "after prepare, 1 vs 2 threads: " << what;
  a.step(3000);
  b.step(3000);
  c.step(3000);
  e.step(3000);
  std::printf("[determinism] %zu moving + %zu base particles, %lld settling steps, %lld list builds, %lld sorts\n",
              a.n_moving(), a.n_base(), a.counters().prep_steps, static_cast<long long>(a.counters().list_builds),
              static_cast<long long>(a.counters().sorts));
  EXPECT_TRUE(identical(a.particles(), b.particles(), &what)) << "after flow, same seed: " << what;
  EXPECT_TRUE(identical(a.particles(), c.particles(), &what)) << "after flow, 1 vs 2 threads: " << what;
  EXPECT_TRUE(identical(a.particles(), e.particles(), &what)) << "after flow, 1 vs 3 threads: " << what;
  EXPECT_GT(a.counters().sorts, 1);
  EXPECT_GT(a.mean_downslope_velocity(), 0.0);

  // The boundary ghosts, forced on and off (the default chooses by timing): same bits.
  for (const auto mode : {ContactForces::GhostMode::kOn, ContactForces::GhostMode::kOff}) {
    ContactForces::set_ghost_mode(mode);
    Engine g(small_chute(2, 42));
    g.prepare();
    g.step(3000);
    ContactForces::set_ghost_mode(ContactForces::GhostMode::kAuto);
    EXPECT_TRUE(identical(a.particles(), g.particles(), &what))
        << "after flow, 1 vs 2 threads, ghosts " << (mode == ContactForces::GhostMode::kOn ? "on" : "off") << ": "
        << what;
  }

  Engine d(small_chute(1, 43));
  d.prepare();
  EXPECT_FALSE(identical(a.particles(), d.particles(), &what)) << "a different seed must give a different bed";
}

TEST(Determinism, RestartFromStateIsBitIdentical) {
  Engine full(small_chute(2, 7));
  full.prepare();
  full.step(2000);
  const EngineState mid = full.state();
  full.step(2000);

  Engine resumed(small_chute(1, 7));  // another thread count, too
  resumed.restore(mid);
  resumed.step(2000);
  std::string what;
  EXPECT_EQ(resumed.steps(), full.steps());
  EXPECT_EQ(resumed.time(), full.time());
  EXPECT_TRUE(identical(resumed.particles(), full.particles(), &what)) << what;
  EXPECT_EQ(resumed.contact_history().xi_x, full.contact_history().xi_x);
  EXPECT_EQ(resumed.counters().list_builds, full.counters().list_builds);
}
