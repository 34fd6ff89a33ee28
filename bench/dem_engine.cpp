// DEM engine benchmark (prints figures; never part of ctest). Driven by bench/dem.sh.
//
// The DEM performance case (docs/performance-dem.md, Benchmark): homogeneous, H = 20 d,
// W = 40 d, L = 10 d, R_d = 2, R_rho = 1.5, theta = 23 deg, paper contacts
// (t_c = 1e-4 s, dt = t_c/50). The bed is
// prepared with the paper contacts and a loose settling threshold (1e-6 J per grain),
// tilted, and spun up (default 10^4 steps = 0.02 s, the flow has started); that state is
// exported for LAMMPS (--export DIR, no dumps: a pure timing deck) and then timed in
// granrt on 1 and 2 threads, --repeats runs of --steps steps each, every run restored
// from the same spun-up state. Figure: flowing-particle-steps per second (moving
// particles x steps / wall time of Engine::step), median over the repeats, with the
// engine's force / neighbour / integration wall-time breakdown of the median run.
// cpu = process CPU time of the run (all threads), a load-independent cross-check of wall.
// Output (no snapshots are written: "output" = 0 for granrt).
//
//   bench_dem_engine [--steps N] [--repeats R] [--spinup S] [--export DIR] [--lammps-steps M]
//                    [--skin-d S] [--neighbor bin|multi] [--granrt-skin-d S] [--from-data FILE]
//                    [--threads 1|2|1,2] [--contact-normal hooke|hertz]
// --from-data starts from a data file written by an earlier --export (no preparation, no
// spin-up; springs start at zero), for quick timing experiments.
// --granrt-skin-d sets granrt's Verlet skin (default: the case default dem.skin).
// --threads: the thread counts timed (default 1,2).
// --contact-normal: the normal contact law (dem.contact.normal; default hooke, the paper's).
// --probe: only print the core-to-core round trip (below) and exit.
// Machine-readable lines start with "granrt threads=", "export moving=" and "core_to_core".
//
// core_to_core_round_trip_us: two OpenMP threads hand a flag back and forth through one
// cache line; the mean time of a round trip. On this 2-vCPU VM it was 0.1 us at some
// times and 0.4-1 us at others (where the host runs the two vCPUs), and the 2-thread
// rate of granrt (and, less, of LAMMPS np 2) follows it: the threads share the cache
// lines of the particles near their range boundary every step.
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <string>
#include <vector>

#ifdef _OPENMP
#include <omp.h>
#endif

#include "granrt/case.hpp"
#include "granrt/dem/engine.hpp"
#include "granrt/dem/lammps_data.hpp"
#include "granrt/dem/lammps_export.hpp"
#include "granrt/dem/preparation.hpp"

using namespace granrt::dem;

namespace {
// FNV-1a over the bits of the moving particles' positions, velocities, spins and forces:
// equal checksums = bit-identical states (for A/B runs of optimisations).
std::uint64_t state_checksum(const Particles& p) {
  std::uint64_t h = 1469598103934665603ull;
  for (const std::vector<double>* v : {&p.x, &p.y, &p.z, &p.vx, &p.vy, &p.vz, &p.wx, &p.wy, &p.wz, &p.fx, &p.fy, &p.fz,
                                       &p.tx, &p.ty, &p.tz})
    for (std::size_t i = 0; i < p.n_moving; ++i) {
      std::uint64_t b;
      std::memcpy(&b, &(*v)[i], sizeof b);
      h = (h ^ b) * 1099511628211ull;
    }
  return h;
}
double seconds(std::chrono::steady_clock::time_point a) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - a).count();
}

// Mean round trip (us) of a flag passed between two threads (see the header); negative
// when it cannot be measured: no second thread, or the threads share one core (a loaded
// machine), detected as the 20000 trips taking more than 0.5 s.
double core_to_core_round_trip_us() {
#ifdef _OPENMP
  constexpr int kTrips = 20000;
  alignas(64) std::atomic<int> flag{0};
  alignas(64) std::atomic<bool> give_up{false};
  double us = -1;
#pragma omp parallel num_threads(2)
  {
    const int t = omp_get_thread_num();
    if (omp_get_num_threads() == 2) {
#pragma omp barrier
      const auto a = std::chrono::steady_clock::now();
      for (int s = 0; s < kTrips && !give_up.load(std::memory_order_relaxed); ++s) {
        const int want = 2 * s + t;
        for (long spin = 0; flag.load(std::memory_order_acquire) != want; ++spin)
          if ((spin & 4095) == 4095 && (give_up.load(std::memory_order_relaxed) || seconds(a) > 0.5)) {
            give_up.store(true, std::memory_order_relaxed);
            break;
          }
        if (give_up.load(std::memory_order_relaxed)) break;
        flag.store(want + 1, std::memory_order_release);
      }
      if (t == 0 && !give_up.load()) us = 1e6 * seconds(a) / kTrips;
    }
  }
  return us;
#else
  return -1;
#endif
}

void print_probe(const char* when) {
  const double us = core_to_core_round_trip_us();
  if (us > 0) std::printf("core_to_core_round_trip_us=%.3f%s\n", us, when);
  else std::printf("core-to-core round trip: not measurable (one thread, or both on one core)\n");
}
}  // namespace

int main(int argc, char** argv) {
  long long steps = 5000, spinup = 10000, lammps_steps = 2000;
  int repeats = 3;
  std::string export_dir, neighbor = kLammpsNeighborStyle, from_data, contact_normal = "hooke";
  double granrt_skin_d = 0;
  std::vector<int> thread_counts = {1, 2};
  double skin_d = kLammpsSkinOverD;
  for (int a = 1; a < argc; ++a) {
    auto val = [&]() -> const char* {
      if (a + 1 >= argc) {
        std::fprintf(stderr, "bench_dem_engine: %s needs a value\n", argv[a]);
        std::exit(2);
      }
      return argv[++a];
    };
    if (!std::strcmp(argv[a], "--steps")) steps = std::atoll(val());
    else if (!std::strcmp(argv[a], "--repeats")) repeats = std::atoi(val());
    else if (!std::strcmp(argv[a], "--spinup")) spinup = std::atoll(val());
    else if (!std::strcmp(argv[a], "--export")) export_dir = val();
    else if (!std::strcmp(argv[a], "--lammps-steps")) lammps_steps = std::atoll(val());
    else if (!std::strcmp(argv[a], "--skin-d")) skin_d = std::atof(val());
    else if (!std::strcmp(argv[a], "--neighbor")) neighbor = val();
    else if (!std::strcmp(argv[a], "--granrt-skin-d")) granrt_skin_d = std::atof(val());
    else if (!std::strcmp(argv[a], "--from-data")) from_data = val();
    else if (!std::strcmp(argv[a], "--contact-normal")) contact_normal = val();
    else if (!std::strcmp(argv[a], "--probe")) {
      print_probe("");
      return 0;
    }
    else if (!std::strcmp(argv[a], "--threads")) {
      const std::string v = val();
      thread_counts.clear();
      for (char ch : v)
        if (ch >= '1' && ch <= '9') thread_counts.push_back(ch - '0');
    }
    else {
      std::fprintf(stderr, "bench_dem_engine: unknown argument %s\n", argv[a]);
      return 2;
    }
  }
  granrt::Case c;
  c.name = "bench_dem_homogeneous_H20_W40_L10";
  c.set("geometry.H", 20.0);
  c.set("geometry.W", 40.0);
  c.set("geometry.L", 10.0);
  c.set("geometry.theta_deg", 23.0);
  c.set("dem.threads", 2LL);
  c.set("dem.placement_fraction", 0.45);
  c.set("dem.settle_ke_threshold", 1e-6);
  if (granrt_skin_d > 0) c.set("dem.skin", granrt_skin_d);
  c.set("dem.contact.normal", contact_normal);
  const DemParameters paper = DemParameters::from_case(c);
  std::printf("granrt skin %.3g d, sort interval %lld steps\n", paper.skin / paper.species[kSmall].diameter,
              paper.sort_interval);
  auto t0 = std::chrono::steady_clock::now();
  Engine prep(paper);
  if (from_data.empty()) {
    prep.prepare();
    std::printf("prepared %zu moving + %zu base particles in %.1f s (%lld settling steps), checksum=%016llx\n",
                prep.n_moving(), prep.n_base(), seconds(t0), prep.counters().prep_steps,
                static_cast<unsigned long long>(state_checksum(prep.particles())));
    t0 = std::chrono::steady_clock::now();
    prep.step(spinup);
    std::printf("spin-up: %lld steps (%.3f s of flow) in %.1f s, mean v_y %.4f m/s, checksum=%016llx\n", spinup,
                prep.time(), seconds(t0), prep.mean_downslope_velocity(),
                static_cast<unsigned long long>(state_checksum(prep.particles())));
  } else {
    load_lammps_data(prep, read_lammps_data(from_data));
    prep.set_gravity(slope_gravity(paper.gravity, paper.theta));
    prep.step(1);
    std::printf("loaded %zu moving + %zu base particles from %s\n", prep.n_moving(), prep.n_base(), from_data.c_str());
  }
  const EngineState s = prep.state();

  if (!export_dir.empty()) {
    LammpsDeckOptions o;
    o.t_end = static_cast<double>(lammps_steps) * paper.dt;
    o.output_interval = o.t_end;
    o.dumps = false;
    o.skin = skin_d * paper.species[kSmall].diameter;
    o.neighbor_style = neighbor;
    o.thermo_interval = std::max(1LL, lammps_steps / 4);
    write_lammps_deck(prep, c, export_dir, o);
    std::printf("export moving=%zu base=%zu steps=%lld dir=%s skin_d=%g neighbor=%s\n", prep.n_moving(), prep.n_base(),
                lammps_steps, export_dir.c_str(), skin_d, neighbor.c_str());
  }

  std::printf("force kernel: %s\n", ContactForces::vector_kernel() ? "avx512" : "scalar");
  if (repeats > 0) print_probe(" (before the timed runs)");
  for (int threads : thread_counts) {
    if (repeats <= 0) break;  // --repeats 0: prepare and export only
    DemParameters p = paper;
    p.threads = threads;
    struct Run {
      double rate, wall;
      StepCounters k;
      double vy, cpu;
      std::uint64_t sum;
    };
    std::vector<Run> runs;
    for (int r = 0; r < repeats; ++r) {
      Engine e(p);
      e.restore(s);
      const StepCounters k0 = e.counters();
      const std::clock_t c0 = std::clock();
      const auto a = std::chrono::steady_clock::now();
      e.step(steps);
      const double wall = seconds(a);
      const double cpu = static_cast<double>(std::clock() - c0) / CLOCKS_PER_SEC;
      StepCounters k = e.counters();
      k.wall_force_s -= k0.wall_force_s;
      k.wall_neighbor_s -= k0.wall_neighbor_s;
      k.wall_integrate_s -= k0.wall_integrate_s;
      k.list_builds -= k0.list_builds;
      runs.push_back({static_cast<double>(steps) * static_cast<double>(e.n_moving()) / wall, wall, k,
                      e.mean_downslope_velocity(), cpu, state_checksum(e.particles())});
    }
    std::vector<Run> sorted = runs;
    std::sort(sorted.begin(), sorted.end(), [](const Run& u, const Run& v) { return u.rate < v.rate; });
    const Run& m = sorted[sorted.size() / 2];
    std::printf("granrt threads=%d median_rate=%.4e runs=", threads, m.rate);
    for (std::size_t r = 0; r < runs.size(); ++r) std::printf("%s%.4e", r ? "," : "", runs[r].rate);
    const double other = m.wall - m.k.wall_force_s - m.k.wall_neighbor_s - m.k.wall_integrate_s;
    std::printf(" steps=%lld moving=%zu wall=%.3f cpu=%.3f force=%.3f neighbor=%.3f integrate=%.3f other=%.3f output=0"
                " builds=%lld pairs=%zu contacts=%lld vy=%.4f checksum=%016llx\n",
                steps, prep.n_moving(), m.wall, m.cpu, m.k.wall_force_s, m.k.wall_neighbor_s, m.k.wall_integrate_s, other,
                static_cast<long long>(m.k.list_builds), m.k.listed_pairs, static_cast<long long>(m.k.contacts), m.vy,
                static_cast<unsigned long long>(m.sum));
  }
  if (repeats > 0) print_probe(" (after the timed runs)");
  return 0;
}
