// bench_stability: cost of the linear stability analysis (printed, not a test).
//   1. sigma(k) for 64 wavenumbers on one frozen base state (self-induced H = 20d, R_rho = 1.5,
//      default calibration, frozen at t = t_end/2), n_cheb = 64            target < 0.2 s
//   2. a 31 x 21 linear map (density_ratio 1-2.5 x size_ratio 1.2-3) at the map resolution,
//      points spread over the OpenMP threads                                 target < 60 s on 2 cores
//   3. with --run DIR: the full `granrt stability` analysis of the case into DIR (wall time printed)
//   4. with --vary KEY=A:B:N (once or twice) --out DIR: that linear map into DIR, then scripts/plot_map.py
//      (stand-in for `granrt map` until the CLI is wired)
// usage: bench_stability [CASE.toml] [--no-map] [--run DIR] [--set KEY=VALUE]... [--vary KEY=A:B:N --out DIR]
#include <omp.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

#include "granrt/case.hpp"
#include "granrt/continuum/maps/instability_map.hpp"
#include "granrt/continuum/stability/base_state.hpp"
#include "granrt/continuum/stability/column_model.hpp"
#include "granrt/continuum/stability/dispersion.hpp"
#include "granrt/continuum/stability/frozen_profiles.hpp"
#include "granrt/continuum/stability/linear_map_point.hpp"
#include "granrt/continuum/stability/perturbation_operator.hpp"
#include "granrt/continuum/stability/stability_analysis.hpp"
#include "granrt/continuum/stability/stability_run.hpp"
#include "granrt/run_options.hpp"

namespace st = granrt::continuum::stability;
using clk = std::chrono::steady_clock;

static double since(clk::time_point t0) { return std::chrono::duration<double>(clk::now() - t0).count(); }

int main(int argc, char** argv) {
  std::string case_path = (std::filesystem::path(__FILE__).parent_path().parent_path() / "cases" / "self_induced_H20_R1.5.toml").string();
  bool map = true;
  std::string run_dir;
  std::vector<std::string> sets;
  std::vector<granrt::continuum::MapAxis> vary;
  std::string map_out;
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--vary") && i + 1 < argc) {
      const std::string v = argv[++i];
      const auto eq = v.find('='), c1 = v.find(':', eq), c2 = v.find(':', c1 + 1);
      vary.push_back({v.substr(0, eq), std::stod(v.substr(eq + 1, c1 - eq - 1)), std::stod(v.substr(c1 + 1, c2 - c1 - 1)),
                      std::stoll(v.substr(c2 + 1))});
      continue;
    }
    if (!std::strcmp(argv[i], "--out") && i + 1 < argc) {
      map_out = argv[++i];
      continue;
    }
    if (!std::strcmp(argv[i], "--no-map")) map = false;
    else if (!std::strcmp(argv[i], "--run") && i + 1 < argc) run_dir = argv[++i];
    else if (!std::strcmp(argv[i], "--set") && i + 1 < argc) sets.push_back(argv[++i]);
    else case_path = argv[i];
  }
  if (!vary.empty()) {
    granrt::continuum::MapSpec spec;
    spec.case_path = case_path;
    spec.method = "linear";
    spec.sets = sets;
    spec.axes = vary;
    granrt::continuum::MapOptions mo;
    mo.out_dir = map_out.empty() ? "map-out" : map_out;
    mo.force = true;
    const auto t0 = clk::now();
    const int failed = granrt::continuum::run_map(spec, st::linear_map_evaluator(), mo);
    std::printf("map: %d failed points, wall %.2f s\n", failed, since(t0));
    const std::string plot = "/usr/bin/python3 '" +
                             (std::filesystem::path(__FILE__).parent_path().parent_path() / "scripts" / "plot_map.py").string() +
                             "' '" + mo.out_dir + "'";
    return std::system(plot.c_str()) == 0 ? 0 : 1;
  }
  const granrt::Case c = granrt::load_case(case_path, sets);
  if (!run_dir.empty()) {
    granrt::RunOptions o;
    o.out_dir = run_dir;
    o.force = true;
    const auto t0 = clk::now();
    const int rc = st::run_stability(c, o);
    std::printf("granrt stability %s: exit %d, wall %.2f s\n", c.name.c_str(), rc, since(t0));
    return rc;
  }
  const auto model = st::ColumnModel::from_case(c);
  const double t_freeze = 0.5 * c.real("run.t_end");
  auto t0 = clk::now();
  st::BaseColumn col(c, model, static_cast<int>(c.integer("stability.base_nz")));
  col.advance(t_freeze);
  const double t_base = since(t0);
  t0 = clk::now();
  st::FreezeOptions fo;
  fo.n_cheb = static_cast<int>(c.integer("stability.n_cheb"));
  fo.flow_nz = static_cast<int>(c.integer("stability.base_nz"));
  const auto fp = st::freeze_profiles(model, st::profile_from_cells(col.grid(), col.c()), t_freeze, fo, &col.c());
  const st::PerturbationOperator op(fp);
  const double t_freeze_s = since(t0);
  st::DispersionSettings ds;
  ds.lambda_min_over_H = c.real("stability.lambda_min");
  ds.lambda_max_over_H = c.real("stability.lambda_max");
  ds.n_k = 64;
  ds.refine = false;
  t0 = clk::now();
  const auto d = st::dispersion(op, ds, model.H);
  const double t_disp = since(t0);
  std::printf("case %s, frozen at t = %.3g s (SI = %.4f), n_cheb = %d%s, base_nz = %d\n", c.name.c_str(), t_freeze,
              col.segregation_index(), fo.n_cheb, fp.grid.mapped() ? " (clustered)" : "", fo.flow_nz);
  std::printf("  base column to t:              %8.4f s\n", t_base);
  std::printf("  frozen profiles + operator:    %8.4f s\n", t_freeze_s);
  std::printf("  sigma(k), 64 wavenumbers:      %8.4f s   (target < 0.2 s)   sigma_max = %.5e 1/s at lambda/H = %.4f\n",
              t_disp, d.sigma_max, d.lambda_max_over_H);
  std::printf("  per eigenvalue solve:          %8.2f ms\n", 1e3 * t_disp / 64);
  {
    // One map point, timed by parts (base column vs. frozen-time analyses).
    const auto ms = st::StabilitySettings::for_map(c);
    auto t1 = clk::now();
    st::BaseColumn col1(c, model, ms.base_nz);
    for (int j = 1; j < ms.n_times; ++j) col1.advance(c.real("run.t_end") * j / (ms.n_times - 1));
    const double t_col = since(t1);
    t1 = clk::now();
    const auto pr = st::linear_map_point(c, "");
    std::printf("  one map point:                 %8.4f s   (base column alone to t_end: %.4f s; onset %.4g s, lambda/H %.4g)\n",
                since(t1), t_col, pr.onset_time_s.value_or(-1), pr.wavelength_over_H.value_or(-1));
  }
  if (!map) return 0;
  granrt::continuum::MapSpec spec;
  spec.case_path = case_path;
  spec.method = "linear";
  spec.sets = sets;
  spec.axes = {{"material.density_ratio", 1.0, 2.5, 31}, {"material.size_ratio", 1.2, 3.0, 21}};
  granrt::continuum::MapOptions mo;
  mo.out_dir = (std::filesystem::temp_directory_path() / ("granrt_bench_map_" + std::to_string(::getpid()))).string();
  mo.quiet = true;
  t0 = clk::now();
  const int failed = granrt::continuum::run_map(spec, st::linear_map_evaluator(), mo);
  const double t_map = since(t0);
  std::printf("  31 x 21 linear map:            %8.2f s   (target < 60 s on 2 cores; %d threads, %d failed points)\n", t_map,
              omp_get_max_threads(), failed);
  std::printf("  per point:                     %8.1f ms (map_n_cheb %lld, map_n_k %lld, map_n_times %lld, map_base_nz %lld)\n",
              1e3 * t_map * omp_get_max_threads() / (31 * 21), c.integer("stability.map_n_cheb"),
              c.integer("stability.map_n_k"), c.integer("stability.map_n_times"), c.integer("stability.map_base_nz"));
  std::printf("  map written to %s\n", mo.out_dir.c_str());
  return 0;
}
