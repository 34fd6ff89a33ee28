// Transverse viscosity factor from a weak transverse forcing (viscosity_fit.hpp), on synthetic
// layer statistics of a model fluid whose transverse viscosity is exactly factor x secant:
//   downslope: Bagnold-like secant viscosity eta_s(z) = tau_yz / gammadot_y, tau_yz = rho g sin(theta) (z_s - z)
//   transverse: d/dz(factor eta_s du/dz) = -rho a_x(z), u(0) = 0, du/dz(z_s) = 0
// so u(z) = int_0^z tau_xz / (factor eta_s) dz'. Per-output noise on v_x, as the DEM's finite
// layers give. Checked: factor recovered within 4 stderr, Monte-Carlo spread vs reported stderr,
// and the rejections (too few layers, a response of the wrong sign, no forcing).
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "granrt/calibration/least_squares.hpp"
#include "granrt/calibration/viscosity_fit.hpp"
#include "granrt/errors.hpp"

using namespace granrt::calibration;

namespace {

constexpr double kD = 0.006, kRho = 1308.0, kPhi = 0.58, kG = 9.81, kTheta = 25.0 * std::numbers::pi / 180;
constexpr int kLayers = 25, kOut = 40;
constexpr double kH = 20 * kD;  // flow depth = free surface

struct Synthetic {
  DemRunData run;
  RunSamples samples;
};

// tau_xz(z) = int_z^H rho A sin(pi z'/2H) dz' = rho A (2H/pi) cos(pi z / 2H)
double tau_xz(double A, double z) { return kRho * kPhi * A * (2 * kH / std::numbers::pi) * std::cos(0.5 * std::numbers::pi * z / kH); }
// Secant viscosity of a Bagnold profile: gammadot ~ sqrt(H - z), tau ~ (H - z) -> eta ~ sqrt(H - z) (regularised at the top).
double eta_secant(double z) { return 8.0 * std::sqrt(std::max(kH - z, 0.0) / kH + 0.02); }
double gammadot_y(double z) { return kRho * kPhi * kG * std::sin(kTheta) * (kH - z) / eta_secant(z); }

Synthetic make(double factor, double A, double noise, std::mt19937_64& rng) {
  Synthetic s;
  s.run.dir = "synthetic";
  s.run.the_case = granrt::parse_case_text("[material]\nd_small = 0.006\n[geometry]\nH = 20\nW = 8\nL = 8\n");
  s.run.material.d_small = kD;
  s.run.material.rho_small = kRho;
  s.run.material.size_ratio = 1;
  s.run.material.density_ratio = 1;
  LayerHistory& L = s.run.layers;
  L.n_out = kOut;
  L.n_layers = kLayers;
  L.thickness = kH / kLayers;
  for (int j = 0; j < kLayers; ++j) L.z.push_back((j + 0.5) * L.thickness);
  for (int k = 0; k < kOut; ++k) L.t.push_back(0.25 * k), L.interval.push_back(k ? 0.25 : 0.0);
  // u(z) by fine quadrature of tau_xz / (factor eta_s).
  auto u = [&](double z) {
    const int n = 400;
    double sum = 0;
    for (int i = 0; i < n; ++i) {
      const double zi = (i + 0.5) * z / n;
      sum += tau_xz(A, zi) / (factor * eta_secant(zi));
    }
    return sum * z / n;
  };
  std::normal_distribution<double> N(0.0, 1.0);
  const double u_top = u(kH);
  for (const char* q : {"small/phi", "large/phi", "all/vx", "all/tau", "all/shear_rate"}) L.data[q].assign(kOut * kLayers, 0.0);
  for (int k = 0; k < kOut; ++k)
    for (int j = 0; j < kLayers; ++j) {
      const double z = L.z[j];
      const size_t i = static_cast<size_t>(k) * kLayers + j;
      L.data["small/phi"][i] = z < kH ? kPhi : 0.0;
      L.data["all/vx"][i] = (z < kH ? u(z) : u_top) + noise * u_top * N(rng);
      L.data["all/tau"][i] = kRho * kPhi * kG * std::sin(kTheta) * (kH - z);
      L.data["all/shear_rate"][i] = gammadot_y(z);
    }
  s.samples.window.steady = true;
  s.samples.window.k_begin = kOut / 2;
  s.samples.window.k_end = kOut;
  for (int j = 0; j < kLayers; ++j)
    if (L.z[j] >= 2 * kD && L.z[j] <= kH - 3 * kD) s.samples.core_layers.push_back(j);
  return s;
}

}  // namespace

TEST(ViscosityFit, RecoversTheFactorOfAModelFluid) {
  std::mt19937_64 rng(7);
  for (double truth : {0.5, 1.0, 1.7}) {
    const Synthetic s = make(truth, 0.1, 0.01, rng);
    const auto samples = viscosity_samples(s.run, s.samples, 0.1);
    const ViscosityFit f = fit_viscosity_factor(samples);
    std::printf("[viscosity] truth %.2f: factor %.4f +- %.4f (%zu layers, chi2/dof %.2f, eta_secant %.2f..%.2f Pa s)\n", truth,
                f.factor, f.factor_err, f.n, f.chi2_dof, f.eta_min, f.eta_max);
    // Discretisation of tau_xz (midpoint sum) and of du/dz (central differences): O(h^2) ~ 0.3 %.
    EXPECT_LT(std::fabs(f.factor - truth), 4 * f.factor_err + 0.005 * truth);
    EXPECT_GT(f.factor_err, 0);
  }
}

TEST(ViscosityFit, NoiseFreeDataGiveTheFactorToDiscretisationError) {
  std::mt19937_64 rng(1);
  // Without noise the block errors vanish; give the fit a tiny noise so errors are finite.
  const Synthetic s = make(1.0, 0.1, 1e-6, rng);
  const ViscosityFit f = fit_viscosity_factor(viscosity_samples(s.run, s.samples, 0.1));
  std::printf("[viscosity] noise-free: factor %.6f (discretisation error %.2e)\n", f.factor, f.factor - 1);
  EXPECT_NEAR(f.factor, 1.0, 0.005);
}

TEST(ViscosityFit, StandardErrorMatchesTheMonteCarloSpread) {
  std::mt19937_64 rng(11);
  std::vector<double> est, se;
  for (int trial = 0; trial < 60; ++trial) {
    const Synthetic s = make(1.0, 0.1, 0.02, rng);
    const ViscosityFit f = fit_viscosity_factor(viscosity_samples(s.run, s.samples, 0.1));
    est.push_back(f.factor);
    se.push_back(f.factor_err);
  }
  double m = 0, v = 0, mse = 0;
  for (double e : est) m += e / est.size();
  for (double e : est) v += (e - m) * (e - m) / (est.size() - 1);
  for (double e : se) mse += e / se.size();
  const double ratio = mse / std::sqrt(v);
  std::printf("[viscosity] MC: mean %.4f, spread %.4f, mean stderr %.4f (ratio %.2f)\n", m, std::sqrt(v), mse, ratio);
  EXPECT_GT(ratio, 0.5);
  EXPECT_LT(ratio, 2.0);
  EXPECT_LT(std::fabs(m - 1.0), 4 * std::sqrt(v / est.size()) + 0.005);
}

TEST(ViscosityFit, Rejections) {
  std::mt19937_64 rng(3);
  Synthetic s = make(1.0, 0.1, 0.01, rng);
  EXPECT_THROW(viscosity_samples(s.run, s.samples, 0.0), granrt::InputError);
  auto samples = viscosity_samples(s.run, s.samples, 0.1);
  EXPECT_THROW(fit_viscosity_factor({samples.begin(), samples.begin() + 2}), FitRejected);
  // Forcing of one sign, response of the other (lost in the noise).
  auto flipped = samples;
  flipped[3].gammadot_x = -flipped[3].gammadot_x;
  try {
    fit_viscosity_factor(flipped);
    FAIL() << "wrong-sign response accepted";
  } catch (const FitRejected& e) {
    EXPECT_NE(std::string(e.what()).find("does not follow the forcing"), std::string::npos) << e.what();
  }
}
