// The transverse body forcing of the viscosity calibration (granrt/transverse_forcing.hpp,
// Engine::set_transverse_forcing): a_x(z) = A sin(pi/2 min(z/H, 1)) on every moving grain.
//  1. Forces: with the forcing on, F_x of every grain differs from the unforced force by
//     exactly m a_x(z) (same contacts, same state), F_y, F_z and torques are unchanged.
//  2. Momentum: a free lattice gas with no gravity gains x-momentum at the rate sum m a_x(z)
//     (contacts are internal forces), to round-off over 200 steps.
#include <gtest/gtest.h>

#include <cmath>

#include "dem_test_support.hpp"
#include "granrt/dem/engine.hpp"
#include "granrt/dem/rng.hpp"
#include "granrt/transverse_forcing.hpp"

using namespace granrt::dem;

namespace {

Engine dense_gas(double A, double H) {
  DemParameters par = test::paper_parameters(8, 8);
  par.floor = false;
  Engine e(par);
  e.set_gravity({0.0, 0.0, 0.0});
  Rng rng(3);
  const double a = 1.02 * test::kD;  // nearly touching: many contacts once they move
  for (int k = 0; k < 6; ++k)
    for (int j = 0; j < 7; ++j)
      for (int i = 0; i < 7; ++i)
        e.add_particle(kSmall, 0.5 * test::kD, {(i + 0.5) * a, (j + 0.5) * a, (k + 0.5) * a},
                       {0.2 * (2 * rng.uniform() - 1), 0.2 * (2 * rng.uniform() - 1), 0.2 * (2 * rng.uniform() - 1)},
                       {0, 0, 0});
  e.set_transverse_forcing(A, H);
  e.step(0);
  return e;
}

}  // namespace

TEST(TransverseForcing, AddsExactlyMassTimesProfileToFx) {
  const double A = 0.3, H = 4 * test::kD;
  Engine off0 = dense_gas(0.0, H), on0 = dense_gas(A, H);
  const Particles &p = off0.particles(), &q = on0.particles();
  ASSERT_EQ(p.n_moving, q.n_moving);
  double worst = 0;
  for (std::size_t i = 0; i < p.n_moving; ++i) {
    const double expect = p.mass[i] * granrt::transverse_forcing_acceleration(A, p.z[i], H);
    worst = std::max(worst, std::fabs(q.fx[i] - p.fx[i] - expect));
    EXPECT_EQ(q.fy[i], p.fy[i]);
    EXPECT_EQ(q.fz[i], p.fz[i]);
    EXPECT_EQ(q.tx[i], p.tx[i]);
  }
  EXPECT_LT(worst, 1e-15);
  // The profile: zero at the base, A at and above z = H, monotone in between.
  EXPECT_EQ(granrt::transverse_forcing_acceleration(A, 0.0, H), 0.0);
  EXPECT_DOUBLE_EQ(granrt::transverse_forcing_acceleration(A, H, H), A);
  EXPECT_DOUBLE_EQ(granrt::transverse_forcing_acceleration(A, 2 * H, H), A);
  EXPECT_NEAR(granrt::transverse_forcing_acceleration(A, 0.5 * H, H), A * std::sqrt(0.5), 1e-15);
}

TEST(TransverseForcing, MomentumGrowsAtTheRateOfTheBodyForce) {
  const double A = 0.5, H = 4 * test::kD;
  Engine e = dense_gas(A, H);
  auto momentum_x = [](const Particles& p) {
    double s = 0;
    for (std::size_t i = 0; i < p.n_moving; ++i) s += p.mass[i] * p.vx[i];
    return s;
  };
  const double dt = e.parameters().dt;
  double expected = momentum_x(e.particles());
  for (int s = 0; s < 200; ++s) {
    // Velocity Verlet: the x-impulse of a step is dt (F(t) + F(t + dt)) / 2; contacts cancel in pairs.
    const Particles& p = e.particles();
    double f0 = 0;
    for (std::size_t i = 0; i < p.n_moving; ++i) f0 += p.mass[i] * granrt::transverse_forcing_acceleration(A, p.z[i], H);
    e.step();
    double f1 = 0;
    for (std::size_t i = 0; i < p.n_moving; ++i) f1 += p.mass[i] * granrt::transverse_forcing_acceleration(A, p.z[i], H);
    expected += 0.5 * dt * (f0 + f1);
  }
  const double got = momentum_x(e.particles());
  std::printf("[forcing] x-momentum after 200 steps %.12e, expected %.12e (rel diff %.2e)\n", got, expected,
              std::fabs(got - expected) / std::fabs(expected));
  EXPECT_NEAR(got, expected, 1e-10 * std::fabs(expected) + 1e-18);
}
