// The plane-shear cell (dem.cell = "shear", dem/shear_lid.hpp): a layer of grains without
// gravity between the fixed rough base and a rough lid that moves along y at U and floats
// under the imposed pressure P.
//
// Set-up: one species (small grains, diameters in [0.85, 1.15] d: disordered), W = L = 6 d,
// H = 8 d (~320 grains), full preparation (base, placement, settling under gravity, lid placed,
// gravity off), P = 100 Pa, target I = 0.1. Softened contacts (test only): t_c = 1e-3 s, so the
// stiffness number k_n / (P d) = 1.2e3 (rigid-grain limit above ~1e3, da Cruz et al. 2005:
// overlaps ~0.1 % d here); a shear strain of 10 is 1.1e5 steps.
//
// Physics checked (momentum balance of a layer without body force, time averages over the
// steady window, strain 4-10):
//  1. the mean normal stress on the lid equals P (the lid's momentum balance and the sign of
//     the summed grain-lid forces) to 1 %; the layer-averaged sigma_zz of the core,
//     computed independently from the contact moments of the grains, equals P: the core mean
//     within 3 %, each layer within 8 % (the layer means scatter by ~3 % over this window:
//     98.0, 99.5, 102.8, 94.9, 96.2 Pa when the test was written);
//  2. the shear stress tau = -sigma_yz is uniform across the core (each layer within 12 % of
//     the core mean): no body force, so d tau / dz = 0;
//  3. the velocity is a simple shear: the lid moves at exactly U, v_y(z) increases
//     monotonically through the layer and is linear over the core (R^2 >= 0.97);
//  4. an exact restart: a run to step 2N equals a run to N, its state through a checkpoint file,
//     restore() into a new engine and N more steps, bit for bit (particles, lid);
//  5. the result does not depend on the thread count (1 vs 2 threads, bit for bit).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numeric>
#include <vector>

#include "../common/test_support.hpp"
#include "dem_test_support.hpp"
#include "granrt/dem/engine_checkpoint.hpp"
#include "granrt/dem/layer_statistics.hpp"
#include "granrt/h5_file.hpp"

using namespace granrt::dem;
using namespace granrt::dem::test;

namespace {

constexpr double kP = 100.0, kI = 0.1;

DemParameters shear_parameters(int threads = 1) {
  granrt::Case c;
  c.set("geometry.W", 6.0);
  c.set("geometry.L", 6.0);
  c.set("geometry.H", 8.0);
  c.set("material.size_ratio", 1.0);
  c.set("material.density_ratio", 1.0);
  c.set("material.polydispersity", 0.15);
  c.set("dem.contact_time", 1e-3);
  c.set("dem.cell", std::string("shear"));
  c.set("dem.shear_pressure", kP);
  c.set("dem.shear_inertial_number", kI);
  c.set("dem.threads", static_cast<long long>(threads));
  c.set("initial.seed", 3LL);
  DemParameters p = DemParameters::from_case(c);
  p.min_particles_per_thread = 1;  // let 2 threads split 320 grains (test 5)
  // The soft contacts overlap by up to ~5 % d in the settling impacts (as in the Bagnold test);
  // the guard is raised for them, the sheared layer itself stays near 0.1 % d.
  p.max_overlap = 0.15 * p.species[kSmall].diameter;
  return p;
}

// Target shear rate and the steps for a strain increment.
double target_shear_rate(const DemParameters& p) { return p.shear_wall_speed() / p.H; }
long long steps_for_strain(const DemParameters& p, double strain) {
  return static_cast<long long>(std::llround(strain / target_shear_rate(p) / p.dt));
}

struct Averages {
  std::vector<double> z, vy, szz, tau;
  double lid_pressure = 0;  // mean over the window
  double lid_height = 0;
};

// Steady window: strain 4 -> 10 in 240 samples (the instantaneous stress fluctuates by ~30 %
// with the layer's dilatancy: a few samples are not a time average); layer means from LayerStatistics (the
// calibration's own measurement path).
Averages run_and_average(Engine& e) {
  const DemParameters& p = e.parameters();
  e.step(steps_for_strain(p, 4.0));
  const int n_layers = static_cast<int>(std::lround(1.25 * p.H / p.species[kSmall].diameter));
  LayerStatistics L(p, 1.25 * p.H, n_layers);
  const int samples = 240;
  const long long every = steps_for_strain(p, 6.0) / samples;
  const double J0 = e.lid().impulse_z, t0 = e.time();
  Averages a;
  a.z.assign(n_layers, 0);
  for (int k = 0; k < n_layers; ++k) a.z[k] = (k + 0.5) * 1.25 * p.H / n_layers;
  a.vy = a.szz = a.tau = std::vector<double>(n_layers, 0.0);
  for (int s = 0; s < samples; ++s) {
    e.step(every);
    L.record(e.time(), e, e.contact_moments());
    const auto vy = L.row("all", "vy", L.rows() - 1), szz = L.row("all", "szz", L.rows() - 1),
               tau = L.row("all", "tau", L.rows() - 1);
    for (int k = 0; k < n_layers; ++k) {
      a.vy[k] += vy[k] / samples;
      a.szz[k] += szz[k] / samples;
      a.tau[k] += tau[k] / samples;
    }
    a.lid_height += e.lid().height(e.particles()) / samples;
  }
  a.lid_pressure = (e.lid().impulse_z - J0) / ((e.time() - t0) * e.lid().area);
  return a;
}

}  // namespace

TEST(ShearCell, ImposedPressureUniformStressAndLinearProfile) {
  Engine e(shear_parameters());
  e.prepare();
  ASSERT_TRUE(e.lid().active());
  EXPECT_EQ(e.gravity()[0], 0.0);
  EXPECT_EQ(e.gravity()[1], 0.0);
  EXPECT_EQ(e.gravity()[2], 0.0);
  const Averages a = run_and_average(e);
  const DemParameters& p = e.parameters();
  const double d = p.species[kSmall].diameter;
  // Core: 2 d above the base plane to 2 d below the lid plane.
  std::vector<int> core;
  for (std::size_t k = 0; k < a.z.size(); ++k)
    if (a.z[k] >= 2 * d && a.z[k] <= a.lid_height - 2 * d) core.push_back(static_cast<int>(k));
  ASSERT_GE(core.size(), 3u) << "lid at " << a.lid_height / d << " d";

  // 1. Normal stress.
  std::printf("[shear] lid at %.3f d, lid pressure %.2f Pa (P = %.0f Pa), U = %.4f m/s\n", a.lid_height / d,
              a.lid_pressure, kP, p.shear_wall_speed());
  EXPECT_NEAR(a.lid_pressure, kP, 0.01 * kP);
  double szz_mean = 0, tau_mean = 0;
  for (int k : core) {
    szz_mean += a.szz[k] / core.size();
    tau_mean += a.tau[k] / core.size();
  }
  for (int k : core) {
    std::printf("[shear] z = %.2f d: v_y = %.4f m/s, sigma_zz = %.1f Pa, tau = %.2f Pa\n", a.z[k] / d, a.vy[k],
                a.szz[k], a.tau[k]);
    EXPECT_NEAR(a.szz[k], kP, 0.08 * kP) << "layer at z = " << a.z[k] / d << " d";
    // 2. Uniform shear stress.
    EXPECT_NEAR(a.tau[k], tau_mean, 0.12 * tau_mean) << "layer at z = " << a.z[k] / d << " d";
  }
  EXPECT_NEAR(szz_mean, kP, 0.03 * kP);
  EXPECT_GT(tau_mean, 0.2 * kP);  // a sheared dense layer: mu = tau / p ~ 0.3-0.6
  EXPECT_LT(tau_mean, 0.8 * kP);

  // 3. Simple shear: lid speed, monotone profile, linear core.
  for (std::size_t i = e.lid().begin; i < e.lid().end; ++i) ASSERT_EQ(e.particles().vy[i], p.shear_wall_speed());
  for (std::size_t k = 1; k < a.z.size() && a.z[k] < a.lid_height - d; ++k)
    EXPECT_GT(a.vy[k], a.vy[k - 1]) << "v_y not increasing at z = " << a.z[k] / d << " d";
  double zm = 0, vm = 0;
  for (int k : core) {
    zm += a.z[k] / core.size();
    vm += a.vy[k] / core.size();
  }
  double szv = 0, szz2 = 0, svv = 0;
  for (int k : core) {
    szv += (a.z[k] - zm) * (a.vy[k] - vm);
    szz2 += (a.z[k] - zm) * (a.z[k] - zm);
    svv += (a.vy[k] - vm) * (a.vy[k] - vm);
  }
  const double slope = szv / szz2, r2 = szv * szv / (szz2 * svv);
  const double I = slope * d / std::sqrt(szz_mean / p.species[kSmall].density);
  std::printf("[shear] core: gammadot = %.3f 1/s (target %.3f), R^2 = %.4f, I = %.4f (target %.2f), mu = %.3f\n",
              slope, target_shear_rate(p), r2, I, kI, tau_mean / szz_mean);
  EXPECT_GE(r2, 0.97);
  EXPECT_GT(slope, 0.0);
}

TEST(ShearCell, RestartAndThreadCountAreBitIdentical) {
  const DemParameters p1 = shear_parameters(1);
  const long long n = 3000;
  Engine a(p1);
  a.prepare();
  a.step(steps_for_strain(p1, 0.5));  // the lid has landed: contacts with it exist
  const EngineState start = a.state();
  a.step(2 * n);

  // 4. Restart through state()/restore() halfway, the state going through a checkpoint file.
  Engine b(p1);
  b.restore(start);
  b.step(n);
  testsupport::TempDir tmp;
  const std::string ck = tmp / "ckpt.h5";
  {
    granrt::H5File f(ck, granrt::H5File::Mode::Create);
    write_engine_state(f, b.state());
    f.close();
  }
  const EngineState mid = read_engine_state(granrt::H5File(ck, granrt::H5File::Mode::Read));
  ASSERT_TRUE(mid.lid.active());
  EXPECT_EQ(mid.lid.begin, b.lid().begin);
  EXPECT_EQ(mid.lid.end, b.lid().end);
  Engine c(p1);
  c.restore(mid);
  c.step(n);
  // 5. Two threads from the same start.
  Engine t2(shear_parameters(2));
  t2.restore(start);
  t2.step(2 * n);

  for (const Engine* o : {&c, &t2}) {
    const Particles &P = a.particles(), &Q = o->particles();
    ASSERT_EQ(P.size(), Q.size());
    std::size_t differ = 0;
    for (std::size_t i = 0; i < P.size(); ++i)
      differ += !(P.x[i] == Q.x[i] && P.y[i] == Q.y[i] && P.z[i] == Q.z[i] && P.vx[i] == Q.vx[i] &&
                  P.vy[i] == Q.vy[i] && P.vz[i] == Q.vz[i] && P.wx[i] == Q.wx[i] && P.fz[i] == Q.fz[i]);
    EXPECT_EQ(differ, 0u);
    EXPECT_EQ(a.lid().w, o->lid().w);
    EXPECT_EQ(a.lid().force_z, o->lid().force_z);
    EXPECT_EQ(a.lid().impulse_z, o->lid().impulse_z);
    EXPECT_EQ(a.lid().height(a.particles()), o->lid().height(o->particles()));
  }
  EXPECT_GT(a.lid().force_z, 0.0);
}
