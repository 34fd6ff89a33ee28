// Ensemble agreement of granrt and LAMMPS at soft contacts and coarse steps: a small chute
// (H = 10 d, W = L = 8 d, R_d = 2, R_rho = 1.5, theta = 27 deg, homogeneous start), contact
// time t_c = 3e-4 s, at dt = t_c/20 and dt = t_c/50. For each seed granrt places the grains
// (base, random placement at rest), exports that state as export_lammps does (the deck settles
// it as granrt's preparation does, then tilts gravity: lammps_export.hpp), and then prepares and
// runs the same engine exactly as `granrt dem` does; `lmp` runs the deck.
//
// The flow is chaotic: the two engines differ by round-off, so one seed's two runs are two
// realisations of the same random process once the chaos has spread the difference (during
// the settling already). What must agree is the ensemble: for
// Q = mean downslope speed and SI rise SI(t) - SI(0) (diag::analyze_frame, the same code for
// both engines; the rise, because SI(0) varies between seeds more than the rise does), each
// run's time average over the window (kWindowStart, kTEnd], the seed means of the two engines
// must agree within their standard errors:
//   |<Q>_granrt - <Q>_lammps| <= k sqrt(se_granrt^2 + se_lammps^2),  se = sd / sqrt(n),
// with n = kSeeds per engine and k = 4.0. For two samples of 4 (Welch: ~6 degrees of freedom)
// |t| > 4.0 has probability 0.7% if both engines sample the same distribution, so the four
// comparisons (2 quantities x 2 steps) fail by chance with probability ~3%; the per-seed values
// are printed, so a failure can be judged. What the test can resolve (measured, 12 seeds of this
// case): the seed-to-seed spread of the window-mean speed is ~25 % and of the SI rise ~15 %, so
// with 4 seeds it fails a systematic speed difference of ~70 % and an SI-rise difference of
// ~40 %: it catches a broken model, not a 10 % effect (docs/dem-stiffness.md).
// GRANRT_LAMMPS_ENSEMBLE_EXPORT=settled exports the settled, tilted bed instead (the springs
// dropped, the export before it repeated the settling), to reproduce the measurement there.
// Measured before the export repeated the settling (the settled, tilted bed exported, so LAMMPS
// started with every tangential spring at zero while granrt kept its settled springs): see
// docs/dem-stiffness.md; a model difference that grows with dt (a tangential-spring or
// integrator mismatch) would show at dt = t_c/20 first.
//
// Skipped (with a message) when `lmp` is not on PATH. CPU: ~110 s on one core (measured)
// (4 seeds x 2 steps x 2 engines, each run 1.2 s of flow).
#include <gtest/gtest.h>

#include "dem_test_support.hpp"
#include "granrt/dem/dem_run.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <sstream>
#include <string>
#include <unistd.h>
#include <vector>

#include "granrt/case.hpp"
#include "granrt/dem/engine.hpp"
#include "granrt/dem/lammps_export.hpp"
#include "granrt/dem/lammps_import.hpp"
#include "granrt/diagnostics/particle_frame.hpp"

namespace fs = std::filesystem;
using namespace granrt::dem;
using granrt::dem::test::Observables;
using granrt::dem::test::observe;
using granrt::dem::test::on_path;

namespace {

constexpr int kSeeds = 4;
constexpr double kTEnd = 1.2;        // s of flow after the tilt
constexpr double kInterval = 0.05;   // s between compared outputs
constexpr double kWindowStart = 0.6; // s: the window (kWindowStart, kTEnd] is averaged
constexpr double kK = 4.0;           // standard errors allowed (header)

granrt::Case soft_case(double dt_over_tc, long long seed) {
  granrt::Case c;
  c.set("geometry.H", 10.0);
  c.set("geometry.W", 8.0);
  c.set("geometry.L", 8.0);
  c.set("geometry.theta_deg", 27.0);
  c.set("dem.contact_time", 3e-4);
  c.set("dem.dt_over_contact_time", dt_over_tc);
  c.set("dem.threads", 1LL);
  c.set("run.t_end", kTEnd);
  c.set("run.output_interval", kInterval);
  c.set("initial.seed", seed);
  c.name = "lammps_ensemble";
  return c;
}

granrt::diag::ParticleFrame frame_of(const Engine& e) { return particle_frame(e, e.time()); }

struct Run {
  std::vector<Observables> g, l;  // one per output, t = 0, kInterval, ..., kTEnd
};

// One seed: place, export (the deck settles and tilts), run LAMMPS on the deck; prepare and run
// granrt.
Run run_seed(double dt_over_tc, long long seed, const std::string& dir) {
  const granrt::Case c = soft_case(dt_over_tc, seed);
  const char* mode = std::getenv("GRANRT_LAMMPS_ENSEMBLE_EXPORT");
  const bool export_settled = mode != nullptr && std::string(mode) == "settled";
  Engine e(c);
  fs::remove_all(dir);
  fs::create_directories(dir);
  LammpsDeckOptions o = lammps_deck_options(c);
  if (export_settled) {
    e.prepare();
    write_lammps_deck(e, c, dir, o);
  } else {
    e.place();
    o.settle = true;
    write_lammps_deck(e, c, dir, o);
    e.prepare();
  }
  const std::string cmd = "cd '" + dir + "' && lmp -in in.granrt -log log.lammps -screen none > /dev/null";
  const int status = std::system(cmd.c_str());
  EXPECT_EQ(status, 0) << "lmp failed in " << dir;

  Run r;
  const DemParameters& p = e.parameters();
  // The outputs of `granrt dem` and of the deck: steps round(k T / dt).
  const long long outputs = std::llround(kTEnd / kInterval);
  long long done = 0;
  for (long long k = 0; k <= outputs; ++k) {
    const long long target = std::llround(static_cast<double>(k) * kInterval / p.dt);
    if (target > done) e.step(target - done);
    done = target;
    r.g.push_back(observe(frame_of(e), p));
    const std::string dump = (fs::path(dir) / ("dump.granrt." + std::to_string(target))).string();
    if (!fs::exists(dump)) {
      ADD_FAILURE() << "missing " << dump;
      return r;
    }
    auto frames = read_lammps_dump(dump, p.dt);
    EXPECT_EQ(frames.size(), 1u);
    if (frames.empty()) return r;
    frames[0].density_small = p.species[kSmall].density;
    frames[0].density_large = p.species[kLarge].density;
    r.l.push_back(observe(frames[0], p));
  }
  if (std::getenv("GRANRT_KEEP_LAMMPS_ENSEMBLE") == nullptr) fs::remove_all(dir);
  return r;
}

// Window mean of one run's observable.
double window_mean(const std::vector<Observables>& s, double Observables::*q) {
  double sum = 0;
  int n = 0;
  for (std::size_t k = 0; k < s.size(); ++k) {
    const double t = static_cast<double>(k) * kInterval;
    if (t > kWindowStart + 1e-9) {
      sum += s[k].*q;
      ++n;
    }
  }
  return n > 0 ? sum / n : NAN;
}

struct Stat {
  double mean, se;
};
Stat stat_of(const std::vector<double>& x) {
  const double n = static_cast<double>(x.size());
  double m = 0, s2 = 0;
  for (double v : x) m += v;
  m /= n;
  for (double v : x) s2 += (v - m) * (v - m);
  return {m, std::sqrt(s2 / (n - 1) / n)};
}

void check_ensemble(double dt_over_tc) {
  if (!on_path("lmp")) GTEST_SKIP() << "LAMMPS ensemble check skipped: `lmp` is not on PATH (Debian: apt-get install lammps)";
  const std::string base = (fs::temp_directory_path() / ("granrt_lammps_ensemble_" + std::to_string(getpid()))).string();
  std::vector<double> vg, vl, sg, sl;
  std::printf("dt = t_c / %.0f, window (%.2f, %.2f] s\n", 1.0 / dt_over_tc, kWindowStart, kTEnd);
  std::printf("seed   v_granrt   v_lammps  rise_granrt rise_lammps  (window means; rise = SI - SI(0))\n");
  for (int s = 1; s <= kSeeds; ++s) {
    const Run r = run_seed(dt_over_tc, s, base + "_" + std::to_string(s));
    ASSERT_EQ(r.g.size(), r.l.size());
    vg.push_back(window_mean(r.g, &Observables::v));
    vl.push_back(window_mean(r.l, &Observables::v));
    sg.push_back(window_mean(r.g, &Observables::si) - r.g[0].si);
    sl.push_back(window_mean(r.l, &Observables::si) - r.l[0].si);
    std::printf("%4d %10.4f %10.4f %11.4f %10.4f\n", s, vg.back(), vl.back(), sg.back(), sl.back());
    std::printf("      SI(t) granrt:");
    for (std::size_t k = 0; k < r.g.size(); k += 4) std::printf(" %.3f", r.g[k].si);
    std::printf("\n      SI(t) lammps:");
    for (std::size_t k = 0; k < r.l.size(); k += 4) std::printf(" %.3f", r.l[k].si);
    std::printf("\n");
  }
  auto compare = [](const char* what, const std::vector<double>& g, const std::vector<double>& l) {
    const Stat a = stat_of(g), b = stat_of(l);
    const double se = std::sqrt(a.se * a.se + b.se * b.se);
    std::printf("%s: granrt %.4f +- %.4f, lammps %.4f +- %.4f, difference %.4f = %.2f combined standard errors (bound %.1f)\n",
                what, a.mean, a.se, b.mean, b.se, a.mean - b.mean, se > 0 ? (a.mean - b.mean) / se : 0.0, kK);
    EXPECT_LE(std::fabs(a.mean - b.mean), kK * se) << what;
    EXPECT_GT(se, 0) << what << ": no spread between seeds";
  };
  compare("mean downslope speed (m/s)", vg, vl);
  compare("SI rise", sg, sl);
  // The window must hold a flowing layer, or the comparison says nothing about the contact law.
  EXPECT_GT(stat_of(vg).mean, 0.1) << "the layer does not flow at this slope";
}

TEST(LammpsEnsemble, SoftContactsAtDtTcOver20AgreeWithinStandardErrors) { check_ensemble(0.05); }
TEST(LammpsEnsemble, SoftContactsAtDtTcOver50AgreeWithinStandardErrors) { check_ensemble(0.02); }

}  // namespace
