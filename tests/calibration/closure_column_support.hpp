#pragma once
// The closure comparison (DEM column reference against the continuum column), shared by
// test_closure_column.cpp (the comparison is well defined) and
// test_closure_column_known_failing.cpp (the closure criteria). See test_closure_column.cpp.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "driver/series_measures.hpp"
#include "granrt/case.hpp"
#include "granrt/h5_file.hpp"
#include "granrt/diagnostics/solid_volume_map.hpp"
#include "granrt/continuum/stability/base_state.hpp"
#include "granrt/continuum/stability/column_model.hpp"

namespace fs = std::filesystem;
namespace st = granrt::continuum::stability;

namespace {

const fs::path kSource = GRANRT_SOURCE_DIR;

struct Table {
  std::vector<std::string> names;
  std::vector<std::vector<double>> rows;
  int col(const std::string& n) const {
    const auto it = std::find(names.begin(), names.end(), n);
    if (it == names.end()) throw std::runtime_error("no column " + n);
    return static_cast<int>(it - names.begin());
  }
};

Table read_csv(const fs::path& p) {
  std::ifstream f(p);
  if (!f) throw std::runtime_error("cannot read " + p.string());
  Table t;
  std::string line;
  std::getline(f, line);
  std::stringstream hs(line);
  for (std::string s; std::getline(hs, s, ',');) t.names.push_back(s);
  while (std::getline(f, line)) {
    if (line.empty()) continue;
    std::stringstream ls(line);
    std::vector<double> r;
    for (std::string s; std::getline(ls, s, ',');) r.push_back(std::stod(s));
    t.rows.push_back(r);
  }
  return t;
}

struct ColumnRun {
  double mean_c0 = 0, mean_c1 = 0;  // column mean of c at t = 0 and at the end (volume conservation)
  std::vector<double> si;      // at the DEM times
  std::vector<double> c_final; // cell values at the last DEM time, bottom first
  double dz = 0;
};

// The DEM column's state at the layer-history time nearest t0, on the continuum column's nz cells:
// c per d-thick layer mapped by cumulative solid volume (the DEM bed is dilated and has a rough
// base: the one mapping the continuum uses to start from a DEM state,
// diagnostics/solid_volume_map.hpp), then the mapping's small excess of large-grain volume spread
// over the mixed cells so that the column holds the case's volume.
struct DemColumnState {
  double t = 0;
  std::vector<double> c;
  double mean_c_mapped = 0, mean_c_case = 0;
};

DemColumnState dem_column_state(const fs::path& run_dir, const st::BaseColumn& col, double t0) {
  granrt::H5File h5((run_dir / "data.h5").string(), granrt::H5File::Mode::Read);
  std::vector<size_t> dims;
  const std::vector<double> lt = h5.read("layers/t"), cl = h5.read("layers/all/c", &dims), ph = h5.read("layers/all/phi");
  const size_t nl = dims.at(1);
  const int nz = static_cast<int>(col.c().size());
  size_t k0 = 0;
  for (size_t k = 0; k < lt.size(); ++k)
    if (std::fabs(lt[k] - t0) < std::fabs(lt[k0] - t0)) k0 = k;
  granrt::diag::Grid layers_grid{1, static_cast<int>(nl), 1.0, static_cast<double>(nl)};
  granrt::diag::Field cf(layers_grid), pf(layers_grid);
  for (size_t j = 0; j < nl; ++j) cf.v[j] = cl[k0 * nl + j], pf.v[j] = ph[k0 * nl + j];
  DemColumnState s;
  s.t = lt[k0];
  s.c = granrt::diag::map_by_solid_volume(cf, pf, {1, nz, 1.0, 1.0}).v;
  for (double x : col.c()) s.mean_c_case += x / nz;
  for (double x : s.c) s.mean_c_mapped += x / nz;
  double w = 0;
  for (double x : s.c) w += x * (1 - x);
  for (double& x : s.c) x = std::clamp(x + (s.mean_c_case - s.mean_c_mapped) * nz * x * (1 - x) / w, 0.0, 1.0);
  return s;
}

// The continuum column on the DEM times, started from c0 (the DEM's own t = 0 state); `tweak`
// perturbs the calibration (envelope runs).
template <class Tweak>
ColumnRun run_column(const granrt::Case& c, const std::vector<double>& times, int nz, const std::vector<double>& c0,
                     Tweak tweak) {
  st::ColumnModel model = st::ColumnModel::from_case(c);
  tweak(model);
  st::BaseColumn col(c, model, nz);
  col.restart(times.front(), c0);
  ColumnRun r;
  auto mean = [](const std::vector<double>& v) {
    double m = 0;
    for (double x : v) m += x / static_cast<double>(v.size());
    return m;
  };
  r.mean_c0 = mean(col.c());
  for (double t : times) {
    if (t > col.time()) col.advance(t);
    r.si.push_back(col.segregation_index());
  }
  r.c_final = col.c();
  r.mean_c1 = mean(r.c_final);
  r.dz = col.grid().dz();
  return r;
}

using granrt::benchmarks::half_time;

struct ClosureResult {
  double max_excess = 0;    // max over t of the DEM's distance outside the band (<= 0: inside)
  double max_abs_diff = 0;  // max |SI_dem - SI_cont| (central)
  double t_half_dem = 0, t_half_cont = 0;
  double profile_rms = 0;
  double offset = 0, noise = 0;
  ColumnRun central;
};

// The calibration under test: calibration/columns_si.toml, the segregation law with the column
// term fitted to the three 20 d columns started mixed (R_rho = 1, 1.5, 2; docs/calibration.md §16),
// so R_rho = 1.25 is a prediction. GRANRT_CLOSURE_CALIBRATION=FILE evaluates another one (e.g.
// calibration/study.toml, whose numbers docs/results.md §2 keeps).
inline std::string closure_calibration() {
  const char* other = std::getenv("GRANRT_CLOSURE_CALIBRATION");
  return other ? std::string(other) : (kSource / "calibration/columns_si.toml").string();
}

// The continuum column against the DEM column `name` (cases/closure/reference/NAME: si.csv,
// profile.csv and run/data.h5), both from the DEM's own state at t = 0. A homogeneous start of
// ~800 grains is not homogeneous at the column scale: its SI is a placement fluctuation of
// ±0.065 (88 large grains placed at random over 20 d: σ_SI = 2 σ(Δz_cm) / H), 0.086 for seed 1 and
// −0.048 for seed 2 of the 8 d boxes. Started uniform instead, the continuum trails the seed-1
// columns by that offset for the first 10–20 s (docs/calibration.md §17).
inline ClosureResult closure(const std::string& name, const std::string& case_file) {
  const fs::path ref = kSource / "cases/closure/reference" / name;
  const Table si = read_csv(ref / "si.csv"), prof = read_csv(ref / "profile.csv");
  const std::string cal = closure_calibration();
  const granrt::Case c = granrt::load_case((kSource / case_file).string(), {"continuum.calibration=" + cal});
  std::printf("[closure %s] calibration %s\n", name.c_str(), cal.c_str());
  std::vector<double> t, si_d;
  for (const auto& r : si.rows) {
    t.push_back(r[si.col("t")]);
    si_d.push_back(r[si.col("si")]);
  }
  const int nz = 200;
  const DemColumnState s0 = [&] {
    const st::ColumnModel m = st::ColumnModel::from_case(c);
    return dem_column_state(ref / "run", st::BaseColumn(c, m, nz), t.front());
  }();
  const std::vector<double>& c0 = s0.c;
  const ColumnRun central = run_column(c, t, nz, c0, [](st::ColumnModel&) {});
  // Calibration-uncertainty band: every coefficient that sets the segregation rate and the
  // final profile, one at a time at +-2 stderr (the fits' covariances are not in the file).
  std::vector<ColumnRun> band;
  const st::ColumnModel m0 = st::ColumnModel::from_case(c);
  auto se = [&](const char* k) {
    const auto it = m0.calibration.entries.find(k);
    return it == m0.calibration.entries.end() ? 0.0 : it->second.std_error;
  };
  for (double s : {-2.0, 2.0}) {
    band.push_back(run_column(c, t, nz, c0, [&](st::ColumnModel& m) { m.calibration.segregation.C_size += s * se("segregation.C_size"); }));
    if (c.real("material.density_ratio") != 1.0)
      band.push_back(run_column(c, t, nz, c0, [&](st::ColumnModel& m) { m.calibration.segregation.C_dens += s * se("segregation.C_dens"); }));
    band.push_back(run_column(c, t, nz, c0, [&](st::ColumnModel& m) { m.calibration.diffusivity.kappa_z += s * se("diffusion.kappa_z"); }));
    // The law's shape coefficients, where the law has them (asymmetry exponents, pressure scale).
    const auto& sv = m0.calibration.segregation;
    if (sv.law == granrt::continuum::SegregationLaw::asymmetric) {
      band.push_back(run_column(c, t, nz, c0, [&](st::ColumnModel& m) { m.calibration.segregation.beta_size += s * se("segregation.beta_size"); }));
      if (c.real("material.density_ratio") != 1.0)
        band.push_back(run_column(c, t, nz, c0, [&](st::ColumnModel& m) { m.calibration.segregation.beta_dens += s * se("segregation.beta_dens"); }));
    }
    if (sv.pressure_weakening)
      band.push_back(run_column(c, t, nz, c0, [&](st::ColumnModel& m) {
        m.calibration.segregation.C_p = std::max(1e-6, m.calibration.segregation.C_p + s * se("segregation.C_p"));
      }));
  }
  ClosureResult r;
  r.central = central;
  r.offset = std::fabs(si_d.front() - central.si.front());  // the mapping's residual at t = 0
  // DEM sample noise: rms of successive differences / sqrt 2 over the last third (slow drift).
  {
    double s2 = 0;
    int n = 0;
    for (size_t i = 2 * t.size() / 3 + 1; i < t.size(); ++i, ++n) s2 += std::pow(si_d[i] - si_d[i - 1], 2);
    r.noise = n ? std::sqrt(s2 / n / 2) : 0;
  }
  std::printf("[closure %s] %zu DEM times to %.1f s; from the DEM state at t = %.2f s: SI_dem(0) = %.4f, SI_cont(0) = "
              "%.4f (mean c mapped %.4f, case %.4f); DEM noise %.4f\n",
              name.c_str(), t.size(), t.back(), s0.t, si_d.front(), central.si.front(), s0.mean_c_mapped, s0.mean_c_case,
              r.noise);
  std::printf("[closure %s]     t_s  SI_dem  SI_cont  band_lo  band_hi\n", name.c_str());
  for (size_t i = 0; i < t.size(); ++i) {
    double lo = central.si[i], hi = central.si[i];
    for (const auto& b : band) lo = std::min(lo, b.si[i]), hi = std::max(hi, b.si[i]);
    const double tol = r.offset + 3 * r.noise;
    r.max_excess = std::max(r.max_excess, std::max(si_d[i] - (hi + tol), (lo - tol) - si_d[i]));
    r.max_abs_diff = std::max(r.max_abs_diff, std::fabs(si_d[i] - central.si[i]));
    if (i % std::max<size_t>(1, t.size() / 15) == 0 || i + 1 == t.size())
      std::printf("[closure %s] %7.2f  %6.4f  %7.4f  %7.4f  %7.4f\n", name.c_str(), t[i], si_d[i], central.si[i], lo, hi);
  }
  const size_t n_last = std::max<size_t>(1, t.size() / 5);
  double fd = 0, fc = 0;
  for (size_t i = t.size() - n_last; i < t.size(); ++i) fd += si_d[i] / n_last, fc += central.si[i] / n_last;
  r.t_half_dem = half_time(t, si_d, fd);
  r.t_half_cont = half_time(t, central.si, fc);
  // Final profile, core only: DEM c(z) (coarse-grained, horizontally averaged) vs the column.
  const double d = c.real("material.d_small"), H = c.length_m("geometry.H");
  double s2 = 0;
  int n = 0;
  for (const auto& row : prof.rows) {
    const double z = row[prof.col("z_over_d")] * d;
    if (z < 2 * d || z > H - 2 * d) continue;
    const int k = std::clamp(static_cast<int>(z / central.dz), 0, nz - 1);
    s2 += std::pow(row[prof.col("c")] - central.c_final[k], 2);
    ++n;
  }
  r.profile_rms = n ? std::sqrt(s2 / n) : NAN;
  std::printf("[closure %s] final SI (last 20%%): DEM %.4f, continuum %.4f; t_1/2: DEM %.2f s, continuum %.2f s (%+.1f%%)\n",
              name.c_str(), fd, fc, r.t_half_dem, r.t_half_cont, 100 * (r.t_half_cont / r.t_half_dem - 1));
  std::printf("[closure %s] max |SI_dem - SI_cont| = %.4f; DEM outside the band by at most %.4f (<= 0: inside); "
              "core profile rms difference %.4f (%d bins)\n",
              name.c_str(), r.max_abs_diff, r.max_excess, r.profile_rms, n);
  return r;
}

// The continuum column restarted from the DEM column's state at t0, after the DEM's spin-up from
// rest (the continuum column starts in steady flow, the DEM column at rest: docs/calibration.md
// §7). Compares the approach to the plateau from there on, P(t) = (SI(t) - SI(t0)) / (SI_end -
// SI(t0)) for each model on its own SI.
struct RestartResult {
  double t0 = 0;
  double p_half_dem = 0, p_half_cont = 0;  // time after t0 at which P = 1/2
  double si_end_dem = 0, si_end_cont = 0;
  double mean_c_mapped = 0, mean_c_case = 0;
};

[[maybe_unused]] RestartResult closure_from_dem_state(const std::string& column, const std::string& case_file, double t0) {
  const fs::path ref = kSource / "cases/closure/reference" / column;
  const std::string cal = closure_calibration();
  const granrt::Case c = granrt::load_case((kSource / case_file).string(), {"continuum.calibration=" + cal});
  const int nz = 200;
  st::ColumnModel model = st::ColumnModel::from_case(c);
  st::BaseColumn col(c, model, nz);
  const DemColumnState s0 = dem_column_state(ref / "run", col, t0);
  RestartResult r;
  r.t0 = s0.t;
  r.mean_c_mapped = s0.mean_c_mapped;
  r.mean_c_case = s0.mean_c_case;
  const std::vector<double>& c0 = s0.c;
  col.restart(r.t0, c0);
  const Table si = read_csv(ref / "si.csv");
  std::vector<double> t, sd, sc;
  for (const auto& row : si.rows) {
    if (row[si.col("t")] < r.t0 - 1e-9) continue;
    t.push_back(row[si.col("t")]);
    sd.push_back(row[si.col("si")]);
    if (t.back() > col.time()) col.advance(t.back());
    sc.push_back(col.segregation_index());
  }
  const size_t n_last = std::max<size_t>(1, t.size() / 5);
  for (size_t i = t.size() - n_last; i < t.size(); ++i) r.si_end_dem += sd[i] / n_last, r.si_end_cont += sc[i] / n_last;
  r.p_half_dem = half_time(t, sd, r.si_end_dem) - r.t0;
  r.p_half_cont = half_time(t, sc, r.si_end_cont) - r.t0;
  std::printf("[restart %s] from the DEM state at t0 = %.1f s (mean c mapped %.4f, case %.4f)\n", column.c_str(), r.t0,
              r.mean_c_mapped, r.mean_c_case);
  std::printf("[restart %s]     t_s  SI_dem  SI_cont\n", column.c_str());
  for (size_t i = 0; i < t.size(); i += std::max<size_t>(1, t.size() / 10))
    std::printf("[restart %s] %7.2f  %6.4f  %7.4f\n", column.c_str(), t[i], sd[i], sc[i]);
  std::printf("[restart %s] SI at t0: DEM %.4f, continuum %.4f; plateau: DEM %.4f, continuum %.4f; half of the remaining "
              "approach after %.2f s (DEM) and %.2f s (continuum): ratio %.2f\n",
              column.c_str(), sd.front(), sc.front(), r.si_end_dem, r.si_end_cont, r.p_half_dem, r.p_half_cont,
              r.p_half_cont / r.p_half_dem);
  return r;
}

}  // namespace

// The comparison is well defined: finite, the continuum column conserves the large-grain volume,
// its SI rises monotonically to a plateau inside [-1, 1] (a start from a DEM state may have SI < 0).
inline void check_well_defined(const ClosureResult& r) {
  EXPECT_TRUE(std::isfinite(r.max_abs_diff));
  EXPECT_TRUE(std::isfinite(r.t_half_dem));
  EXPECT_TRUE(std::isfinite(r.t_half_cont));
  EXPECT_TRUE(std::isfinite(r.profile_rms));
  EXPECT_GT(r.t_half_cont, 0.0);
  EXPECT_NEAR(r.central.mean_c1, r.central.mean_c0, 1e-9);
  for (size_t i = 0; i < r.central.si.size(); ++i) {
    EXPECT_GE(r.central.si[i], -1.0);
    EXPECT_LE(r.central.si[i], 1.0);
    if (i > 0) {
      EXPECT_GE(r.central.si[i], r.central.si[i - 1] - 1e-6) << "SI of the continuum column falls at sample " << i;
    }
  }
}

// The closure criteria (cases/closure/README.md): SI_dem inside the continuum's calibration band,
// t_1/2 within 25 %, core c(z) rms <= 0.1.
inline void expect_criteria(const ClosureResult& r) {
  EXPECT_LE(r.max_excess, 0.0) << "SI_dem outside the calibration band";
  EXPECT_LE(std::fabs(r.t_half_cont / r.t_half_dem - 1.0), 0.25) << "t_1/2 continuum/DEM = " << r.t_half_cont / r.t_half_dem;
  EXPECT_LE(r.profile_rms, 0.1) << "core profile rms difference";
}
