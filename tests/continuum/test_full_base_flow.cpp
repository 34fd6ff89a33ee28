// Full 2D mu(I) base flow (PETSc SNES): reduction to the column model and to Bagnold, measured
// order, lateral bands, symmetry, integral force balance, warm start, failure handling.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <numbers>

#include "continuum_cli_support.hpp"
#include "granrt/case.hpp"
#include "granrt/continuum/base_flow/base_flow.hpp"
#include "granrt/continuum/closures/calibration_file.hpp"
#include "granrt/continuum/base_flow/full_base_flow.hpp"
#include "granrt/errors.hpp"

using namespace granrt::continuum;
using granrt::diag::Grid;

namespace {
Material study_material(double theta_deg = 23.0) {
  Material m;  // d = 6 mm, rho_s = 1308, R_d = 2, R_rho = 1.5
  m.theta = theta_deg * std::numbers::pi / 180.0;
  return m;
}

double max_abs_diff(const std::vector<double>& a, const std::vector<double>& b) {
  double e = 0;
  for (size_t j = 0; j < a.size(); ++j) e = std::max(e, std::fabs(a[j] - b[j]));
  return e;
}

/// Lateral band of large (and, R_rho = 1.5, dense) grains over the whole depth, centred at W/2.
std::vector<double> band(const Grid& g, double half_width) {
  std::vector<double> c(g.size(), 0.0);
  for (int k = 0; k < g.nz; ++k)
    for (int i = 0; i < g.nx; ++i) c[g.index(i, k)] = std::fabs(g.x(i) - 0.5 * g.W) < half_width ? 1.0 : 0.0;
  return c;
}
}  // namespace

// x-uniform c: the faces integrate sqrt(p) / m exactly over their intervals (base_flow/full_base_flow.hpp), so
// the column solution (exact for piecewise-constant c) solves the discrete problem; what remains is
// the gammadot_min regularisation, O(gammadot_min^2) (~4e-8 of v(H) at the default factor 1e-5).
void expect_matches_column(const Grid& g, const Material& m, const Packing& pk, const std::vector<double>& c,
                           const char* label) {
  FullBaseFlow full(g, m, MuOfI{}, pk);
  ColumnBaseFlow col(g, m, MuOfI{}, pk);
  BaseFlowState s, sc;
  full.compute(c, s);
  col.compute(c, sc);
  const double vH = sc.v_face[static_cast<size_t>(g.nx) * g.nz];
  double ev = max_abs_diff(s.v, sc.v) / vH, evf = max_abs_diff(s.v_face, sc.v_face) / vH, eg = 0, egf = 0, ee = 0;
  for (size_t j = 0; j < g.size(); ++j) {
    EXPECT_EQ(s.p[j], sc.p[j]);  // lithostatic, column-wise: the column model's numbers
    eg = std::max(eg, std::fabs(s.gammadot[j] / sc.gammadot[j] - 1));
    ee = std::max(ee, std::fabs(s.eta[j] / sc.eta[j] - 1));
  }
  for (size_t f = 0; f < static_cast<size_t>(g.nx) * g.nz; ++f)  // all but the surface (0 in both)
    egf = std::max(egf, std::fabs(s.gammadot_face[f] / sc.gammadot_face[f] - 1));
  std::printf("[%s] %dx%d: max rel diff to column: v %.1e v_face %.1e gammadot %.1e gammadot_face %.1e eta %.1e "
              "(Newton %d)\n",
              label, g.nx, g.nz, ev, evf, eg, egf, ee, full.report().newton_iterations);
  EXPECT_LT(ev, 1e-6);
  EXPECT_LT(evf, 1e-6);
  EXPECT_LT(eg, 1e-5);
  EXPECT_LT(egf, 1e-5);
  EXPECT_LT(ee, 1e-5);
}

TEST(FullBaseFlow, UniformLayerReproducesBagnoldToTheRegularisationError) {
  const Material m = study_material();
  const double H = 20 * m.d_small;
  const Packing pk{0.60, 0.58, 0.01};
  const double c0 = 0.5, I = MuOfI{}.I_of_slope(m.theta);
  const double vH = bagnold_velocity(H, H, I, m.d_bar(c0), pk.phi(c0), m.g_normal());
  for (int nz : {16, 32, 64, 128}) {
    Grid g{2, nz, 10 * H, H};
    const std::vector<double> c(g.size(), c0);
    FullBaseFlow full(g, m, MuOfI{}, pk);
    BaseFlowState s;
    full.compute(c, s);
    double e = 0;
    for (int k = 0; k < nz; ++k)
      e = std::max(e, std::fabs(s.v[g.index(0, k)] - bagnold_velocity(g.z(k), H, I, m.d_bar(c0), pk.phi(c0), m.g_normal())));
    const double es = std::fabs(s.v_face[g.nx * nz] - vH);
    std::printf("[bagnold] nz=%4d  max|v-vB|/vH %.2e  |v(H)-vB(H)|/vH %.2e  Newton %d\n", nz, e / vH, es / vH,
                full.report().newton_iterations);
    EXPECT_LT(e / vH, 1e-6);
    EXPECT_LT(es / vH, 1e-6);
    expect_matches_column(g, m, pk, c, "uniform");
  }
}

TEST(FullBaseFlow, LayeredColumnMatchesTheColumnModel) {
  const Material m = study_material();
  const double H = 20 * m.d_small;
  const Packing pk{0.60, 0.58, 0.01};
  for (int profile = 0; profile < 2; ++profile)
    for (int nz : {16, 64}) {
      Grid g{3, nz, 10 * H, H};
      std::vector<double> c(g.size());
      for (int k = 0; k < nz; ++k)
        for (int i = 0; i < g.nx; ++i) {
          const double z = g.z(k) / H;
          c[g.index(i, k)] = profile == 0 ? (z > 0.5 ? 1.0 : 0.0) : (z < 0.3 ? 0.2 : (z < 0.7 ? 0.9 : 0.4));
        }
      expect_matches_column(g, m, pk, c, profile == 0 ? "large-on-small" : "three layers");
    }
}

// The 2D operator: smooth lateral and vertical variation of c, self-convergence under refinement of
// both nx and nz (coarse cell vs the mean of its 4 children), measured below z = 3H/4 (the (H - z)^1.5
// profile makes the 2x2 restriction itself O(h^1.5) in the top cells).
TEST(FullBaseFlow, SmoothModulationConvergesAtSecondOrder) {
  const Material m = study_material();
  const double H = 20 * m.d_small, W = 2 * H;
  const Packing pk{0.60, 0.58, 0.01};
  std::vector<std::vector<double>> v;
  std::vector<int> n = {8, 16, 32, 64};
  double vH = 0;
  for (int nn : n) {
    Grid g{nn, nn, W, H};
    std::vector<double> c(g.size());
    for (int k = 0; k < nn; ++k)
      for (int i = 0; i < nn; ++i)
        c[g.index(i, k)] = 0.5 + 0.4 * std::cos(2 * std::numbers::pi * g.x(i) / W) * std::sin(0.5 * std::numbers::pi * g.z(k) / H);
    FullBaseFlow full(g, m, MuOfI{}, pk);
    BaseFlowState s;
    full.compute(c, s);
    v.push_back(s.v);
    vH = *std::max_element(s.v.begin(), s.v.end());
  }
  std::vector<double> e;
  for (size_t q = 0; q + 1 < n.size(); ++q) {
    const int nc = n[q];
    double err = 0;
    for (int k = 0; k < nc; ++k) {
      if ((k + 0.5) / nc > 0.75) continue;
      for (int i = 0; i < nc; ++i) {
        const int nf = n[q + 1];
        auto fine = [&](int ii, int kk) { return v[q + 1][ii + static_cast<size_t>(nf) * kk]; };
        const double r = 0.25 * (fine(2 * i, 2 * k) + fine(2 * i + 1, 2 * k) + fine(2 * i, 2 * k + 1) + fine(2 * i + 1, 2 * k + 1));
        err = std::max(err, std::fabs(v[q][i + static_cast<size_t>(nc) * k] - r));
      }
    }
    e.push_back(err / vH);
    std::printf("[smooth 2D] %dx%d vs %dx%d: max diff / v_max %.3e\n", nc, nc, n[q + 1], n[q + 1], e.back());
  }
  for (size_t q = 1; q < e.size(); ++q) {
    const double order = std::log2(e[q - 1] / e[q]);
    std::printf("[smooth 2D] order %.3f\n", order);
    EXPECT_GT(order, 1.8);
    EXPECT_LT(order, 2.2);
  }
}

TEST(FullBaseFlow, LargeDenseBandFlowsSlowerAndIsSmoothedLaterally) {
  const Material m = study_material();
  const double H = 20 * m.d_small, W = 200 * m.d_small;
  const Packing pk{0.60, 0.60, 0.0};
  Grid g{64, 16, W, H};
  const auto c = band(g, 0.1 * W);
  FullBaseFlow full(g, m, MuOfI{}, pk);
  ColumnBaseFlow col(g, m, MuOfI{}, pk);
  BaseFlowState s, sc;
  full.compute(c, s);
  col.compute(c, sc);
  const int top = g.nz - 1, mid = g.nx / 2, far = 0;
  auto vs = [&](const BaseFlowState& b, int i) { return b.v[g.index(i, top)]; };
  // Column model: v(H) ~ sqrt(phi) / d_bar, independent of rho_p: the large band moves at 1/R_d.
  EXPECT_NEAR(vs(sc, mid) / vs(sc, far), 1.0 / m.size_ratio, 1e-12);
  // Full model: still slower, but dragged by its neighbours (and slowing them).
  EXPECT_LT(vs(s, mid), vs(s, far));
  EXPECT_GT(vs(s, mid), vs(sc, mid));
  EXPECT_LT(vs(s, far), vs(sc, far));
  // Lateral momentum diffusion removes the column model's jumps at the band edges.
  double jump_col = 0, jump_full = 0;
  for (int i = 0; i < g.nx; ++i) {
    const int e = (i + 1) % g.nx;
    jump_col = std::max(jump_col, std::fabs(vs(sc, e) - vs(sc, i)));
    jump_full = std::max(jump_full, std::fabs(vs(s, e) - vs(s, i)));
  }
  std::printf("[band] surface speed m/s: column band %.4f far %.4f | full band %.4f far %.4f | max neighbour jump "
              "column %.4f full %.4f | newton %d\n",
              vs(sc, mid), vs(sc, far), vs(s, mid), vs(s, far), jump_col, jump_full, full.report().newton_iterations);
  EXPECT_LT(jump_full, 0.25 * jump_col);
  // x-mirror symmetry (x -> W - x maps cell i to nx - 1 - i) to round-off.
  const double vmax = *std::max_element(s.v.begin(), s.v.end());
  for (int k = 0; k < g.nz; ++k)
    for (int i = 0; i < g.nx; ++i) {
      EXPECT_NEAR(s.v[g.index(i, k)], s.v[g.index(g.nx - 1 - i, k)], 1e-11 * vmax);
      EXPECT_NEAR(s.eta[g.index(i, k)], s.eta[g.index(g.nx - 1 - i, k)], 1e-9 * s.eta[g.index(i, k)]);
    }
  // Integral force balance: base shear stress integrated over x = downslope weight of the layer.
  const auto tau = full.base_shear_stress();
  ASSERT_EQ(tau.size(), static_cast<size_t>(g.nx));
  double base = 0, weight = 0;
  for (int i = 0; i < g.nx; ++i) base += tau[i] * g.dx();
  for (size_t j = 0; j < g.size(); ++j) weight += s.rho[j] * m.g_downslope() * g.dx() * g.dz();
  std::printf("[band] force balance: int tau_b dx = %.12e N/m, weight = %.12e N/m, rel diff %.2e\n", base, weight,
              std::fabs(base / weight - 1));
  EXPECT_NEAR(base / weight, 1.0, 1e-9);
  // Locally the base stress is no longer the column's own weight (column model: tau_b = tan(theta) p_base):
  // the faster neighbours drag the slow band forward, so its base carries more, theirs less.
  EXPECT_GT(tau[mid], sc.p_face[mid] * std::tan(m.theta));
  EXPECT_LT(tau[far], sc.p_face[far] * std::tan(m.theta));
  // Every field is finite and positive where it must be.
  for (size_t j = 0; j < g.size(); ++j) {
    ASSERT_TRUE(std::isfinite(s.v[j]) && std::isfinite(s.eta[j]) && std::isfinite(s.gammadot[j]));
    EXPECT_GT(s.v[j], 0.0);
    EXPECT_GT(s.eta[j], 0.0);
  }
}

TEST(FullBaseFlow, WarmStartCacheAndCost) {
  const Material m = study_material();
  const double H = 20 * m.d_small, W = 200 * m.d_small;
  const Packing pk{0.60, 0.58, 0.01};
  for (auto [nx, nz] : {std::pair{64, 16}, std::pair{128, 32}}) {
    Grid g{nx, nz, W, H};
    // A smooth self-induced-like state: large grains near the top, modulated in x.
    std::vector<double> c(g.size());
    for (int k = 0; k < nz; ++k)
      for (int i = 0; i < nx; ++i)
        c[g.index(i, k)] = 0.5 + 0.4 * std::tanh((g.z(k) / H - 0.5) * 6) * (0.8 + 0.2 * std::cos(12 * std::numbers::pi * g.x(i) / W));
    FullBaseFlow full(g, m, MuOfI{}, pk);
    BaseFlowState s1, s2, s3;
    full.compute(c, s1);
    const auto cold = full.report();
    full.compute(c, s2);  // bitwise the same c: cached
    EXPECT_EQ(full.report().cached, 1);
    EXPECT_EQ(full.report().solves, cold.solves);
    EXPECT_EQ(s1.v, s2.v);
    // A small change of c (one explicit stage): warm start from the previous v.
    const int reps = 10;
    double t = 0;
    int its = 0;
    for (int r = 0; r < reps; ++r) {
      for (size_t j = 0; j < c.size(); ++j) c[j] = std::clamp(c[j] + 1e-3 * std::sin(0.37 * j + r), 0.0, 1.0);
      full.compute(c, s3);
      t += full.report().seconds;
      its += full.report().newton_iterations;
      EXPECT_LE(full.report().newton_iterations, 4);
      EXPECT_FALSE(full.report().retried);
    }
    std::printf("[cost] %dx%d: cold %d Newton iterations %.2f ms; warm mean %.1f iterations %.2f ms per compute\n", nx,
                nz, cold.newton_iterations, 1e3 * cold.seconds, static_cast<double>(its) / reps, 1e3 * t / reps);
    EXPECT_LT(cold.newton_iterations, 20);
  }
}

TEST(FullBaseFlow, NewtonFailureIsARunErrorAndNeverANaN) {
  const Material m = study_material();
  const double H = 20 * m.d_small, W = 200 * m.d_small;
  Grid g{32, 8, W, H};
  FullBaseFlowOptions o;
  o.petsc_args = {"-base_snes_max_it", "1"};  // one Newton step cannot reach the tolerance from the column guess
  FullBaseFlow full(g, m, MuOfI{}, Packing{}, 0.5, o);
  BaseFlowState s;
  try {
    full.compute(band(g, 0.1 * W), s);
    FAIL() << "expected RunError";
  } catch (const granrt::RunError& e) {
    const std::string w = e.what();
    EXPECT_NE(w.find("Newton did not converge"), std::string::npos) << w;
    EXPECT_NE(w.find("-base_"), std::string::npos) << w;
  }
  EXPECT_TRUE(s.v.empty());  // nothing half-written
  std::vector<double> c(g.size(), 0.5);
  c[3] = std::nan("");
  EXPECT_THROW(full.compute(c, s), granrt::RunError);
  FullBaseFlowOptions bad;
  bad.gammadot_min_factor = 0.0;
  EXPECT_THROW(FullBaseFlow(g, m, MuOfI{}, Packing{}, 0.5, bad), granrt::InputError);
  EXPECT_THROW(FullBaseFlow(g, study_material(20.0), MuOfI{}, Packing{}), granrt::InputError);
}

TEST(FullBaseFlow, GammadotRegularisationChangesTheSurfaceSpeedAsEstimated) {
  // base_flow/full_base_flow.hpp: delta v(H) / v(H) ~ 6 gammadot_min^2 int dz / gammadot / v(H), 6e-6 at factor 1e-4
  const Material m = study_material();
  const double H = 20 * m.d_small;
  Grid g{2, 64, H, H};
  const std::vector<double> c(g.size(), 0.0);
  double vtop[3];
  const double factors[3] = {1e-6, 1e-4, 1e-3};
  for (int q = 0; q < 3; ++q) {
    FullBaseFlowOptions o;
    o.gammadot_min_factor = factors[q];
    FullBaseFlow full(g, m, MuOfI{}, Packing{}, 0.5, o);
    BaseFlowState s;
    full.compute(c, s);
    vtop[q] = s.v_face[static_cast<size_t>(g.nx) * g.nz];
  }
  const double d4 = vtop[1] / vtop[0] - 1, d3 = vtop[2] / vtop[0] - 1;
  std::printf("[regularisation] relative change of v(H) vs factor 1e-6: 1e-4 %.2e, 1e-3 %.2e\n", d4, d3);
  // Softer, not stiffer: eta = mu p / G < mu p / |grad v|, so the layer shears faster; quadratic in gammadot_min.
  EXPECT_GT(d4, 0.0);
  EXPECT_LT(d4, 1e-5);
  EXPECT_NEAR(d3 / d4, 100.0, 20.0);
}

TEST(FullBaseFlow, CaseSelectsItAndTheCliRunsIt) {
  granrt::Case c;
  const CalibrationFile cal = load_calibration("default");
  c.set("continuum.base_flow", std::string("full"));
  Grid g{8, 10, c.length_m("geometry.W"), c.length_m("geometry.H")};
  auto bf = make_base_flow(c, cal, g);
  EXPECT_EQ(bf->name(), "full");
  // The flagship case for 2 s with the full base flow: runs, and the summary says "full".
  const auto out = continuum_cli::scratch("granrt-full-base-flow");
  std::filesystem::remove_all(out);
  const std::string cs = std::string(GRANRT_SOURCE_DIR) + "/cases/self_induced_H20_R1.5.toml";
  ASSERT_EQ(continuum_cli::run_granrt("'" + cs + "' --out '" + out.string() +
                                      "' --set run.t_end=2 --set continuum.base_flow=full"),
            0);
  std::ifstream in(out / "summary.json");
  std::stringstream ss;
  ss << in.rdbuf();
  EXPECT_NE(ss.str().find("\"base_flow\": \"full\""), std::string::npos) << ss.str().substr(0, 2000);
  // PETSc options after `--` reach the base-flow SNES (prefix -base_): one Newton step is too few -> exit 1.
  // (run_granrt appends --quiet --force, which land after `--` here: use a fresh directory.)
  std::filesystem::remove_all(out);
  EXPECT_EQ(continuum_cli::run_granrt("'" + cs + "' --out '" + out.string() +
                                      "' --set run.t_end=1 --set continuum.base_flow=full -- -base_snes_max_it 1"),
            1);
  std::filesystem::remove_all(out);
}

// A strongly heterogeneous composition, like the grains' noise of a 10 d long box (cell c
// uniform in [0.05, 0.95]): Newton from the column solution of c stalls past its 50 iterations;
// the continuation from the laterally averaged c (retried) reaches the same solution as a
// Newton allowed 400 iterations, to its tolerance, and the residual meets the tolerance.
TEST(FullBaseFlow, HeterogeneousCompositionConvergesByContinuation) {
  const Material m = study_material();
  const double H = 20 * m.d_small, W = 80 * m.d_small;
  Grid g{64, 16, W, H};
  std::vector<double> c(g.size());
  uint64_t state = 12345;
  for (auto& x : c) {  // a fixed LCG: the test does not depend on a library's random engine
    state = state * 6364136223846793005ULL + 1442695040888963407ULL;
    x = 0.05 + 0.9 * static_cast<double>(state >> 11) / 9007199254740992.0;
  }
  Packing pk;
  FullBaseFlow full(g, m, MuOfI{}, pk);
  BaseFlowState s;
  ASSERT_NO_THROW(full.compute(c, s));
  const FullBaseFlowReport rep = full.report();
  std::printf("[heterogeneous] retried %d, last Newton %d, total %ld in %ld solves, residual %.2e\n", rep.retried,
              rep.newton_iterations, rep.total_newton_iterations, rep.solves, rep.residual);
  EXPECT_TRUE(rep.retried);  // the plain cold start did not converge in 50 iterations
  EXPECT_LE(rep.residual, FullBaseFlowOptions{}.atol);
  FullBaseFlowOptions patient;
  patient.max_iterations = 400;
  FullBaseFlow slow(g, m, MuOfI{}, pk, 0.5, patient);
  BaseFlowState s2;
  ASSERT_NO_THROW(slow.compute(c, s2));
  EXPECT_FALSE(slow.report().retried);
  const double vmax = *std::max_element(s2.v.begin(), s2.v.end());
  EXPECT_LT(max_abs_diff(s.v, s2.v), 1e-6 * vmax);
  for (double v : s.v) ASSERT_TRUE(std::isfinite(v));
}
