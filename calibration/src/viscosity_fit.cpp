// Transverse effective viscosity from a weak transverse forcing (see viscosity_fit.hpp).
#include "granrt/calibration/viscosity_fit.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "granrt/calibration/least_squares.hpp"
#include "granrt/errors.hpp"
#include "granrt/transverse_forcing.hpp"

namespace granrt::calibration {

std::vector<ViscositySample> viscosity_samples(const DemRunData& run, const RunSamples& s, double A) {
  if (A == 0) throw InputError("DEM run '" + run.dir + "': no transverse forcing (dem.transverse_forcing = 0)");
  const LayerHistory& L = run.layers;
  if (!L.data.count("all/vx"))
    throw InputError("DEM run '" + run.dir + "': data.h5 has no /layers/all/vx (mean transverse velocity per layer), "
                     "which the transverse viscosity fit needs; rerun the forced case with this granrt");
  const size_t k0 = s.window.k_begin, k1 = s.window.k_end, nl = L.n_layers;
  const double h = L.thickness, H = run.the_case.length_m("geometry.H");
  auto series = [&](const std::string& gq, size_t j) {
    std::vector<double> v;
    for (size_t k = k0; k < k1; ++k) v.push_back(L.at(gq, k, j));
    return v;
  };
  // Time-averaged profiles over the steady window.
  std::vector<double> rho(nl), vx(nl), vx_se(nl);
  for (size_t j = 0; j < nl; ++j) {
    rho[j] = run.material.bulk_density(block_mean(series("small/phi", j)).first, block_mean(series("large/phi", j)).first);
    std::tie(vx[j], vx_se[j]) = block_mean(series("all/vx", j));
  }
  // tau_xz at layer centres: the forcing on the mass above (half of the own layer).
  std::vector<double> tau_xz(nl, 0.0);
  double above = 0;
  for (size_t j = nl; j-- > 0;) {
    const double f = rho[j] * transverse_forcing_acceleration(A, L.z[j], H) * h;  // Pa
    tau_xz[j] = above + 0.5 * f;
    above += f;
  }
  std::vector<ViscositySample> out;
  for (size_t j : s.core_layers) {
    if (j == 0 || j + 1 >= nl) continue;
    ViscositySample v;
    v.z = L.z[j];
    v.tau_xz = tau_xz[j];
    v.gammadot_x = (vx[j + 1] - vx[j - 1]) / (2 * h);
    v.gammadot_x_err = std::hypot(vx_se[j + 1], vx_se[j - 1]) / (2 * h);
    const auto [tau, tau_se] = block_mean(series("all/tau", j));
    const auto [gd, gd_se] = block_mean([&] {
      auto g = series("all/shear_rate", j);
      for (double& x : g) x = std::abs(x);
      return g;
    }());
    v.eta_x = v.tau_xz / v.gammadot_x;
    v.eta_secant = tau / gd;
    v.ratio = v.eta_x / v.eta_secant;
    // Relative errors add in quadrature; tau_xz is exact up to the phi noise (negligible:
    // an integral over many layers).
    v.eta_secant_rel_err = std::hypot(tau_se / tau, gd_se / gd);
    v.ratio_err = std::abs(v.ratio) * std::hypot(v.gammadot_x_err / v.gammadot_x, v.eta_secant_rel_err);
    v.origin = run.dir + " layer " + std::to_string(j);
    out.push_back(v);
  }
  return out;
}

ViscosityFit fit_viscosity_factor(const std::vector<ViscositySample>& samples) {
  if (samples.size() < 3) {
    std::ostringstream os;
    os << "viscosity factor fit rejected: " << samples.size()
       << " core layer(s) with a transverse forcing; at least 3 are needed (a deeper flow, or more forced runs)";
    throw FitRejected(os.str());
  }
  ViscosityFit f;
  f.z_min = f.eta_min = 1e300;
  f.z_max = f.eta_max = -1e300;
  for (const auto& s : samples) {
    if (!std::isfinite(s.ratio) || !std::isfinite(s.ratio_err) || !(s.gammadot_x_err > 0))
      throw FitRejected("viscosity factor fit rejected: non-finite ratio or error at " + s.origin);
    if (!(s.gammadot_x * s.tau_xz > 0)) {
      std::ostringstream os;
      os << "viscosity factor fit rejected: at " << s.origin << " the transverse shear rate " << s.gammadot_x
         << " 1/s does not follow the forcing (tau_xz = " << s.tau_xz
         << " Pa): the response is lost in the noise; raise dem.transverse_forcing or average longer";
      throw FitRejected(os.str());
    }
    f.z_min = std::min(f.z_min, s.z), f.z_max = std::max(f.z_max, s.z);
    f.eta_min = std::min(f.eta_min, s.eta_secant), f.eta_max = std::max(f.eta_max, s.eta_secant);
  }
  // Not a weighted mean of the ratios: their errors grow with the ratio itself, which biases
  // such a mean low (-1.6 % at 2 % velocity noise in the synthetic test). Instead the linear
  // model gammadot_x = b X, X = tau_xz / eta_secant, b = 1 / factor, fitted through the origin
  // with errors that do not depend on the measured value: sigma^2 = se(gammadot_x)^2 +
  // (b X rel)^2, rel = eta_secant_rel_err (2 passes for b).
  double b = 0, sxx = 0;
  for (const auto& s : samples) b += s.gammadot_x * (s.tau_xz / s.eta_secant), sxx += std::pow(s.tau_xz / s.eta_secant, 2);
  b /= sxx;
  double chi2 = 0;
  for (int pass = 0; pass < 2; ++pass) {
    double sxy = 0;
    sxx = 0;
    for (const auto& s : samples) {
      const double X = s.tau_xz / s.eta_secant;
      const double var = s.gammadot_x_err * s.gammadot_x_err + std::pow(b * X * s.eta_secant_rel_err, 2);
      sxy += X * s.gammadot_x / var;
      sxx += X * X / var;
    }
    b = sxy / sxx;
    chi2 = 0;
    for (const auto& s : samples) {
      const double X = s.tau_xz / s.eta_secant;
      const double var = s.gammadot_x_err * s.gammadot_x_err + std::pow(b * X * s.eta_secant_rel_err, 2);
      chi2 += std::pow(s.gammadot_x - b * X, 2) / var;
    }
  }
  f.n = samples.size();
  f.chi2_dof = chi2 / static_cast<double>(f.n - 1);
  const double b_err = std::sqrt(1.0 / sxx) * std::max(1.0, std::sqrt(f.chi2_dof));
  f.factor = 1.0 / b;
  f.factor_err = b_err / (b * b);
  f.samples = samples;
  return f;
}

}  // namespace granrt::calibration
