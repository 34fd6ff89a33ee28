// Where the continuum column loses the DEM column's early clock (docs/calibration.md §19).
//
// The continuum column is 3-90 % slow in t1/2 against the DEM columns (the closure test), most
// of it made in the DEM's first ~3-6 s, while its base flow spins up from rest. Three measures:
//
//  1. The spin-up of the base flow. The continuum's base flow is steady from t = 0; the DEM's
//     core shear rate is 0.3-0.5 of its steady value over the first 1.5 s and 0.9 by ~6 s. The
//     continuum column is re-run with its shear rate scaled by the DEM's measured ratio, window by
//     window (I_0 scaled, so gammadot = I_theta sqrt(p / rho_p) / d_bar scales with it), to 15 s.
//     With w_s ∝ gammadot^(1 - n_I) (n_I < 1) a slower start cannot segregate faster.
//  2. The budget of the first moment: c(z) per 1 d layer over 0-1.5, 0-3 and 0-6 s, the DEM's
//     (mapped by solid volume) against the continuum's, from the same t = 0 state.
//  3. The basal layers: the drift w_l - w_small of the lowest two mobile layers (6-18 mm above the
//     base grains' centres) against the law at their own c, gammadot, sigma_zz and column SI,
//     and what a basal wall term (closures/segregation_velocity.hpp) of that size does a posteriori;
//     the same drift ratio binned by the layers' own inertial number.
//  4. The base flow's shape: the continuum column with the DEM's steady gammadot(z) (by solid
//     height) in place of the local mu(I) (Bagnold) profile.
//  5. Both edges at once, a posteriori: the wall term plus a surface term of the size measured in
//     3 (added to w_s by this test only; the model has no surface term).
#include "closure_column_support.hpp"
#include "granrt/continuum/transport/imex_integrator.hpp"
#include "granrt/continuum/transport/transport_coefficients.hpp"
#include "granrt/diagnostics/segregation.hpp"

namespace {

// 100 cells (0.2 d): the t1/2 ratios are those of the closure test's 200 cells within ~1 %.
constexpr int kBudgetCells = 100;

const std::vector<std::string> kColumns = {"column_H20_R1",         "column_H20_R1.25",    "column_H20_R1.5",
                                           "column_H20_R1.5_seed2", "column_H20_R1.5_W16", "column_H20_R2",
                                           "column_H20_R1.5_27deg"};

struct Column {
  std::string name;
  fs::path ref;
  granrt::Case c;
  std::vector<double> t, si;  // the DEM's SI samples
  Table series;               // the DEM run's timeseries.csv
  double t_half(const std::vector<double>& s) const {
    const size_t n_last = std::max<size_t>(1, t.size() / 5);
    double f = 0;
    for (size_t i = t.size() - n_last; i < t.size(); ++i) f += s[i] / static_cast<double>(n_last);
    return half_time(t, s, f);
  }
  /// The DEM's state at its first SI sample, on the budget's cells.
  DemColumnState initial_state(const st::ColumnModel& m) const {
    return dem_column_state(ref / "run", st::BaseColumn(c, m, kBudgetCells), t.front());
  }
  /// The DEM run's SI at time tt (its time series, linear between outputs).
  double si_at(double tt) const {
    const Table& ts = series;
    const int it = ts.col("t"), is = ts.col("si");
    for (size_t i = 1; i < ts.rows.size(); ++i)
      if (ts.rows[i][it] >= tt) {
        const double a = (tt - ts.rows[i - 1][it]) / (ts.rows[i][it] - ts.rows[i - 1][it]);
        return (1 - a) * ts.rows[i - 1][is] + a * ts.rows[i][is];
      }
    return ts.rows.back()[is];
  }
};

Column load_column(const std::string& name) {
  const fs::path ref = kSource / "cases/closure/reference" / name;
  Column col{name, ref,
             granrt::load_case((kSource / ("cases/closure/" + name + ".toml")).string(),
                               {"continuum.calibration=" + closure_calibration()}),
             {},
             {},
             {}};
  const Table si = read_csv(ref / "si.csv");
  for (const auto& r : si.rows) col.t.push_back(r[si.col("t")]), col.si.push_back(r[si.col("si")]);
  col.series = read_csv(ref / "run/timeseries.csv");
  return col;
}

struct Layers {  // the DEM's layer history (dem/layer_statistics.hpp)
  std::vector<double> t, dt, z, c, gd, p, nl, ns, dzl, dzs;
  size_t L = 0;
  explicit Layers(const fs::path& run) {
    granrt::H5File h5((run / "data.h5").string(), granrt::H5File::Mode::Read);
    std::vector<size_t> dims;
    t = h5.read("layers/t"), dt = h5.read("layers/interval_s"), z = h5.read("layers/z");
    c = h5.read("layers/all/c", &dims), gd = h5.read("layers/all/shear_rate"), p = h5.read("layers/all/szz");
    nl = h5.read("layers/large/count"), ns = h5.read("layers/small/count");
    dzl = h5.read("layers/large/dz_mean"), dzs = h5.read("layers/small/dz_mean");
    L = dims.at(1);
  }
  // Core mean |shear rate| (layers 3-17, 3.5-17.5 d above the base grains' centres) at output k.
  double core_shear_rate(size_t k) const {
    double s = 0;
    for (size_t j = 3; j < 18; ++j) s += std::fabs(gd[k * L + j]) / 15.0;
    return s;
  }
};

// 1. The base flow's spin-up, imposed from the DEM's measured core shear rate.
TEST(ClosureColumnBudget, SpinUpOfTheBaseFlowDoesNotCarryTheEarlyClock) {
  const int nz = kBudgetCells;
  for (const std::string& name : kColumns) {
    const Column col = load_column(name);
    const st::ColumnModel m0 = st::ColumnModel::from_case(col.c);
    const DemColumnState s0 = col.initial_state(m0);
    const Layers lay(col.ref / "run");
    double late = 0;
    int n_late = 0;
    for (size_t k = 0; k < lay.t.size(); ++k)
      if (lay.t[k] > 30.0) late += lay.core_shear_rate(k), ++n_late;
    ASSERT_GT(n_late, 0) << name;
    late /= n_late;
    const ColumnRun steady = run_column(col.c, col.t, nz, s0.c, [](st::ColumnModel&) {});
    // Window by window (the layer outputs close 0.5 s intervals): the shear rate of that interval.
    std::vector<double> si_spin, cs = s0.c;
    double tc = col.t.front();
    size_t it = 0;
    std::printf("[budget %s] spin-up: gammadot / steady per 0.5 s:", name.c_str());
    for (size_t k = 1; k < lay.t.size() && lay.t[k] <= 15.0 + 1e-9; ++k) {
      const double f = std::clamp(lay.core_shear_rate(k) / late, 0.05, 1.2);
      if (k <= 12) std::printf(" %.2f", f);
      st::ColumnModel m = m0;
      m.calibration.mu_of_i.I_0 *= f;
      st::BaseColumn bc(col.c, m, nz);
      bc.restart(tc, cs);
      for (; it < col.t.size() && col.t[it] <= lay.t[k] + 1e-9; ++it) {
        if (col.t[it] > bc.time()) bc.advance(col.t[it]);
        si_spin.push_back(bc.segregation_index());
      }
      if (bc.time() < lay.t[k]) bc.advance(lay.t[k]);
      cs = bc.c(), tc = bc.time();
    }
    st::BaseColumn bc(col.c, m0, nz);
    bc.restart(tc, cs);
    for (; it < col.t.size(); ++it) {
      if (col.t[it] > bc.time()) bc.advance(col.t[it]);
      si_spin.push_back(bc.segregation_index());
    }
    ASSERT_EQ(si_spin.size(), col.t.size());
    const double th_dem = col.t_half(col.si), th_steady = col.t_half(steady.si), th_spin = col.t_half(si_spin);
    std::printf("\n[budget %s] t1/2: DEM %.2f s, continuum steady base flow %.2f s (x%.3f), with the DEM's spin-up %.2f s (x%.3f)\n",
                name.c_str(), th_dem, th_steady, th_steady / th_dem, th_spin, th_spin / th_dem);
    // n_I < 1: w_s grows with gammadot, so a slower base flow segregates no faster.
    ASSERT_LT(m0.calibration.segregation.n_I, 1.0);
    EXPECT_GE(th_spin, th_steady) << name;
  }
}

// 2. Where the first moment differs: c(z) changes per 1 d layer, the DEM against the continuum.
TEST(ClosureColumnBudget, FirstMomentOfTheEarlySegregation) {
  const int nz = kBudgetCells;
  for (const std::string& name : kColumns) {
    const Column col = load_column(name);
    const st::ColumnModel m0 = st::ColumnModel::from_case(col.c);
    const DemColumnState s0 = col.initial_state(m0);
    st::BaseColumn bc(col.c, m0, nz);
    bc.restart(col.t.front(), s0.c);
    const int nl = 20, per = nz / nl;
    for (double t1 : {1.5, 3.0, 6.0}) {
      bc.advance(t1);
      const DemColumnState s1 = dem_column_state(col.ref / "run", st::BaseColumn(col.c, m0, nz), t1);
      // The first moment M = sum_j dc_j (z_j - H/2) / d of the layer changes; M ∝ the change of SI.
      double M_dem = 0, M_cont = 0, base_dem = 0, base_cont = 0, top_dem = 0, top_cont = 0;
      double sum_dem = 0, sum_cont = 0;
      for (int j = 0; j < nl; ++j) {
        double dd = 0, dc = 0;
        for (int k = j * per; k < (j + 1) * per; ++k) dd += (s1.c[k] - s0.c[k]) / per, dc += (bc.c()[k] - s0.c[k]) / per;
        const double arm = j + 0.5 - 0.5 * nl;
        M_dem += dd * arm, M_cont += dc * arm, sum_dem += dd, sum_cont += dc;
        if (j < 2) base_dem += dd * arm, base_cont += dc * arm;
        if (j >= nl - 3) top_dem += dd * arm, top_cont += dc * arm;
      }
      std::printf("[budget %s] 0-%.1f s: first moment DEM %.2f, continuum %.2f; lowest 2 d %.2f / %.2f, top 3 d %.2f / %.2f, "
                  "the rest %.2f / %.2f\n",
                  name.c_str(), t1, M_dem, M_cont, base_dem, base_cont, top_dem, top_cont, M_dem - base_dem - top_dem,
                  M_cont - base_cont - top_cont);
      // Both columns conserve their grains: the layer changes sum to zero (the mapping carries the
      // DEM's large-grain volume exactly; the continuum to round-off).
      EXPECT_NEAR(sum_dem, 0.0, 1e-9) << name;
      EXPECT_NEAR(sum_cont, 0.0, 1e-9) << name;
    }
  }
}

// 3. The lowest mobile layers drift faster than the law, in every column; a wall term of that size
// clears the base in the continuum too and speeds its clock.
TEST(ClosureColumnBudget, BasalLayersDriftFasterThanTheLaw) {
  for (const std::string& name : kColumns) {
    const Column col = load_column(name);
    const st::ColumnModel m = st::ColumnModel::from_case(col.c);
    const auto& law = m.calibration.segregation;
    auto si_at = [&col](double tt) { return col.si_at(tt); };
    const Layers lay(col.ref / "run");
    // Rows 1-2 (the lowest mobile layers) and 4-7 (the core above them), every interval.
    for (const auto& rows : {std::pair<size_t, size_t>{1, 3}, std::pair<size_t, size_t>{4, 8}, std::pair<size_t, size_t>{12, 16},
                             std::pair<size_t, size_t>{16, 20}}) {
      std::vector<double> res, wt;
      double sw = 0, swm = 0, swl = 0;
      for (size_t k = 1; k < lay.t.size(); ++k) {
        if (!(lay.dt[k] > 0)) continue;
        for (size_t j = rows.first; j < rows.second; ++j) {
          const size_t a = (k - 1) * lay.L + j, b = k * lay.L + j;
          if (lay.nl[a] < 2 || lay.ns[a] < 2) continue;
          const double c0 = 0.5 * (lay.c[a] + lay.c[b]), g0 = 0.5 * (std::fabs(lay.gd[a]) + std::fabs(lay.gd[b]));
          if (!(lay.p[a] > 0 && g0 > 0)) continue;
          const double w = lay.nl[a] * lay.ns[a] / (lay.nl[a] + lay.ns[a]);
          const double measured = (lay.dzl[b] - lay.dzs[b]) / lay.dt[k];
          const double model = law.w_s(c0, g0, lay.p[a], m.material) +
                               law.column_drift(std::max(0.0, si_at(lay.t[k] - 0.5 * lay.dt[k])), m.material);
          res.push_back(measured - model), wt.push_back(w);
          sw += w, swm += w * measured, swl += w * model;
        }
      }
      ASSERT_GT(res.size(), 10u) << name;
      const double mean = (swm - swl) / sw;
      double v = 0;
      for (size_t i = 0; i < res.size(); ++i) v += wt[i] * wt[i] * (res[i] - mean) * (res[i] - mean);
      const double se = std::sqrt(v) / sw;
      std::printf("[budget %s] rows %zu-%zu (z %.0f-%.0f mm): drift %.2f mm/s, law %.2f, excess %.2f +- %.2f (%zu samples)\n",
                  name.c_str(), rows.first, rows.second - 1, 1e3 * (lay.z[rows.first] - 3e-3), 1e3 * (lay.z[rows.second - 1] + 3e-3),
                  1e3 * swm / sw, 1e3 * swl / sw, 1e3 * mean, 1e3 * se, res.size());
      if (rows.first == 1) {
        EXPECT_GT(mean, 3 * se) << name << ": the basal layers' excess drift";
      }
    }
  }
  // A posteriori: the wall term at strengths that bracket the excess (0.1 sqrt(g d) e^{-1.5} ≈ 5 mm/s
  // at 1.5 d with l_wall = 1 d). An upward drift added at the base must empty the lowest layer and
  // speed the column up; how much is the measure.
  const int nz = kBudgetCells;
  for (const std::string name : {"column_H20_R1", "column_H20_R1.5", "column_H20_R2", "column_H20_R1.5_27deg"}) {
    const Column col = load_column(name);
    const st::ColumnModel m0 = st::ColumnModel::from_case(col.c);
    const DemColumnState s0 = col.initial_state(m0);
    const ColumnRun none = run_column(col.c, col.t, nz, s0.c, [](st::ColumnModel&) {});
    std::printf("[budget %s] wall term: t1/2 ratio / final SI (DEM t1/2 %.2f s, final %.3f): none %.3f / %.3f",
                name.c_str(), col.t_half(col.si), col.si.back(), col.t_half(none.si) / col.t_half(col.si), none.si.back());
    for (auto [C, l] : {std::pair{0.1, 1.0}}) {
      const ColumnRun w = run_column(col.c, col.t, nz, s0.c, [&, C = C, l = l](st::ColumnModel& m) {
        m.calibration.segregation.C_wall = C;
        m.calibration.segregation.l_wall = l;
      });
      std::printf(", C_wall %.2f: %.3f / %.3f", C, col.t_half(w.si) / col.t_half(col.si), w.si.back());
      double base_none = 0, base_wall = 0;
      for (int k = 0; k < nz / 20; ++k) base_none += none.c_final[k], base_wall += w.c_final[k];
      EXPECT_LT(base_wall, base_none) << name << " C_wall " << C;
      EXPECT_LT(col.t_half(w.si), col.t_half(none.si)) << name << " C_wall " << C;
      EXPECT_NEAR(w.mean_c1, w.mean_c0, 1e-9) << name;
    }
    std::printf("\n");
  }
}

// 3b. The drift against the law binned by the layer's own inertial number I = gammadot d_bar / sqrt(sigma_zz / rho_p)
// (rows 3-20, every interval): the law's (I / 0.1)^-n_I is fitted where I is ~0.05-0.3.
TEST(ClosureColumnBudget, DriftOverLawByInertialNumber) {
  const double edges[] = {0, 0.1, 0.2, 0.3, 0.45, 0.7, 1.0, 1e9};
  for (const std::string name : {"column_H20_R1", "column_H20_R1.5", "column_H20_R1.5_W16", "column_H20_R2", "column_H20_R1.5_27deg"}) {
    const Column col = load_column(name);
    const st::ColumnModel m = st::ColumnModel::from_case(col.c);
    const auto& law = m.calibration.segregation;
    auto si_at = [&col](double tt) { return col.si_at(tt); };
    const Layers lay(col.ref / "run");
    double sw[7] = {}, swm[7] = {}, swl[7] = {};
    for (size_t k = 1; k < lay.t.size(); ++k) {
      if (!(lay.dt[k] > 0)) continue;
      for (size_t j = 3; j < 21 && j < lay.L; ++j) {
        const size_t a = (k - 1) * lay.L + j, b = k * lay.L + j;
        if (lay.nl[a] < 2 || lay.ns[a] < 2) continue;
        const double c0 = 0.5 * (lay.c[a] + lay.c[b]), g0 = 0.5 * (std::fabs(lay.gd[a]) + std::fabs(lay.gd[b]));
        if (!(lay.p[a] > 0 && g0 > 0)) continue;
        const double I = g0 * m.material.d_bar(c0) / std::sqrt(lay.p[a] / m.material.rho_p(c0));
        int bi = 0;
        while (bi < 6 && I >= edges[bi + 1]) ++bi;
        const double w = lay.nl[a] * lay.ns[a] / (lay.nl[a] + lay.ns[a]);
        sw[bi] += w;
        swm[bi] += w * (lay.dzl[b] - lay.dzs[b]) / lay.dt[k];
        swl[bi] += w * (law.w_s(c0, g0, lay.p[a], m.material) +
                        law.column_drift(std::max(0.0, si_at(lay.t[k] - 0.5 * lay.dt[k])), m.material));
      }
    }
    std::printf("[budget %s] drift / law by the layers' I:", name.c_str());
    for (int bi = 0; bi < 7; ++bi)
      if (sw[bi] > 5) std::printf(" I %.2f-%.2f: %.2f/%.2f mm/s (w %.0f);", edges[bi], std::min(edges[bi + 1], 99.0), 1e3 * swm[bi] / sw[bi], 1e3 * swl[bi] / sw[bi], sw[bi]);
    std::printf("\n");
    EXPECT_GT(sw[0] + sw[1] + sw[2], 0.0) << name;
  }
}

// 3c. The same drift against the law by time window (0-3, 3-10, 10-30, 30-61 s) for the base (rows
// 1-2), the core (4-15) and the top (16-20): which excess is a transient and which stays.
TEST(ClosureColumnBudget, EdgeAndCoreDriftByTimeWindow) {
  const double windows[][2] = {{0, 3}, {3, 10}, {10, 30}, {30, 61}};
  for (const std::string name : {"column_H20_R1", "column_H20_R1.5", "column_H20_R1.5_W16", "column_H20_R2", "column_H20_R1.5_27deg"}) {
    const Column col = load_column(name);
    const st::ColumnModel m = st::ColumnModel::from_case(col.c);
    const auto& law = m.calibration.segregation;
    const Layers lay(col.ref / "run");
    std::printf("[budget %s] drift/law (mm/s) over 0-3, 3-10, 10-30, 30-61 s:", name.c_str());
    for (const auto& rows : {std::pair<size_t, size_t>{1, 3}, std::pair<size_t, size_t>{4, 16}, std::pair<size_t, size_t>{16, 21}}) {
      std::printf(" rows %zu-%zu", rows.first, rows.second - 1);
      for (const auto& w : windows) {
        double sw = 0, swm = 0, swl = 0;
        for (size_t k = 1; k < lay.t.size(); ++k) {
          if (lay.t[k] <= w[0] || lay.t[k] > w[1] || !(lay.dt[k] > 0)) continue;
          for (size_t j = rows.first; j < rows.second && j < lay.L; ++j) {
            const size_t a = (k - 1) * lay.L + j, b = k * lay.L + j;
            if (lay.nl[a] < 2 || lay.ns[a] < 2) continue;
            const double c0 = 0.5 * (lay.c[a] + lay.c[b]), g0 = 0.5 * (std::fabs(lay.gd[a]) + std::fabs(lay.gd[b]));
            if (!(lay.p[a] > 0 && g0 > 0)) continue;
            const double wt = lay.nl[a] * lay.ns[a] / (lay.nl[a] + lay.ns[a]);
            sw += wt;
            swm += wt * (lay.dzl[b] - lay.dzs[b]) / lay.dt[k];
            swl += wt * (law.w_s(c0, g0, lay.p[a], m.material) +
                         law.column_drift(std::max(0.0, col.si_at(lay.t[k] - 0.5 * lay.dt[k])), m.material));
          }
        }
        if (sw > 3) {
          std::printf(" %.1f/%.1f", 1e3 * swm / sw, 1e3 * swl / sw);
          // The basal layers out-drift the law in every window (the wall of measure 3).
          if (rows.first == 1) {
            EXPECT_GT(swm, swl) << name << " window " << w[0] << "-" << w[1] << " s";
          }
        } else {
          std::printf(" -");
        }
      }
    }
    std::printf("\n");
  }
}

namespace gc = granrt::continuum;

// The column base flow with a measured shear-rate profile gammadot(zeta) in place of the local
// mu(I) one (p, rho, phi stay the continuum's).
struct MeasuredShearBaseFlow final : gc::BaseFlow {
  std::shared_ptr<const gc::ColumnBaseFlow> local;
  std::vector<double> zeta, gammadot;  // m, 1/s (increasing zeta)
  double at(double z) const {
    if (z <= zeta.front()) return gammadot.front();
    for (size_t j = 1; j < zeta.size(); ++j)
      if (z <= zeta[j]) {
        const double a = (z - zeta[j - 1]) / (zeta[j] - zeta[j - 1]);
        return (1 - a) * gammadot[j - 1] + a * gammadot[j];
      }
    return gammadot.back();
  }
  void compute(const std::vector<double>& c, gc::BaseFlowState& out) const override {
    local->compute(c, out);
    const auto& g = local->grid();
    for (int k = 0; k < g.nz; ++k) out.gammadot[static_cast<size_t>(k)] = at(g.z(k));
    for (int k = 0; k <= g.nz; ++k) out.gammadot_face[static_cast<size_t>(k)] = at(k * g.dz());
  }
  const granrt::diag::Grid& grid() const override { return local->grid(); }
  std::string name() const override { return "measured_shear"; }
};

// The continuum column on the DEM times with a given base flow and an extra drift added to w_s at
// every interior face (extra(z), m/s); SI weighted like BaseColumn's.
std::vector<double> column_si_with(const Column& col, const st::ColumnModel& m, std::shared_ptr<const gc::BaseFlow> bf,
                                   const std::vector<double>& c0, std::function<double(double)> extra) {
  const int nz = static_cast<int>(c0.size());
  const granrt::diag::Grid grid{1, nz, m.H, m.H};
  auto cl = std::make_shared<gc::ClosureCoefficients>(grid, m.material, m.calibration, std::move(bf), m.switches);
  gc::TransportProblem pb;
  pb.grid = grid;
  pb.coefficients = [cl, extra, grid](const std::vector<double>& cc, double tt, gc::TransportCoefficients& out) {
    (*cl)(cc, tt, out);
    for (int k = 1; k < grid.nz; ++k) {
      const double add = extra(k * grid.dz());
      out.ws[static_cast<size_t>(k)] += add;
      if (!out.ws_rate.empty()) out.ws_rate[static_cast<size_t>(k)] += std::fabs(add);
    }
  };
  pb.coefficients_depend_on_c = cl->depends_on_c();
  pb.diffusion = m.switches.diffusion;
  gc::ImexIntegrator in(std::move(pb), gc::ImexOptions::from_case(col.c));
  in.initialize(col.t.front(), c0);
  std::vector<double> si;
  for (double tt : col.t) {
    if (tt > in.time()) in.advance(tt);
    granrt::diag::Field f(grid), phi(grid);
    for (int k = 0; k < nz; ++k) f(0, k) = in.state()[static_cast<size_t>(k)], phi(0, k) = m.calibration.packing.phi(f(0, k));
    si.push_back(granrt::diag::segregation_index(f, &phi));
  }
  return si;
}

// 4 and 5.
TEST(ClosureColumnBudget, MeasuredShearProfileAndBothEdgeTerms) {
  const int nz = kBudgetCells;
  for (const std::string name : {"column_H20_R1", "column_H20_R1.5", "column_H20_R2", "column_H20_R1.5_27deg"}) {
    const Column col = load_column(name);
    const st::ColumnModel m = st::ColumnModel::from_case(col.c);
    const DemColumnState s0 = col.initial_state(m);
    // The DEM's steady (30-60 s) shear rate per layer at the layer's solid height.
    granrt::H5File h5((col.ref / "run/data.h5").string(), granrt::H5File::Mode::Read);
    std::vector<size_t> dims;
    const auto lt = h5.read("layers/t"), gd = h5.read("layers/all/shear_rate", &dims), ph = h5.read("layers/all/phi");
    const size_t L = dims.at(1);
    std::vector<double> phi_m(L, 0.0), gd_m(L, 0.0);
    int n = 0;
    for (size_t k = 0; k < lt.size(); ++k)
      if (lt[k] > 30.0) {
        for (size_t j = 0; j < L; ++j) phi_m[j] += ph[k * L + j], gd_m[j] += std::fabs(gd[k * L + j]);
        ++n;
      }
    ASSERT_GT(n, 0);
    double S_tot = 0, S = 0;
    for (double x : phi_m) S_tot += x;
    auto measured = std::make_shared<MeasuredShearBaseFlow>();
    measured->local = m.base_flow(nz);
    for (size_t j = 0; j < L; ++j) {
      if (phi_m[j] / n > 0.05) measured->zeta.push_back((S + 0.5 * phi_m[j]) / S_tot * m.H), measured->gammadot.push_back(gd_m[j] / n);
      S += phi_m[j];
    }
    const double v = std::sqrt(m.material.gravity * m.material.d_small), d = m.material.d_small;
    auto none = [](double) { return 0.0; };
    const std::vector<double> local = column_si_with(col, m, m.base_flow(nz), s0.c, none);
    const std::vector<double> dem_shear = column_si_with(col, m, measured, s0.c, none);
    // 5: C_wall 0.1 over l = 1 d at the base, C_surf 0.04 over 2 d below the surface (≈ +2 mm/s at 2 d).
    const std::vector<double> edges = column_si_with(col, m, m.base_flow(nz), s0.c, [&](double z) {
      return 0.1 * v * std::exp(-z / d) + 0.04 * v * std::exp(-(m.H - z) / (2 * d));
    });
    const double th = col.t_half(col.si);
    std::printf("[budget %s] t1/2 / DEM's (%.2f s), final SI (DEM %.3f): local mu(I) base flow %.3f / %.3f; the DEM's "
                "gammadot(z) %.3f / %.3f; both edge terms %.3f / %.3f\n",
                name.c_str(), th, col.si.back(), col.t_half(local) / th, local.back(), col.t_half(dem_shear) / th,
                dem_shear.back(), col.t_half(edges) / th, edges.back());
    // An extra upward drift at both edges segregates faster.
    EXPECT_LT(col.t_half(edges), col.t_half(local)) << name;
  }
}

}  // namespace
