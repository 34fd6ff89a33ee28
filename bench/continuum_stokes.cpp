// Stokes solve cost per unknown under refinement (prints figures; never part of ctest).
// The transverse-flow problem of the demo case in non-dimensional form: box W = 10, H = 1 (W/H of the
// self-induced case), no slip at the base, free slip at the top, viscosity with a smooth x-z variation
// of contrast ~e^2 (the mu(I) secant viscosity of the base flow varies by about that much over depth),
// buoyancy of a perturbed two-layer density field. Each grid is solved `repeat` times from scratch
// (no warm start, no preconditioner reuse: the set-up is part of the cost) and the median is printed.
// Usage: bench_continuum_stokes [iterative|direct] [repeat] [nx nz]...   (default: iterative 5 64 32 512 256)
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <numbers>
#include <string>
#include <vector>

#include "granrt/continuum/stokes/petsc_session.hpp"
#include "granrt/continuum/stokes/stokes_solver.hpp"

using namespace granrt::continuum;

int main(int argc, char** argv) {
  const std::string type = argc > 1 ? argv[1] : "iterative";
  const int repeat = argc > 2 ? std::atoi(argv[2]) : 5;
  std::vector<std::pair<int, int>> grids;
  for (int a = 3; a + 1 < argc; a += 2) grids.emplace_back(std::atoi(argv[a]), std::atoi(argv[a + 1]));
  if (grids.empty()) grids = {{64, 32}, {512, 256}};
  PetscSession::ensure_initialized();
  const double pi = std::numbers::pi;
  std::printf("%-10s %10s %6s %12s %10s %16s\n", "grid", "unknowns", "its", "median_s", "min_s", "s_per_unknown");
  for (auto [nx, nz] : grids) {
    const StaggeredGrid g{nx, nz, 10.0, 1.0};
    std::vector<double> eta(g.cells()), f(g.cells());
    for (int j = 0; j < nz; ++j)
      for (int i = 0; i < nx; ++i) {
        const double x = (i + 0.5) * g.dx(), z = (j + 0.5) * g.dz();
        eta[g.cell(i, j)] = std::exp(2.0 * (1.0 - z) + 0.2 * std::sin(2 * pi * x / 10.0 * 3));
        const double zi = 0.5 + 0.05 * std::cos(2 * pi * x / 10.0 * 6);
        f[g.cell(i, j)] = z > zi ? -0.5 : 0.5;
      }
    StokesSolverOptions o;
    o.type = type == "direct" ? StokesSolverType::direct : StokesSolverType::iterative;
    o.warm_start = false;
    o.reuse_preconditioner_max_change = 0.0;
    StokesSolver s(g, o);
    std::vector<double> t;
    int its = 0;
    for (int r = 0; r < repeat; ++r) {
      const auto t0 = std::chrono::steady_clock::now();
      (void)s.solve(eta, f);
      t.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
      its = s.last_report().iterations;
    }
    std::sort(t.begin(), t.end());
    const double med = t[t.size() / 2];
    const double n = 3.0 * nx * nz;
    std::printf("%4dx%-5d %10.0f %6d %12.4e %10.4e %16.4e\n", nx, nz, n, its, med, t.front(), med / n);
  }
  return 0;
}
