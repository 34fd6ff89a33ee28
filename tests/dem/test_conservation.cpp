// Conservation (docs/model.md §6: energy conservation with no damping, momentum conservation).
//
// Energy: 512 polydisperse spheres on a cubic lattice of spacing 1.1 d filling the
// periodic 8.8 d x 8.8 d box (solid fraction 0.39, random velocities up to 0.2 m/s, no
// gravity), elastic (e = 1: gamma_n = 0) and frictionless: a Hamiltonian system, so
// E = kinetic + elastic is conserved up to the integrator's error. Velocity Verlet has no
// secular drift; its error is bounded and second order in dt: (w dt)^2/4 of the elastic
// energy of contacts in progress plus an O((w dt)^3) kick each time a contact opens or
// closes (the force law has a kink at delta = 0). We measure max_t |E(t)/E(0) - 1|:
//   (a) over the same span (50 t_c) at dt = t_c/50, /100, /200, /400: the error falls
//       with every halving of dt (the fitted order is printed; single chaotic trajectories
//       scatter too much for a sharper order criterion);
//   (b) a relative error below 1e-6 over 10^4 steps at dt = t_c/400, where theory puts
//       the error at (pi/400)^2/4 x (elastic fraction ~1.5%) ~ 2e-7;
//   (c) over 10^4 steps at the paper's dt = t_c/50 the same 1e-6 scaled by the second-order
//       factor (400/50)^2 = 64.
// Finding: at the production dt = t_c/50 the packing conserves energy to ~1e-5 – 3e-5 over
// 10^4 steps, not 1e-6: each contact event costs O((w dt)^3) and contacts are frequent.
//
// Momentum: with the paper's damping and friction (dissipative) and no gravity, the total
// linear momentum changes only by round-off: pair forces enter both particles with
// opposite signs, torques do not affect it. Tolerance 1e-13 of sum m |v|.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "dem_test_support.hpp"

using namespace granrt::dem;

namespace {

constexpr int kLattice = 8;
constexpr double kSpacing = 1.1;  // d

Engine lattice_gas(DemParameters par, double vmax) {
  Engine e(par);
  Rng rng(7);
  const double a = kSpacing * test::kD;
  for (int k = 0; k < kLattice; ++k)
    for (int j = 0; j < kLattice; ++j)
      for (int i = 0; i < kLattice; ++i) {
        const double r = 0.5 * test::kD * (1 + 0.05 * (2 * rng.uniform() - 1));
        e.add_particle(kSmall, r, {(i + 0.5) * a, (j + 0.5) * a, (k + 0.5) * a},
                       {vmax * (2 * rng.uniform() - 1), vmax * (2 * rng.uniform() - 1), vmax * (2 * rng.uniform() - 1)},
                       {50 * (2 * rng.uniform() - 1), 50 * (2 * rng.uniform() - 1), 50 * (2 * rng.uniform() - 1)});
      }
  e.step(0);
  return e;
}

DemParameters elastic_frictionless(int dt_divisor) {
  DemParameters par = test::paper_parameters(kLattice * kSpacing, kLattice * kSpacing);
  par.restitution = 1.0;
  par.friction = 0.0;
  par.dt = par.contact_time / dt_divisor;
  test::recompute_coefficients(par);
  return par;
}

double max_energy_error(int dt_divisor, long long steps) {
  Engine e = lattice_gas(elastic_frictionless(dt_divisor), 0.2);
  const double E0 = e.kinetic_energy() + e.elastic_energy();
  double worst = 0;
  const long long chunk = std::max<long long>(1, steps / 200);
  for (long long s = 0; s < steps; s += chunk) {
    e.step(chunk);
    worst = std::max(worst, std::fabs((e.kinetic_energy() + e.elastic_energy()) / E0 - 1));
  }
  return worst;
}

}  // namespace

TEST(Conservation, EnergyErrorFallsWithDt) {
  const int divisors[] = {50, 100, 200, 400};
  double err[4], sx = 0, sy = 0, sxx = 0, sxy = 0;
  for (int k = 0; k < 4; ++k) {
    const long long steps = 2500LL * divisors[k] / 50;  // 50 t_c each
    err[k] = max_energy_error(divisors[k], steps);
    std::printf("[energy] dt = t_c/%d, %lld steps: max |dE/E| = %.3e\n", divisors[k], steps, err[k]);
    const double x = std::log(1.0 / divisors[k]), y = std::log(err[k]);
    sx += x;
    sy += y;
    sxx += x * x;
    sxy += x * y;
  }
  const double order = (4 * sxy - sx * sy) / (4 * sxx - sx * sx);
  std::printf("[energy] fitted order %.2f\n", order);
  for (int k = 0; k < 3; ++k) EXPECT_LT(err[k + 1], err[k]) << "dt = t_c/" << divisors[k + 1];
  EXPECT_LT(err[3], 1e-6);  // 2 x 10^4 steps = 50 t_c at t_c/400
}

TEST(Conservation, EnergyOver1e4StepsAtFineAndProductionSteps) {
  const double fine = max_energy_error(400, 10000);
  const double production = max_energy_error(50, 10000);
  std::printf("[energy] 10^4 steps: dt = t_c/400 max |dE/E| = %.3e ; dt = t_c/50 (paper) max |dE/E| = %.3e\n", fine,
              production);
  EXPECT_LT(fine, 1e-6);
  // At the paper's dt the bound is the same theory scaled by (400/50)^2 = 64: < 64e-6.
  EXPECT_LT(production, 64e-6);
}

TEST(Conservation, LinearMomentumWithoutGravityToRoundOff) {
  DemParameters par = test::paper_parameters(kLattice * kSpacing, kLattice * kSpacing);  // e = 0.87, mu = 0.7
  Engine e = lattice_gas(par, 0.5);
  const auto P0 = e.momentum();
  double scale = 0;
  const Particles& p = e.particles();
  for (std::size_t i = 0; i < p.n_moving; ++i)
    scale += p.mass[i] * std::sqrt(p.vx[i] * p.vx[i] + p.vy[i] * p.vy[i] + p.vz[i] * p.vz[i]);
  e.step(10000);
  const auto P = e.momentum();
  std::printf("[momentum] after 10^4 steps: dP = (%.2e, %.2e, %.2e) kg m/s, sum m|v| = %.3e, contacts now %lld\n",
              P[0] - P0[0], P[1] - P0[1], P[2] - P0[2], scale, static_cast<long long>(e.counters().contacts));
  for (int a = 0; a < 3; ++a) EXPECT_LE(std::fabs(P[a] - P0[a]), 1e-13 * scale);
  EXPECT_GT(e.counters().list_builds, 1);  // the list was rebuilt during the run
}
