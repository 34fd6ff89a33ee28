// Segregation samples from the per-cell species drift (cell_drift_samples.hpp).
#include "granrt/calibration/cell_drift_samples.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <tuple>

#include "granrt/diagnostics/free_surface.hpp"
#include "granrt/diagnostics/shear_rate.hpp"
#include "granrt/diagnostics/species_drift.hpp"
#include "granrt/field_snapshots.hpp"

namespace granrt::calibration {

namespace {
struct Group {
  double W = 0, c = 0, gd = 0, p = 0, ws = 0, ws2 = 0;
  long cells = 0;
};
}  // namespace

std::vector<SegregationSample> cell_drift_samples(const std::string& run_dir, const continuum::Material& m,
                                                  double H_nominal, const CellSampleOptions& o) {
  const char* pq = o.normal_stress_pressure ? "szz" : "p";
  const auto snaps = read_field_snapshots(run_dir, {"c", "phi", "v", pq, "w_large", "w_small", "n_large", "n_small"});
  std::map<std::tuple<long, int, int>, Group> groups;  // (block, row, c bin)
  long used = 0;
  const double spacing = output_spacing(snaps);  // a snapshot's drift needs the previous output as its start
  for (size_t n = 1; n < snaps.size(); ++n) {
    const FieldSnapshot& s = snaps[n];
    const FieldSnapshot& s0 = snaps[n - 1];  // the state the grains started in
    if (s.t_s < o.from_s - 1e-9 || s.t_s > o.until_s + 1e-9) continue;
    if (s.t_s - s0.t_s > 1.5 * spacing) continue;  // not the previous output (a gap in the snapshots)
    diag::SpeciesDrift sd{s.fields.at("w_large"), s.fields.at("w_small"), s.fields.at("n_large"),
                          s.fields.at("n_small"), {}, {}, {}, {}, 0.0};
    const diag::Field& c = s0.fields.at("c");
    const diag::Field& v = s0.fields.at("v");
    const diag::Field& p = s0.fields.at(pq);
    const diag::Grid& g = c.grid;
    const auto h = diag::free_surface_height(s0.fields.at("phi"), H_nominal);
    if (h.empty()) continue;  // the grid does not hold the flow in this snapshot
    bool any = false;
    const long block = used / std::max(1, o.block_snapshots);
    for (int i = 0; i < g.nx; ++i)
      for (int k = 0; k < g.nz; ++k) {
        const double z = g.z(k);
        if (z < o.base_margin * m.d_small || z > h[static_cast<size_t>(i)] - o.surface_margin * m.d_large()) continue;
        const diag::CellDrift cd = diag::relative_drift(sd, i, k);
        if (!(cd.weight > 0)) continue;
        if (g.nz < 2) continue;
        const double gd = diag::shear_rate(v, i, k);
        const double cc = c(i, k);
        const int bin = std::min(static_cast<int>(1.0 / o.c_bin) - 1, static_cast<int>(cc / o.c_bin));
        Group& a = groups[{block, k, bin}];
        a.W += cd.weight;
        a.c += cd.weight * cc;
        a.gd += cd.weight * gd;
        a.p += cd.weight * p(i, k);
        a.ws += cd.weight * cd.w_s;
        a.ws2 += cd.weight * cd.w_s * cd.w_s;
        ++a.cells;
        any = true;
      }
    if (any) ++used;
  }
  std::vector<SegregationSample> out;
  for (const auto& [key, a] : groups) {
    if (a.cells < std::max(2, o.min_cells) || !(a.W > 0)) continue;
    SegregationSample x;
    x.c = a.c / a.W;
    x.gammadot = a.gd / a.W;
    x.p = a.p / a.W;
    if (!(x.c > o.c_min && x.c < 1.0 - o.c_min) || !(x.gammadot > 0)) continue;
    const double mean = a.ws / a.W;
    const double sigma2 = std::max(0.0, a.ws2 - a.W * mean * mean) / static_cast<double>(a.cells - 1);
    x.w_rel = (1.0 - x.c) * mean;
    x.w_err = (1.0 - x.c) * std::sqrt(sigma2 / a.W);
    if (!(x.w_err > 0)) continue;
    x.material = m;
    x.origin = run_dir + " cells: block " + std::to_string(std::get<0>(key)) + " row " + std::to_string(std::get<1>(key)) +
               " c bin " + std::to_string(std::get<2>(key));
    out.push_back(x);
  }
  return out;
}

}  // namespace granrt::calibration
