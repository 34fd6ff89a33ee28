// LAMMPS cross-check (docs/performance-dem.md, Cross-check test): a tiny chute (W = L = 8 d, H = 6 d,
// paper contacts t_c = 1e-4 s, dt = t_c/50, theta = 23 deg) is prepared by granrt,
// exported (lammps_export.hpp), run by `lmp`, and run by granrt's engine from the same
// data file (so both start from bit-identical particles with zero springs).
//
// 1. Round-off agreement, per particle, for the first kTraceSteps steps (LAMMPS dumps
//    every step). The bound is derived from the round-off of the contact separation, not
//    fitted: the engines form r_i - r_j + shift in different orders (LAMMPS shifts the
//    ghost copy, granrt the difference), so the overlap of one contact can differ by a
//    few ulps of the largest coordinate X (eps X with eps = 2^-52), i.e. its force by
//    k_n eps X. With at most 16 contacts per particle and a factor 4 for the other
//    reorderings (force summation order, masses evaluated as 4/3 pi r^3 rho in another
//    order, the periodic wrap at different rebuild steps), one step gives
//      |dF| <= F_tol = 64 k_n,max eps X,  |dT| <= F_tol r_max,  |dx| <= 4 eps X.
//    Without chaotic amplification (a settled bed, 1 ms = 10 contact times) independent
//    per-step round-off adds up linearly: after n steps the bounds are n times larger.
//    Velocities (and r_max times angular velocities):
//      |dv| <= n (dt max(F_tol / m_min, r_max T_tol / I_min) + 4 eps v_max).
//    The measured maxima are printed (typically 1e-2..1e-1 of these bounds).
// 2. Statistical agreement over kStatTime of flow (both engines tilted from rest):
//    LAMMPS differs from granrt by round-off, which chaos amplifies; so LAMMPS must lie
//    within the spread of granrt runs that differ from the reference by round-off only.
//    Two kinds of replica, because round-off enters two ways: (a) the initial positions
//    differ (every moving coordinate moved by one ulp, seeded), a single kick at t = 0;
//    (b) the order of the floating-point operations differs every step (the particles never
//    re-sorted in memory, or another Verlet skin, so each particle's contact forces are
//    summed in another order) - which is how LAMMPS differs from granrt: it sums in its own
//    neighbour-list order from the first step, a few ulps per step that the chaos amplifies
//    from the start. (Measured, 2026-12-12: the two kinds give spreads of the same order; the
//    one-ulp kick dominates the first 0.01 s.)
//    Number of replicas: if LAMMPS is one more round-off realisation (exchangeable with the
//    replicas), the chance that it lies beyond 3x the largest of R replica deviations at one
//    output time is 1.8% for R = 3 (the earlier set: ~20% over the 13 outputs, counting them as
//    independent) and 9e-5 for R = 12 (Monte Carlo with Gaussian deviations): 12 replicas keep
//    a false failure below ~0.2% for the whole test (2 quantities x 13 outputs). With the 3
//    one-ulp replicas alone, a finer particle sort in granrt (another realisation of the same
//    test) put LAMMPS's SI at 3.75x their spread at t = 0.06 s, i.e. 1.25x the bound; with these
//    12 the largest ratio is 1.26 (1.15 with the current sort), against the bound's 3.
//    Criterion, at every output time, for
//    Q = mean downslope velocity and SI (both from diag::analyze_frame, the same code for
//    both engines): |Q_lammps - Q_granrt| <= 3 max_r |Q_r - Q_granrt| + 1e-9 |Q_granrt| + 1e-12,
//    the last terms covering the first outputs, where all differences are still round-off.
// 1b. Item 1 for the other contact sub-models (contact/contact_model.hpp) on the same bed:
//    dem.contact.normal = "hertz" (LAMMPS `hertz ... damping tsuji`, fix freeze on the base) and
//    dem.contact.tangential = "linear_nohistory"; LAMMPS runs only the traced steps (~2 s each). For
//    hertz k_n,max is the largest tangent stiffness 3/2 k_n sqrt(r_eff delta) up to dem.max_overlap.
// 3. export_lammps writes the contract files and refuses a non-empty directory (no lmp needed).
// 1 and 2 are skipped (with a message) when `lmp` is not on PATH. About 30 s on 2 cores (13 granrt runs of the statistical check: ~4 s).
#include <gtest/gtest.h>

#include "dem_test_support.hpp"
#include "granrt/dem/dem_run.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <memory>
#include <random>
#include <sstream>
#include <unistd.h>

#include "granrt/atomic_file.hpp"
#include "granrt/case.hpp"
#include "granrt/dem/engine.hpp"
#include "granrt/dem/lammps_data.hpp"
#include "granrt/dem/lammps_export.hpp"
#include "granrt/dem/lammps_import.hpp"
#include "granrt/dem/preparation.hpp"
#include "granrt/diagnostics/particle_frame.hpp"
#include "granrt/errors.hpp"

namespace fs = std::filesystem;
using namespace granrt::dem;
using granrt::dem::test::Observables;
using granrt::dem::test::observe;
using granrt::dem::test::on_path;

namespace {

constexpr long long kTraceSteps = 500;
constexpr double kStatTime = 0.06;       // s of flow for the statistical comparison
constexpr double kStatInterval = 0.005;  // s between compared outputs
/// Round-off replicas of the reference granrt run (header, item 2).
struct Replica {
  int ulp_seed;             ///< > 0: one ulp up or down in every moving coordinate (seeded)
  long long sort_interval;  ///< >= 0: override dem.sort_interval (0 = never re-sort)
  double skin_d;            ///< > 0: override dem.skin (d_small)
  const char* what;
};
constexpr Replica kReplicas[] = {
    {1, -1, -1, "one ulp, seed 1"}, {2, -1, -1, "one ulp, seed 2"},    {3, -1, -1, "one ulp, seed 3"},
    {4, -1, -1, "one ulp, seed 4"}, {5, -1, -1, "one ulp, seed 5"},    {6, -1, -1, "one ulp, seed 6"},
    {0, 0, -1, "never re-sorted"},  {0, 500, -1, "re-sorted every 500 steps"}, {0, -1, 0.05, "skin 0.05 d"},
    {0, -1, 0.17, "skin 0.17 d"},   {0, -1, 0.4, "skin 0.4 d"},        {0, -1, 0.5, "skin 0.5 d"}};
constexpr int kNumReplicas = sizeof(kReplicas) / sizeof(kReplicas[0]);

granrt::Case tiny_case() {
  granrt::Case c;
  c.set("geometry.W", 8.0);
  c.set("geometry.L", 8.0);
  c.set("geometry.H", 6.0);
  c.set("geometry.theta_deg", 23.0);
  c.set("dem.threads", 1LL);
  c.set("dem.placement_fraction", 0.45);
  c.set("run.t_end", kStatTime);
  c.set("run.output_interval", kStatInterval);
  c.set("initial.seed", 7LL);
  c.name = "lammps_crosscheck";
  return c;
}

struct TraceRow {
  double x[3], v[3], f[3], w[3], t[3];
};
using TraceFrame = std::map<long long, TraceRow>;  // by LAMMPS id

std::map<long long, TraceFrame> read_trace(const std::string& path) {
  std::ifstream in(path);
  std::map<long long, TraceFrame> out;
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("ITEM: TIMESTEP", 0) != 0) continue;
    std::getline(in, line);
    const long long step = std::stoll(line);
    std::getline(in, line);  // NUMBER OF ATOMS
    std::getline(in, line);
    const long long n = std::stoll(line);
    for (int k = 0; k < 5; ++k) std::getline(in, line);  // BOX BOUNDS header, 3 bounds, ATOMS header
    TraceFrame& f = out[step];
    for (long long a = 0; a < n; ++a) {
      std::getline(in, line);
      std::istringstream is(line);
      long long id;
      TraceRow r;
      is >> id >> r.x[0] >> r.x[1] >> r.x[2] >> r.v[0] >> r.v[1] >> r.v[2] >> r.f[0] >> r.f[1] >> r.f[2] >> r.w[0] >>
          r.w[1] >> r.w[2] >> r.t[0] >> r.t[1] >> r.t[2];
      f[id] = r;
    }
  }
  return out;
}

/// Periodic difference (m).
double pdiff(double a, double b, double period) {
  double d = a - b;
  if (period > 0) d -= period * std::nearbyint(d / period);
  return d;
}

granrt::diag::ParticleFrame frame_of(const Engine& e, double t) { return particle_frame(e, t); }

/// granrt engine started from the exported data file (resolved case from the directory);
/// a replica (kReplicas) when given.
std::unique_ptr<Engine> granrt_from_export(const std::string& dir, const Replica* replica = nullptr) {
  const std::string toml = (fs::path(dir) / "case.resolved.toml").string();
  granrt::Case c = granrt::parse_case_text(granrt::read_file(toml), toml);
  if (replica && replica->sort_interval >= 0) c.set("dem.sort_interval", replica->sort_interval);
  if (replica && replica->skin_d > 0) c.set("dem.skin", replica->skin_d);
  auto e = std::make_unique<Engine>(c);
  LammpsData d = read_lammps_data((fs::path(dir) / "data.granrt").string());
  if (replica && replica->ulp_seed > 0) {
    std::mt19937_64 gen(1000 + replica->ulp_seed);
    for (LammpsAtom& a : d.atoms)
      if (a.type != 3)
        for (double& x : a.x) x = std::nextafter(x, (gen() & 1) ? 1e300 : -1e300);
  }
  load_lammps_data(*e, d);
  e->set_gravity(slope_gravity(e->parameters().gravity, e->parameters().theta));
  return e;
}

/// Item 1 of the header on an exported directory `dir` whose deck traced kTraceSteps steps.
void expect_round_off_agreement(const std::string& dir) {
  auto e = granrt_from_export(dir);

  const DemParameters& p = e->parameters();
  const auto trace = read_trace((fs::path(dir) / "dump.trace").string());
  ASSERT_EQ(trace.size(), static_cast<std::size_t>(kTraceSteps + 1)) << "dump.trace should hold steps 0.." << kTraceSteps;

  const double eps = std::ldexp(1.0, -52);
  double X = std::max(p.W, p.L), kn_max = 0, m_min = 1e300, I_min = 1e300, r_max = p.max_radius(), v_max = 0;
  // hertz: k_n,max is the largest tangent stiffness dF_n/d delta = 3/2 k_n sqrt(r_eff delta) up to the
  // overlap at which the run aborts (dem.max_overlap), with r_eff = r_max (the floor's).
  const bool hertz = p.coefficients.model().normal == granrt::dem::contact::NormalModel::kHertz;
  for (int a = 0; a < kNumSpecies; ++a)
    for (int b = 0; b < kNumSpecies; ++b) {
      const double k_n = p.coefficients(a, b).k_n;
      kn_max = std::max(kn_max, hertz ? 1.5 * k_n * std::sqrt(r_max * p.max_overlap) : k_n);
    }
  for (std::size_t i = 0; i < e->n_moving(); ++i) {
    m_min = std::min(m_min, e->particles().mass[i]);
    I_min = std::min(I_min, 1.0 / e->particles().inv_inertia[i]);
    X = std::max(X, e->particles().z[i]);
  }
  const double F_tol = 64.0 * kn_max * eps * X, T_tol = F_tol * r_max, X_tol = 4.0 * eps * X;

  double worst_ratio = 0;
  long long worst_step = -1;
  std::string worst_what;
  for (long long s = 0; s <= kTraceSteps; ++s) {
    e->step(s > 0 ? 1 : 0);  // step(0): forces of the initial state
    const Particles& q = e->particles();
    const TraceFrame& lf = trace.at(s);
    ASSERT_EQ(lf.size(), q.size());
    for (std::size_t i = 0; i < q.n_moving; ++i) v_max = std::max(v_max, std::hypot(q.vx[i], q.vy[i], q.vz[i]));
    const double n = static_cast<double>(std::max(1LL, s));
    const double V_tol = n * (p.dt * std::max(F_tol / m_min, r_max * T_tol / I_min) + 4.0 * eps * std::max(v_max, 1e-3));
    double dxm = 0, dvm = 0, dfm = 0, dtm = 0;
    for (std::size_t i = 0; i < q.n_moving; ++i) {
      const TraceRow& r = lf.at(q.id[i] + 1);
      const double dx = std::max({std::fabs(pdiff(q.x[i], r.x[0], p.W)), std::fabs(pdiff(q.y[i], r.x[1], p.L)),
                                  std::fabs(q.z[i] - r.x[2])});
      const double dv = std::max({std::fabs(q.vx[i] - r.v[0]), std::fabs(q.vy[i] - r.v[1]), std::fabs(q.vz[i] - r.v[2]),
                                  r_max * std::fabs(q.wx[i] - r.w[0]), r_max * std::fabs(q.wy[i] - r.w[1]),
                                  r_max * std::fabs(q.wz[i] - r.w[2])});
      const double df = std::max({std::fabs(q.fx[i] - r.f[0]), std::fabs(q.fy[i] - r.f[1]), std::fabs(q.fz[i] - r.f[2])});
      const double dt = std::max({std::fabs(q.tx[i] - r.t[0]), std::fabs(q.ty[i] - r.t[1]), std::fabs(q.tz[i] - r.t[2])});
      dxm = std::max(dxm, dx);
      dvm = std::max(dvm, dv);
      dfm = std::max(dfm, df);
      dtm = std::max(dtm, dt);
    }
    const double ratios[4] = {dxm / (n * X_tol), dvm / V_tol, dfm / (n * F_tol), dtm / (n * T_tol)};
    const char* names[4] = {"position", "velocity", "force", "torque"};
    for (int k = 0; k < 4; ++k)
      if (ratios[k] > worst_ratio) {
        worst_ratio = ratios[k];
        worst_step = s;
        worst_what = names[k];
      }
    if (s == 0 || s == 1 || s == 10 || s == 100 || s == kTraceSteps)
      std::printf("step %4lld: max |dx| %.2e m, |dv| %.2e m/s, |dF| %.2e N, |dT| %.2e N m "
                  "(tolerances %.2e, %.2e, %.2e, %.2e)\n",
                  s, dxm, dvm, dfm, dtm, n * X_tol, V_tol, n * F_tol, n * T_tol);
    EXPECT_LE(dxm, n * X_tol) << "positions differ at step " << s;
    EXPECT_LE(dvm, V_tol) << "velocities differ at step " << s;
    EXPECT_LE(dfm, n * F_tol) << "forces differ at step " << s;
    EXPECT_LE(dtm, n * T_tol) << "torques differ at step " << s;
  }
  std::printf("largest difference/tolerance %.3g (%s, step %lld)\n", worst_ratio, worst_what.c_str(), worst_step);
}

class LammpsCrosscheck : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    if (!on_path("lmp")) return;
    dir_ = (fs::temp_directory_path() / ("granrt_lammps_crosscheck_" + std::to_string(getpid()))).string();
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    case_ = new granrt::Case(tiny_case());
    Engine e(*case_);
    e.prepare();
    LammpsDeckOptions o = lammps_deck_options(*case_);
    o.trace_steps = kTraceSteps;
    write_lammps_deck(e, *case_, dir_, o);
    // GRANRT_LMP_COMMAND runs the deck another way, e.g. "mpirun -np 2 lmp" (the ranks decompose x, y).
    const char* lmp = std::getenv("GRANRT_LMP_COMMAND");
    const std::string cmd = "cd '" + dir_ + "' && " + (lmp ? lmp : "lmp") + " -in in.granrt -log log.lammps -screen none";
    lmp_status_ = std::system(cmd.c_str());
  }
  static void TearDownTestSuite() {
    if (!dir_.empty() && std::getenv("GRANRT_KEEP_LAMMPS_CROSSCHECK") == nullptr) fs::remove_all(dir_);
    delete case_;
    case_ = nullptr;
  }
  void SetUp() override {
    if (!on_path("lmp"))
      GTEST_SKIP() << "LAMMPS cross-check skipped: `lmp` is not on PATH (Debian: apt-get install lammps)";
    ASSERT_EQ(lmp_status_, 0) << "lmp failed in " << dir_ << " (see log.lammps there)";
  }

  static std::unique_ptr<Engine> engine_from_export(const Replica* replica = nullptr) {
    return granrt_from_export(dir_, replica);
  }

  /// Item 1 for another contact law: the fixture's exported bed (granrt-prepared, hooke) in an
  /// engine of the case changed by `change`, exported again into its own directory, LAMMPS running
  /// only the traced steps.
  static void expect_round_off_agreement_with(const char* what, const std::function<void(granrt::Case&)>& change) {
    const std::string dir = dir_ + "_" + what;
    fs::remove_all(dir);
    fs::create_directories(dir);
    granrt::Case c = *case_;
    change(c);
    Engine e(c);
    load_lammps_data(e, read_lammps_data((fs::path(dir_) / "data.granrt").string()));
    e.set_gravity(slope_gravity(e.parameters().gravity, e.parameters().theta));
    c.set("run.t_end", static_cast<double>(kTraceSteps) * e.parameters().dt);
    c.set("run.output_interval", c.real("run.t_end"));
    LammpsDeckOptions o = lammps_deck_options(c);
    o.trace_steps = kTraceSteps;
    o.dumps = false;
    write_lammps_deck(e, c, dir, o);
    const char* lmp = std::getenv("GRANRT_LMP_COMMAND");
    const std::string cmd = "cd '" + dir + "' && " + (lmp ? lmp : "lmp") + " -in in.granrt -log log.lammps -screen none";
    ASSERT_EQ(std::system(cmd.c_str()), 0) << "lmp failed in " << dir << " (see log.lammps there)";
    expect_round_off_agreement(dir);
    if (std::getenv("GRANRT_KEEP_LAMMPS_CROSSCHECK") == nullptr) fs::remove_all(dir);
  }

  static inline std::string dir_;
  static inline granrt::Case* case_ = nullptr;
  static inline int lmp_status_ = -1;
};

TEST_F(LammpsCrosscheck, PerParticleStateAgreesToRoundOffForTheFirstSteps) { expect_round_off_agreement(dir_); }

// Item 1 for the other contact sub-models (contact/contact_model.hpp): dem.contact.normal = "hertz"
// (LAMMPS `hertz ... damping tsuji`), and dem.contact.tangential = "linear_nohistory" (viscous,
// tangential_damping 0.5).
TEST_F(LammpsCrosscheck, HertzPerParticleStateAgreesToRoundOffForTheFirstSteps) {
  expect_round_off_agreement_with("hertz", [](granrt::Case& c) { c.set("dem.contact.normal", std::string("hertz")); });
}

TEST_F(LammpsCrosscheck, LinearNoHistoryPerParticleStateAgreesToRoundOffForTheFirstSteps) {
  expect_round_off_agreement_with("nohistory", [](granrt::Case& c) {
    c.set("dem.contact.tangential", std::string("linear_nohistory"));
    c.set("dem.tangential_damping", 0.5);
  });
}

TEST_F(LammpsCrosscheck, MeanVelocityAndSegregationIndexAgreeStatistically) {
  const double dt = case_->real("dem.contact_time") * case_->real("dem.dt_over_contact_time");
  const long long every = std::llround(kStatInterval / dt);
  const long long total = std::llround(kStatTime / dt);
  std::vector<std::pair<long long, std::string>> dumps;
  for (const auto& f : fs::directory_iterator(dir_)) {
    const std::string n = f.path().filename().string();
    if (n.rfind("dump.granrt.", 0) == 0) dumps.push_back({std::stoll(n.substr(12)), f.path().string()});
  }
  std::sort(dumps.begin(), dumps.end());
  ASSERT_EQ(dumps.size(), static_cast<std::size_t>(total / every + 1));

  // Reference granrt run and round-off-perturbed replicas, observed at the dump steps.
  std::vector<std::vector<Observables>> runs(kNumReplicas + 1);
  DemParameters par;
  for (int r = 0; r <= kNumReplicas; ++r) {
    auto e = engine_from_export(r > 0 ? &kReplicas[r - 1] : nullptr);
    par = e->parameters();
    for (const auto& d : dumps) {
      e->step(d.first - e->steps());
      runs[r].push_back(observe(frame_of(*e, e->time()), par));
    }
  }
  bool ok = true;
  std::printf("Replicas:");
  for (const Replica& r : kReplicas) std::printf(" [%s]", r.what);
  std::printf("\nspread = max over replicas of |Q_replica - Q_granrt|; in brackets: over the one-ulp replicas only, "
              "over the operation-order replicas only\n");
  std::printf("   t (s)   v_granrt   v_lammps  |dv|/spread (ulp, order)     SI_granrt    SI_lammps  |dSI|/spread (ulp, order)\n");
  for (std::size_t k = 0; k < dumps.size(); ++k) {
    auto frames = read_lammps_dump(dumps[k].second, dt);
    ASSERT_EQ(frames.size(), 1u);
    frames[0].density_small = par.species[kSmall].density;
    frames[0].density_large = par.species[kLarge].density;
    const Observables L = observe(frames[0], par), G = runs[0][k];
    double sv[2] = {0, 0}, ss[2] = {0, 0};  // [0] one-ulp replicas, [1] operation-order replicas
    for (int r = 1; r <= kNumReplicas; ++r) {
      const int kind = kReplicas[r - 1].ulp_seed > 0 ? 0 : 1;
      sv[kind] = std::max(sv[kind], std::fabs(runs[r][k].v - G.v));
      ss[kind] = std::max(ss[kind], std::fabs(runs[r][k].si - G.si));
    }
    const double sv_all = std::max(sv[0], sv[1]), ss_all = std::max(ss[0], ss[1]);
    const double tv = 3.0 * sv_all + 1e-9 * std::fabs(G.v) + 1e-12, ts = 3.0 * ss_all + 1e-9 * std::fabs(G.si) + 1e-12;
    const double dv = std::fabs(L.v - G.v), ds = std::fabs(L.si - G.si);
    auto ratio = [](double a, double b) { return b > 0 ? a / b : 0.0; };
    std::printf("%8.4f %10.6f %10.6f %8.3g (%8.3g %8.3g) %12.6f %12.6f %8.3g (%8.3g %8.3g)\n", dumps[k].first * dt, G.v, L.v,
                ratio(dv, sv_all), ratio(dv, sv[0]), ratio(dv, sv[1]), G.si, L.si, ratio(ds, ss_all), ratio(ds, ss[0]),
                ratio(ds, ss[1]));
    if (dv > tv || ds > ts) ok = false;
    EXPECT_LE(dv, tv) << "mean downslope velocity at t = " << dumps[k].first * dt;
    EXPECT_LE(ds, ts) << "SI at t = " << dumps[k].first * dt;
  }
  EXPECT_TRUE(ok);
}

}  // namespace

namespace {

// export_lammps itself (no LAMMPS needed): it writes the import contract's files, with the
// deck's run length and output steps from the case, and refuses a non-empty directory
// unless forced (bad input, nothing written).
TEST(LammpsExport, WritesTheContractAndRefusesANonEmptyDirectory) {
  const fs::path dir = fs::temp_directory_path() / ("granrt_lammps_export_" + std::to_string(getpid()));
  fs::remove_all(dir);
  granrt::Case c = tiny_case();
  c.set("run.t_end", 0.01);
  c.set("run.output_interval", 0.002);
  export_lammps(c, dir.string(), false);
  for (const char* f : {"in.granrt", "data.granrt", "case.resolved.toml"}) EXPECT_TRUE(fs::exists(dir / f)) << f;
  EXPECT_TRUE(is_lammps_dir(dir.string()));
  const std::string deck = granrt::read_file((dir / "in.granrt").string());
  EXPECT_NE(deck.find("\nrun 5000 "), std::string::npos) << "t_end 0.01 s at dt 2e-6 s";
  // Dumps at granrt's own output steps round(k T / dt) (every 1000 steps here) and the last one.
  EXPECT_NE(deck.find("dump granrt all custom 1 dump.granrt.* id type radius x y z vx vy vz"), std::string::npos);
  EXPECT_NE(deck.find("first yes every v_granrt_next"), std::string::npos);
  EXPECT_NE(deck.find("variable granrt_next equal \"(step < 5000)"), std::string::npos) << deck;
  EXPECT_NE(deck.find("exclude type 3 3"), std::string::npos);
  EXPECT_NE(deck.find("processors * * 1"), std::string::npos);
  const LammpsData d = read_lammps_data((dir / "data.granrt").string());
  int per_type[4] = {0, 0, 0, 0};
  for (const LammpsAtom& a : d.atoms) ++per_type[a.type];
  EXPECT_GT(per_type[1], 0);
  EXPECT_GT(per_type[2], 0);
  EXPECT_GT(per_type[3], 0);
  EXPECT_NE(deck.find(std::to_string(per_type[1] + per_type[2]) + " moving + " + std::to_string(per_type[3]) + " base"),
            std::string::npos);
  EXPECT_THROW(export_lammps(c, dir.string(), false), granrt::InputError);
  fs::remove_all(dir);
}

}  // namespace
