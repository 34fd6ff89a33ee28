#pragma once
// Synthetic DEM run directories with known closures, in the layout of granrt dem
// (case.resolved.toml, timeseries.csv, data.h5 with /layers as documented in
// dem/layer_statistics.hpp), for the calibration tests.
//
// Physics of the synthetic flow (steady, uniform chute flow of depth H on slope theta):
//   p(z)        = phi rho_p g cos(theta) (H - z)             lithostatic
//   mu          = mu(I_theta) + noise_mu, I = I_theta = I(tan theta) of the true mu(I)
//   gammadot(z) = I sqrt(p / rho_p) / d_bar
//   phi(z)      = phi_true(c) + phi_1 I + noise
//   c(z)        = c_0 + c_slope (z / H - 1/2), clipped to [0.03, 0.97] (mixtures)
//   displacements over each output interval dt, per particle: a random walk of m substeps
//   with variance 2 D dt in x and z, D = kappa gammadot d_bar^2, plus the segregation drift
//   (large: w_s (1 - c), small: -w_s c; w_s from the true closure); the layer's mean and
//   mean square are computed from the particles, exactly as LayerStatistics does.
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <algorithm>
#include <random>
#include <string>
#include <vector>

#include "granrt/case.hpp"
#include "granrt/continuum/closures/mu_of_i.hpp"
#include "granrt/continuum/closures/packing.hpp"
#include "granrt/continuum/closures/segregation_velocity.hpp"
#include "granrt/continuum/closures/material.hpp"
#include "granrt/h5_file.hpp"
#include "granrt/timeseries.hpp"
#include "granrt/transverse_forcing.hpp"

namespace granrt::calibration::testing {

struct SyntheticTruth {
  continuum::MuOfI mu_of_i{0.38, 0.64, 0.3};
  continuum::Packing packing{0.59, 0.585, 0.012};
  double phi_1 = -0.2;
  double kappa_x = 0.03, kappa_z = 0.05;
  continuum::SegregationVelocity seg;  // default: fan, d_small, literature coefficients
  double noise_mu = 0.01, noise_phi = 0.003;
};

struct SyntheticRunSpec {
  std::vector<std::string> overrides;  ///< case overrides (slope, material, c)
  double c_slope = 0.0;
  int n_out = 41;
  double output_interval = 0.25;
  int particles_per_layer = 60;
  double speed_growth = 0.0;  ///< relative growth of the mean speed per second (0 = steady)
  /// The /layers attribute phi_method (empty: not written, as in files before it existed).
  std::string phi_method = "sphere_slab_overlap";
  unsigned seed = 1;
  double pure_c = 0.0;  ///< single-species runs: 0 = the small phase (phi_small), 1 = the large phase
  /// Transverse forcing (single-species runs): the case must carry dem.transverse_forcing = A
  /// (an override); all/vx is then the steady response of a fluid whose transverse viscosity is
  /// viscosity_factor x the secant mu(I) p / gammadot of the synthetic flow, plus noise
  /// vx_noise x the surface speed per layer and output.
  double viscosity_factor = 1.0;
  double vx_noise = 0.01;
  /// sigma_zz / p of the layers (an anisotropic stress: the DEM columns have ~1.07).
  double szz_over_p = 1.0;
  /// A drift that ages: before early_until_s (s) the species drift is early_factor x the law's
  /// (a column's transient segregates faster than its late state at the same local c, gammadot, p).
  double early_factor = 1.0;
  double early_until_s = 0.0;
};

inline void write_synthetic_run(const std::string& dir, Case cs, const SyntheticRunSpec& spec,
                                const SyntheticTruth& truth) {
  namespace fs = std::filesystem;
  fs::create_directories(dir);
  cs.name = fs::path(dir).filename().string();
  {
    std::ofstream(fs::path(dir) / "case.resolved.toml") << cs.to_toml();
  }
  const continuum::Material m = continuum::Material::from_case(cs);
  const bool single = std::abs(m.size_ratio - 1) < 1e-12 && std::abs(m.density_ratio - 1) < 1e-12;
  const double H = cs.length_m("geometry.H"), g = m.gravity, th = m.theta;
  const double c0 = cs.real("initial.large_fraction");
  const int nl = static_cast<int>(std::lround(1.25 * H / m.d_small));
  const double h = 1.25 * H / nl;
  std::mt19937_64 rng(spec.seed);
  std::normal_distribution<double> N01(0.0, 1.0);
  const double I = truth.mu_of_i.I_of_slope(th);
  const double U = 0.3;

  std::vector<double> t(static_cast<size_t>(spec.n_out)), interval(t.size()), z(static_cast<size_t>(nl));
  for (int j = 0; j < nl; ++j) z[static_cast<size_t>(j)] = (j + 0.5) * h;
  const size_t nn = t.size() * static_cast<size_t>(nl);
  std::map<std::string, std::vector<double>> L;
  for (const char* gname : {"small", "large", "all"})
    for (const char* q : {"count", "phi", "vx", "vy", "vz", "dx_mean", "dz_mean", "msd_x", "msd_z", "sxx", "syy", "szz",
                          "syz", "p", "tau", "shear_rate", "inertial_number"})
      L[std::string(gname) + "/" + q] = std::vector<double>(nn, 0.0);
  L["all/c"] = std::vector<double>(nn, 0.0);
  L["all/mu"] = std::vector<double>(nn, 0.0);
  const double dt = spec.output_interval;
  for (int k = 0; k < spec.n_out; ++k) {
    t[static_cast<size_t>(k)] = k * dt;
    interval[static_cast<size_t>(k)] = k ? dt : 0.0;
    for (int j = 0; j < nl; ++j) {
      const size_t idx = static_cast<size_t>(k) * static_cast<size_t>(nl) + static_cast<size_t>(j);
      const double zz = z[static_cast<size_t>(j)];
      if (zz > H) continue;  // above the free surface: empty
      // One species: the "small" group holds everything (c = 0 in the layer statistics).
      const double c = single ? 0.0 : std::clamp(c0 + spec.c_slope * (zz / H - 0.5), 0.03, 0.97);
      const double phi_true = single ? (spec.pure_c > 0.5 ? truth.packing.phi_large : truth.packing.phi_small)
                                     : truth.packing.phi(c);
      const double rho_p = single ? m.rho_small : m.rho_p(c);
      const double d_bar = single ? m.d_small : m.d_bar(c);
      const double phi = phi_true + truth.phi_1 * I + truth.noise_phi * N01(rng);
      const double p = phi * rho_p * g * std::cos(th) * (H - zz);
      const double gd = I * std::sqrt(p / rho_p) / d_bar;
      const double mu = truth.mu_of_i.mu(I) + truth.noise_mu * N01(rng);
      L["all/c"][idx] = c;
      L["all/phi"][idx] = phi;
      L["large/phi"][idx] = phi * c;
      L["small/phi"][idx] = phi * (1 - c);
      L["all/p"][idx] = p;
      L["all/szz"][idx] = spec.szz_over_p * p;  // 1: an isotropic stress, p = sigma_zz
      L["all/tau"][idx] = mu * p;
      L["all/mu"][idx] = mu;
      L["all/shear_rate"][idx] = gd;
      L["all/inertial_number"][idx] = I;
      // Particles: counts by solid volume share.
      const int n = spec.particles_per_layer;
      const int n_l = single ? 0 : std::max(2, static_cast<int>(std::lround(n * c / (c + (1 - c) * m.size_ratio * m.size_ratio * m.size_ratio))));
      const int n_s = single ? n : std::max(2, n - n_l);
      L["large/count"][idx] = n_l;
      L["small/count"][idx] = n_s;
      L["all/count"][idx] = n_l + n_s;
      if (k == 0) continue;
      const double ws = (single ? 0.0 : truth.seg.w_s(c, gd, p, m)) * (t[static_cast<size_t>(k)] <= spec.early_until_s + 1e-12 ? spec.early_factor : 1.0);
      const double Dx = truth.kappa_x * gd * d_bar * d_bar, Dz = truth.kappa_z * gd * d_bar * d_bar;
      const int sub = 8;
      double sum[3][2] = {{0, 0}, {0, 0}, {0, 0}}, sq[3][2] = {{0, 0}, {0, 0}, {0, 0}};
      for (int sp = 0; sp < 2; ++sp) {
        const int np = sp ? n_l : n_s;
        const double drift = sp ? ws * (1 - c) : -ws * c;
        for (int i = 0; i < np; ++i) {
          double dx = 0, dz = 0;
          for (int s = 0; s < sub; ++s) {
            dx += std::sqrt(2 * Dx * dt / sub) * N01(rng);
            dz += std::sqrt(2 * Dz * dt / sub) * N01(rng);
          }
          dz += drift * dt;
          sum[sp][0] += dx;
          sum[sp][1] += dz;
          sq[sp][0] += dx * dx;
          sq[sp][1] += dz * dz;
          sum[2][0] += dx;
          sum[2][1] += dz;
          sq[2][0] += dx * dx;
          sq[2][1] += dz * dz;
        }
      }
      const char* names[3] = {"small", "large", "all"};
      const int counts[3] = {n_s, n_l, n_s + n_l};
      for (int gidx = 0; gidx < 3; ++gidx) {
        if (counts[gidx] == 0) continue;
        const std::string gn = names[gidx];
        L[gn + "/dx_mean"][idx] = sum[gidx][0] / counts[gidx];
        L[gn + "/dz_mean"][idx] = sum[gidx][1] / counts[gidx];
        L[gn + "/msd_x"][idx] = sq[gidx][0] / counts[gidx];
        L[gn + "/msd_z"][idx] = sq[gidx][1] / counts[gidx];
      }
    }
  }
  if (const double A = cs.real("dem.transverse_forcing"); A != 0) {
    // u(z) = int_0^z tau_xz / (factor eta_secant) dz', tau_xz(z) = int_z^H rho a_x dz', with the
    // noise-free profiles of the loop above (uniform phase: rho = phi rho_p, eta_secant = mu(I) d_bar
    // sqrt(rho_p p) / I with p = rho g cos(theta) (H - z)). Midpoint quadrature on 4000 cells.
    const double phi_true = spec.pure_c > 0.5 ? truth.packing.phi_large : truth.packing.phi_small;
    const double phi = phi_true + truth.phi_1 * I, rho = phi * m.rho_small, mu = truth.mu_of_i.mu(I);
    // The layers with centres below H are filled (phi) over their whole thickness: the mass
    // that the forcing pushes ends at z_fill = the top of the last filled layer, not at H.
    int j_top = 0;
    for (int j = 0; j < nl; ++j)
      if (z[static_cast<size_t>(j)] <= H) j_top = j;
    const double z_fill = (j_top + 1) * h;
    const int nq = 4000;
    const double dzq = H / nq;
    std::vector<double> tau(nq + 1, 0.0), u(nq + 1, 0.0);  // at z_q = q dzq
    {
      double above = 0;  // int_H^z_fill rho a_x dz' (a_x = A above H)
      if (z_fill > H) above = rho * A * (z_fill - H);
      else above = -rho * A * (H - z_fill);  // first order: the last layer ends below H
      tau[nq] = above;
    }
    for (int q = nq - 1; q >= 0; --q)
      tau[q] = tau[q + 1] + rho * granrt::transverse_forcing_acceleration(A, (q + 0.5) * dzq, H) * dzq;
    for (int q = 0; q < nq; ++q) {
      const double zm = (q + 0.5) * dzq, p = rho * g * std::cos(th) * (H - zm);
      const double eta = mu * m.d_small * std::sqrt(m.rho_small * p) / I;
      u[q + 1] = u[q] + 0.5 * (tau[q] + tau[q + 1]) / (spec.viscosity_factor * eta) * dzq;
    }
    for (int k = 0; k < spec.n_out; ++k)
      for (int j = 0; j < nl; ++j) {
        const double zz = z[static_cast<size_t>(j)];
        const double uz = u[static_cast<size_t>(std::min(nq, static_cast<int>(std::lround(zz / dzq))))];
        L["all/vx"][static_cast<size_t>(k) * static_cast<size_t>(nl) + static_cast<size_t>(j)] =
            zz > H ? 0.0 : uz + spec.vx_noise * u[nq] * N01(rng);
      }
  }
  TimeSeries ts({"t", "si", "lateral_rms", "mean_downslope_speed"});
  for (int k = 0; k < spec.n_out; ++k) {
    const double tk = t[static_cast<size_t>(k)];
    ts.add_row({tk, 0.0, 0.0, U * (1.0 + spec.speed_growth * tk) * (1.0 + 1e-3 * N01(rng))});
  }
  {
    std::ofstream(fs::path(dir) / "timeseries.csv") << ts.csv();
  }
  H5File f((fs::path(dir) / "data.h5").string());
  f.write_attribute("/", "solver", std::string("dem"));
  f.write_attribute("/", "case_name", cs.name);
  f.write_attribute("/", "granrt_version", std::string("synthetic"));
  f.write("/grid/x", std::vector<double>{0.5}, {1});
  f.write_attribute("/grid", "W", cs.length_m("geometry.W"));
  f.write_attribute("/grid", "H", 1.25 * H);  // the field grid (fields/ snapshots, if a test writes them)
  f.write("/layers/t", t, {t.size()});
  f.write("/layers/interval_s", interval, {t.size()});
  f.write("/layers/z", z, {z.size()});
  f.write_attribute("/layers", "thickness_m", h);
  if (!spec.phi_method.empty()) f.write_attribute("/layers", "phi_method", spec.phi_method);
  for (const auto& [name, v] : L) f.write("/layers/" + name, v, {t.size(), static_cast<size_t>(nl)});
  f.close();
}

inline void write_synthetic_run(const std::string& dir, const SyntheticRunSpec& spec, const SyntheticTruth& truth) {
  write_synthetic_run(dir, parse_case_text("", "<synthetic>", spec.overrides), spec, truth);
}

}  // namespace granrt::calibration::testing
