// Column-wise mu(I) base flow: lithostatic pressure, Bagnold profile, secant viscosity.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "granrt/case.hpp"
#include "granrt/continuum/base_flow/base_flow.hpp"
#include "granrt/continuum/closures/calibration_file.hpp"
#include "granrt/continuum/transport/transport_coefficients.hpp"
#include "granrt/errors.hpp"

using namespace granrt::continuum;
using granrt::diag::Grid;

namespace {
Material study_material(double theta_deg) {
  Material m;  // d = 6 mm, rho_s = 1308, R_d = 2, R_rho = 1.5
  m.theta = theta_deg * std::numbers::pi / 180.0;
  return m;
}
}  // namespace

TEST(BaseFlow, UniformColumnReproducesBagnoldExactly) {
  const Material m = study_material(23.0);
  const double H = 20 * m.d_small;
  const Packing pk{0.60, 0.58, 0.01};
  for (double c0 : {0.0, 0.4, 1.0}) {
    Grid g{3, 40, 80 * m.d_small, H};
    ColumnBaseFlow bf(g, m, MuOfI{}, pk);
    BaseFlowState s;
    bf.compute(std::vector<double>(g.size(), c0), s);
    const double I = MuOfI{}.I_of_slope(m.theta), d = m.d_bar(c0), phi = pk.phi(c0);
    const double vsurf = bagnold_velocity(H, H, I, d, phi, m.g_normal());
    for (int i = 0; i < g.nx; ++i)
      for (int k = 0; k <= g.nz; ++k) {
        const double z = k * g.dz();
        // Piecewise-exact integration of sqrt(p): agreement to round-off, not to a truncation error.
        EXPECT_NEAR(s.v_face[i + g.nx * k], bagnold_velocity(z, H, I, d, phi, m.g_normal()), 1e-13 * vsurf);
        EXPECT_NEAR(s.p_face[i + g.nx * k], phi * m.rho_p(c0) * m.g_normal() * (H - z), 1e-12 * phi * m.rho_p(c0) * 9.81 * H);
        if (k < g.nz) {
          const double zc = g.z(k);
          EXPECT_NEAR(s.v[g.index(i, k)], bagnold_velocity(zc, H, I, d, phi, m.g_normal()), 1e-13 * vsurf);
          // I recovered from the fields: I = gammadot d_bar / sqrt(p / rho_p), mu(I) = tan(theta)
          const double Iloc = s.gammadot[g.index(i, k)] * d / std::sqrt(s.p[g.index(i, k)] / m.rho_p(c0));
          EXPECT_NEAR(Iloc, I, 1e-13);
          EXPECT_NEAR(MuOfI{}.mu(Iloc), std::tan(m.theta), 1e-13);
        }
      }
    // Surface speed of the study case (c = 0, theta = 23 deg, H = 20 d): sanity of magnitude.
    if (c0 == 0.0) {
      EXPECT_GT(vsurf, 0.1);
    }
  }
}

TEST(BaseFlow, ColumnsAreIndependentAndPressureIsTheOverburden) {
  const Material m = study_material(24.0);
  Grid g{4, 20, 1.0, 20 * m.d_small};
  const Packing pk{0.60, 0.60, 0.02};
  ColumnBaseFlow bf(g, m, MuOfI{}, pk);
  std::vector<double> c(g.size());
  for (int k = 0; k < g.nz; ++k)
    for (int i = 0; i < g.nx; ++i) c[g.index(i, k)] = i == 2 ? (k >= 10 ? 1.0 : 0.0) : 0.25 * i;
  BaseFlowState s;
  bf.compute(c, s);
  for (int i = 0; i < g.nx; ++i) {
    double weight = 0.0;
    for (int k = 0; k < g.nz; ++k) weight += pk.bulk_density(c[g.index(i, k)], m) * m.g_normal() * g.dz();
    EXPECT_NEAR(s.p_face[i], weight, 1e-12 * weight);  // base pressure = weight of the column
    // Single column computed alone gives the same numbers: no cross-talk.
    Grid g1{1, g.nz, 1.0, g.H};
    std::vector<double> c1(g.nz);
    for (int k = 0; k < g.nz; ++k) c1[k] = c[g.index(i, k)];
    ColumnBaseFlow bf1(g1, m, MuOfI{}, pk);
    BaseFlowState s1;
    bf1.compute(c1, s1);
    for (int k = 0; k < g.nz; ++k) EXPECT_DOUBLE_EQ(s.v[g.index(i, k)], s1.v[k]);
  }
  // Large grains on top of small (column 2) flow differently from a uniform column: the
  // profile depends on the local c(z).
  EXPECT_NE(s.v_face[2 + g.nx * g.nz], s.v_face[0 + g.nx * g.nz]);
}

TEST(BaseFlow, SecantViscosityIsRegularisedOnlyNearTheSurface) {
  const Material m = study_material(23.0);
  Grid g{1, 200, 1.0, 20 * m.d_small};
  const double ell = 0.5;
  ColumnBaseFlow bf(g, m, MuOfI{}, Packing{}, ell);
  BaseFlowState s;
  bf.compute(std::vector<double>(g.size(), 0.0), s);
  const double pmin = Packing{}.bulk_density(0.0, m) * m.g_normal() * ell * m.d_small;
  for (int k = 0; k < g.nz; ++k) {
    const double secant = std::tan(m.theta) * s.p[k] / s.gammadot[k];  // mu(I) p / gammadot
    EXPECT_GT(s.eta[k], 0.0);
    EXPECT_GE(s.eta[k], secant * (1 - 1e-14));  // p_eff >= p
    if (s.p[k] > 10 * pmin) {
      // eta / secant = (1 + (p_min/p)^2)^(1/4) <= 1 + (p_min/p)^2 / 4 <= 1 + 1/400
      EXPECT_NEAR(s.eta[k] / secant, 1.0, 0.25 * 0.01 + 1e-12);
    }
  }
  // At the surface the secant viscosity -> 0 like sqrt(p); the regularised one stays
  // at its p_min value: eta(top) >= tan(theta) d sqrt(rho_p p_min) / I.
  const double I = bf.I_theta();
  EXPECT_GE(s.eta[g.nz - 1], std::tan(m.theta) * m.d_small * std::sqrt(m.rho_small * pmin) / I * (1 - 1e-12));
}

TEST(BaseFlow, SlopeOutsideTheSteadyRangeIsAnInputError) {
  Grid g{1, 10, 1.0, 0.1};
  EXPECT_THROW(ColumnBaseFlow(g, study_material(20.0), MuOfI{}, Packing{}), granrt::InputError);
  EXPECT_THROW(ColumnBaseFlow(g, study_material(33.0), MuOfI{}, Packing{}), granrt::InputError);
  EXPECT_NO_THROW(ColumnBaseFlow(g, study_material(22.0), MuOfI{}, Packing{}));
}

TEST(BaseFlow, CaseSelectsTheColumnSolutionByDefault) {
  granrt::Case c;  // defaults: theta 23 deg, base_flow = "column"
  const CalibrationFile cal = load_calibration("default");
  Grid g{8, 10, c.length_m("geometry.W"), c.length_m("geometry.H")};
  auto bf = make_base_flow(c, cal, g);
  EXPECT_EQ(bf->name(), "column");
  c.set("continuum.base_flow", std::string("full"));  // FullBaseFlow: test_full_base_flow.cpp
  EXPECT_EQ(make_base_flow(c, cal, g)->name(), "full");
  const auto sw = ClosureCoefficients::Switches::from_case(c);
  EXPECT_TRUE(sw.segregation);
  EXPECT_TRUE(sw.diffusion);
  EXPECT_FALSE(sw.diffusivity_value.has_value());
}
