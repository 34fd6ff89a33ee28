// Segregation and diffusion samples from the per-cell species drift and displacement variance
// (cell_drift_samples.hpp).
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

// Every core cell of every usable snapshot (the header's selection): visit(block, row, c bin, cell
// index i, k, start snapshot s0, end snapshot s). Returns false when no snapshot was usable.
template <class Visit>
bool for_each_core_cell(const std::vector<FieldSnapshot>& snaps, const continuum::Material& m, double H_nominal,
                        const CellSampleOptions& o, const std::string& required, Visit visit) {
  long used = 0;
  const double spacing = output_spacing(snaps);  // a snapshot's drift needs the previous output as its start
  for (size_t n = 1; n < snaps.size(); ++n) {
    const FieldSnapshot& s = snaps[n];
    const FieldSnapshot& s0 = snaps[n - 1];  // the state the grains started in
    if (s.t_s < o.from_s - 1e-9 || s.t_s > o.until_s + 1e-9) continue;
    if (s.t_s - s0.t_s > 1.5 * spacing) continue;  // not the previous output (a gap in the snapshots)
    if (!s.fields.count(required)) continue;        // an output written before the field existed
    const diag::Grid& g = s0.fields.at("c").grid;
    if (g.nz < 2) continue;
    const auto h = diag::free_surface_height(s0.fields.at("phi"), H_nominal);
    if (h.empty()) continue;  // the grid does not hold the flow in this snapshot
    bool any = false;
    const long block = used / std::max(1, o.block_snapshots);
    for (int i = 0; i < g.nx; ++i)
      for (int k = 0; k < g.nz; ++k) {
        const double z = g.z(k);
        if (z < o.base_margin * m.d_small || z > h[static_cast<size_t>(i)] - o.surface_margin * m.d_large()) continue;
        if (!(s.fields.at("n_large")(i, k) > 0 && s.fields.at("n_small")(i, k) > 0)) continue;
        const double cc = s0.fields.at("c")(i, k);
        const int bin = std::min(static_cast<int>(1.0 / o.c_bin) - 1, static_cast<int>(cc / o.c_bin));
        visit(block, k, bin, i, k, s0, s);
        any = true;
      }
    if (any) ++used;
  }
  return used > 0;
}

std::string origin_of(const std::string& run_dir, const std::tuple<long, int, int>& key) {
  return run_dir + " cells: block " + std::to_string(std::get<0>(key)) + " row " + std::to_string(std::get<1>(key)) +
         " c bin " + std::to_string(std::get<2>(key));
}

}  // namespace

std::vector<SegregationSample> cell_drift_samples(const std::string& run_dir, const continuum::Material& m,
                                                  double H_nominal, const CellSampleOptions& o) {
  const char* pq = o.normal_stress_pressure ? "szz" : "p";
  const auto snaps = read_field_snapshots(run_dir, {"c", "phi", "v", pq, "w_large", "w_small", "n_large", "n_small"});
  std::map<std::tuple<long, int, int>, Group> groups;  // (block, row, c bin)
  for_each_core_cell(snaps, m, H_nominal, o, "w_large",
                     [&](long block, int row, int bin, int i, int k, const FieldSnapshot& s0, const FieldSnapshot& s) {
                       const diag::SpeciesDrift sd{s.fields.at("w_large"), s.fields.at("w_small"), s.fields.at("n_large"),
                                                   s.fields.at("n_small"), {}, {}, {}, {}, 0.0};
                       const diag::CellDrift cd = diag::relative_drift(sd, i, k);
                       const double gd = diag::shear_rate(s0.fields.at("v"), i, k);
                       const double cc = s0.fields.at("c")(i, k);
                       Group& a = groups[{block, row, bin}];
                       a.W += cd.weight;
                       a.c += cd.weight * cc;
                       a.gd += cd.weight * gd;
                       a.p += cd.weight * s0.fields.at(pq)(i, k);
                       a.ws += cd.weight * cd.w_s;
                       a.ws2 += cd.weight * cd.w_s * cd.w_s;
                       ++a.cells;
                     });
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
    x.origin = origin_of(run_dir, key);
    out.push_back(x);
  }
  return out;
}

CellDiffusionSamples cell_diffusion_samples(const std::string& run_dir, const continuum::Material& m, double H_nominal,
                                            const CellSampleOptions& o) {
  const auto snaps = read_field_snapshots(run_dir, {"c", "phi", "v", "n_large", "n_small"}, {},
                                          {"Dz_large", "Dz_small", "Dx_large", "Dx_small"});
  struct Spread {
    double W = 0, c = 0, gd = 0;            // weights and weighted sums of the group's arguments
    double ss_x = 0, ss_z = 0, dof = 0;     // pooled sums of squares (m^2) and degrees of freedom
    long cells = 0;
  };
  std::map<std::tuple<long, int, int>, Spread> groups;
  double sum_l[2] = {0, 0}, sum_s[2] = {0, 0}, dof_l = 0, dof_s = 0;  // per species, [x, z]
  const double dt = output_spacing(snaps);
  for_each_core_cell(snaps, m, H_nominal, o, "Dx_small",
                     [&](long block, int row, int bin, int i, int k, const FieldSnapshot& s0, const FieldSnapshot& s) {
                       const double nl = s.fields.at("n_large")(i, k), ns = s.fields.at("n_small")(i, k);
                       const double interval = s.t_s - s0.t_s;
                       Spread& a = groups[{block, row, bin}];
                       const double w = nl * ns / (nl + ns);
                       a.W += w;
                       a.c += w * s0.fields.at("c")(i, k);
                       a.gd += w * diag::shear_rate(s0.fields.at("v"), i, k);
                       const double fl = std::max(0.0, nl - 1) * 2 * interval, fs = std::max(0.0, ns - 1) * 2 * interval;
                       const double xl = fl * s.fields.at("Dx_large")(i, k), xs = fs * s.fields.at("Dx_small")(i, k);
                       const double zl = fl * s.fields.at("Dz_large")(i, k), zs = fs * s.fields.at("Dz_small")(i, k);
                       a.ss_x += xl + xs;
                       a.ss_z += zl + zs;
                       a.dof += std::max(0.0, nl - 1) + std::max(0.0, ns - 1);
                       ++a.cells;
                       sum_l[0] += xl / (2 * interval);
                       sum_l[1] += zl / (2 * interval);
                       sum_s[0] += xs / (2 * interval);
                       sum_s[1] += zs / (2 * interval);
                       dof_l += std::max(0.0, nl - 1);
                       dof_s += std::max(0.0, ns - 1);
                     });
  CellDiffusionSamples out;
  if (dof_l > 0) {
    out.Dx_large = sum_l[0] / dof_l;
    out.Dz_large = sum_l[1] / dof_l;
  }
  if (dof_s > 0) {
    out.Dx_small = sum_s[0] / dof_s;
    out.Dz_small = sum_s[1] / dof_s;
  }
  for (const auto& [key, a] : groups) {
    if (a.cells < std::max(2, o.min_cells) || !(a.W > 0) || !(a.dof >= 2)) continue;
    const double c = a.c / a.W, gd = a.gd / a.W;
    if (!(c > o.c_min && c < 1.0 - o.c_min) || !(gd > 0)) continue;
    DisplacementSample d;
    d.lag = dt;
    d.dof = a.dof;
    d.gammadot = gd;
    d.d_bar = m.d_bar(c);
    d.c = c;
    d.origin = origin_of(run_dir, key);
    d.variance = a.ss_x / a.dof;
    if (d.variance > 0) out.x.push_back(d);
    d.variance = a.ss_z / a.dof;
    if (d.variance > 0) out.z.push_back(d);
  }
  return out;
}

}  // namespace granrt::calibration
