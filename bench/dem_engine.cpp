// DEM engine micro-benchmark (prints figures; never part of ctest).
// The issue-4 performance case: homogeneous, H = 20 d, W = 40 d, L = 10 d, R_d = 2,
// R_rho = 1.5, theta = 23 deg, paper contacts (t_c = 1e-4 s, dt = t_c/50).
// The bed is prepared with the paper contacts and a loose settling threshold (1e-6 J per
// grain), tilted, and run 2000 warm-up steps; the same state is then timed on 1 and 2 threads. Figures: flowing-particle-steps per second for
// 1 and 2 threads on the same state, with the force / neighbour / integration breakdown.
#include <chrono>
#include <cstdio>
#include <cstdlib>

#include "granrt/case.hpp"
#include "granrt/dem/engine.hpp"

using namespace granrt::dem;

int main(int argc, char** argv) {
  const long long steps = argc > 1 ? std::atoll(argv[1]) : 5000;
  granrt::Case c;
  c.set("geometry.H", 20.0);
  c.set("geometry.W", 40.0);
  c.set("geometry.L", 10.0);
  c.set("dem.threads", 2LL);
  c.set("dem.placement_fraction", 0.45);
  c.set("dem.settle_ke_threshold", 1e-6);
  DemParameters paper = DemParameters::from_case(c);
  auto t0 = std::chrono::steady_clock::now();
  Engine prep(paper);
  prep.prepare();
  prep.step(1);
  std::printf("prepared %zu moving + %zu base particles in %.1f s (%lld settling steps)\n",
              prep.n_moving(), prep.n_base(),
              std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), prep.counters().prep_steps);
  EngineState s = prep.state();
  {
    Engine warm(paper);
    warm.restore(s);
    warm.step(2000);
    s = warm.state();
  }
  for (int threads : {1, 2}) {
    DemParameters p = paper;
    p.threads = threads;
    Engine e(p);
    e.restore(s);
    const auto a = std::chrono::steady_clock::now();
    e.step(steps);
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - a).count();
    const StepCounters k = e.counters();
    std::printf("threads=%d: %lld steps of %zu particles in %.2f s -> %.3e particle-steps/s "
                "(force %.2f s, neighbour %.2f s, integrate %.2f s; %lld builds, %zu listed pairs, %lld contacts, v_y %.3f m/s)\n",
                threads, steps, e.n_moving(), wall, static_cast<double>(steps) * e.n_moving() / wall, k.wall_force_s,
                k.wall_neighbor_s, k.wall_integrate_s, static_cast<long long>(k.list_builds), k.listed_pairs,
                static_cast<long long>(k.contacts), e.mean_downslope_velocity());
  }
  return 0;
}
