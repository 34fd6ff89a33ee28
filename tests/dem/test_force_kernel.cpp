// The AVX-512 force kernel (and drift, and neighbour scan) against the portable code:
// the same IEEE operations in the same order, so the states must agree bit for bit
// (memcmp of every double, so that even the sign of a zero counts), for the default contact
// law and for hertz with linear_nohistory (the other instantiation of every kernel; its masses
// also come through the boundary ghosts, forced on). Skipped on CPUs without AVX-512, where only
// the portable kernel exists.
#include <gtest/gtest.h>

#include <cstring>

#include "dem_test_support.hpp"

using namespace granrt::dem;

namespace {

DemParameters chute(int threads, bool hertz_nohistory = false) {
  granrt::Case c;
  if (hertz_nohistory) {
    c.set("dem.contact.normal", std::string("hertz"));
    c.set("dem.contact.tangential", std::string("linear_nohistory"));
    c.set("dem.tangential_damping", 0.5);
  }
  c.set("geometry.W", 8.0);
  c.set("geometry.L", 8.0);
  c.set("geometry.H", 4.0);
  c.set("geometry.theta_deg", 25.0);
  c.set("dem.threads", static_cast<long long>(threads));
  c.set("dem.sort_interval", 500LL);
  c.set("dem.contact_time", 3e-4);
  c.set("dem.placement_fraction", 0.45);
  c.set("dem.settle_ke_threshold", 1e-6);
  c.set("initial.seed", 7LL);
  DemParameters p = DemParameters::from_case(c);
  p.min_particles_per_thread = 1;
  return p;
}

bool same_bits(const std::vector<double>& a, const std::vector<double>& b) {
  return a.size() == b.size() && (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0);
}

struct KernelRun {
  Particles p;
  std::vector<double> xi_x, xi_y, xi_z, pfx, pfy, pfz, flz;
  StepCounters k;
};

KernelRun run_from(const EngineState& s, int threads, bool vector, long long steps, bool hertz_nohistory) {
  ContactForces::set_vector_kernel(vector);
  Engine e(chute(threads, hertz_nohistory));
  e.restore(s);
  e.step(steps);
  ContactForces::set_vector_kernel(true);
  KernelRun r;
  r.p = e.particles();
  r.xi_x = e.contact_history().xi_x;
  r.xi_y = e.contact_history().xi_y;
  r.xi_z = e.contact_history().xi_z;
  r.pfx = e.contact_forces().pair_fx();
  r.pfy = e.contact_forces().pair_fy();
  r.pfz = e.contact_forces().pair_fz();
  r.flz = e.contact_forces().floor_fz();
  r.k = e.counters();
  return r;
}

}  // namespace

TEST(ForceKernel, VectorAndPortableKernelsAreBitIdentical) {
  ContactForces::set_vector_kernel(true);
  if (!ContactForces::vector_kernel()) GTEST_SKIP() << "no AVX-512 on this CPU: only the portable kernel";
  Engine prep(chute(1));
  prep.prepare();
  prep.step(200);
  const EngineState s = prep.state();
  for (const bool hertz_nohistory : {false, true})
  for (int threads : {1, 2}) {
    // 3000 steps (1500 for the other law, which starts from the same bed, prepared with the default
    // law): list rebuilds and a re-sort happen on the way (checked below).
    if (hertz_nohistory) ContactForces::set_ghost_mode(ContactForces::GhostMode::kOn);
    const long long steps = hertz_nohistory ? 1500 : 3000;  // still a re-sort and list rebuilds
    const KernelRun a = run_from(s, threads, true, steps, hertz_nohistory),
                    b = run_from(s, threads, false, steps, hertz_nohistory);
    ContactForces::set_ghost_mode(ContactForces::GhostMode::kAuto);
    SCOPED_TRACE(std::string(hertz_nohistory ? "hertz + linear_nohistory" : "hooke + linear_history") + ", threads " +
                 std::to_string(threads));
    EXPECT_GT(a.k.list_builds, s.list_builds + 1);
    EXPECT_GT(a.k.contacts, 0);
    EXPECT_EQ(a.k.contacts, b.k.contacts);
    EXPECT_EQ(a.k.list_builds, b.k.list_builds);
    for (const auto& [u, v, name] :
         {std::tuple{&a.p.x, &b.p.x, "x"}, {&a.p.y, &b.p.y, "y"}, {&a.p.z, &b.p.z, "z"}, {&a.p.vx, &b.p.vx, "vx"},
          {&a.p.vy, &b.p.vy, "vy"}, {&a.p.vz, &b.p.vz, "vz"}, {&a.p.wx, &b.p.wx, "wx"}, {&a.p.wy, &b.p.wy, "wy"},
          {&a.p.wz, &b.p.wz, "wz"}, {&a.p.fx, &b.p.fx, "fx"}, {&a.p.fy, &b.p.fy, "fy"}, {&a.p.fz, &b.p.fz, "fz"},
          {&a.p.tx, &b.p.tx, "tx"}, {&a.p.ty, &b.p.ty, "ty"}, {&a.p.tz, &b.p.tz, "tz"}, {&a.p.hwx, &b.p.hwx, "hwx"},
          {&a.p.hwy, &b.p.hwy, "hwy"}, {&a.xi_x, &b.xi_x, "xi_x"}, {&a.xi_y, &b.xi_y, "xi_y"},
          {&a.xi_z, &b.xi_z, "xi_z"}, {&a.pfx, &b.pfx, "pair_fx"}, {&a.pfy, &b.pfy, "pair_fy"},
          {&a.pfz, &b.pfz, "pair_fz"}, {&a.flz, &b.flz, "floor_fz"}})
      EXPECT_TRUE(same_bits(*u, *v)) << name;
  }
}
