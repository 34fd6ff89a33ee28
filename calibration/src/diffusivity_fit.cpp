// kappa from displacement variances (see diffusivity_fit.hpp).
#include "granrt/calibration/diffusivity_fit.hpp"

#include <algorithm>
#include <cmath>
#include <set>
#include <sstream>

namespace granrt::calibration {

KappaFit fit_kappa(const std::string& direction, const std::vector<DisplacementSample>& all, OffsetMode offset,
                   const LeastSquaresOptions& opt, double min_strain) {
  const std::string what = "kappa_" + direction;
  std::vector<DisplacementSample> samples;
  double s_lo = 1e300, s_hi = 0, tau_lo = 1e300, g_lo = 1e300;
  for (const auto& a : all) {
    const double strain = std::abs(a.gammadot) * a.lag;
    s_lo = std::min(s_lo, strain);
    s_hi = std::max(s_hi, strain);
    tau_lo = std::min(tau_lo, a.lag);
    if (strain >= min_strain)
      samples.push_back(a);
    else if (a.gammadot != 0.0)
      g_lo = std::min(g_lo, std::abs(a.gammadot));
  }
  if (!all.empty() && samples.empty() && s_hi > 0) {
    std::ostringstream os;
    os.precision(3);
    os << "fit '" << what << "' rejected: every sample is ballistic (gammadot tau in [" << s_lo << ", " << s_hi
       << "] < " << min_strain << "): the displacement lag (run.output_interval, " << tau_lo
       << " s) must reach a strain of " << min_strain << ", i.e. >= " << min_strain / g_lo << " s at gammadot = " << g_lo
       << " 1/s";
    throw FitRejected(os.str());
  }
  const int n = static_cast<int>(samples.size());
  Eigen::VectorXd X(n), y(n), s(n), rel(n);
  std::set<long long> lags;
  KappaFit out;
  out.direction = direction;
  out.dropped_ballistic = static_cast<int>(all.size() - samples.size());
  out.min_strain = 1e300;
  for (int i = 0; i < n; ++i) {
    const auto& a = samples[static_cast<size_t>(i)];
    if (!(a.d_bar > 0) || !(a.lag > 0))
      throw FitRejected("fit '" + what + "' rejected: sample at " + a.origin + " has lag or d_bar <= 0");
    if (!(a.dof >= 2))
      throw FitRejected("fit '" + what + "' rejected: sample at " + a.origin + " has fewer than 2 degrees of freedom");
    X[i] = 2.0 * std::abs(a.gammadot) * a.lag;
    y[i] = a.variance / (a.d_bar * a.d_bar);
    rel[i] = std::sqrt(2.0 / a.dof);
    s[i] = std::max(std::abs(y[i]), 1e-300) * rel[i];  // first pass: measured variance
    lags.insert(std::llround(a.lag * 1e9));
    out.min_strain = std::min(out.min_strain, X[i] / 2);
    out.max_strain = std::max(out.max_strain, X[i] / 2);
  }
  if (n == 0) out.min_strain = 0;
  out.distinct_lags = static_cast<int>(lags.size());
  if (n > 0 && !(X.maxCoeff() > 0)) throw FitRejected("fit '" + what + "' rejected: no shear in any sample (gammadot = 0)");
  bool with_b = offset == OffsetMode::always || (offset == OffsetMode::automatic && out.distinct_lags >= 2);
  if (offset == OffsetMode::always && out.distinct_lags < 2)
    throw FitRejected("fit '" + what + "' rejected: the ballistic offset needs at least two distinct lags (have " +
                      std::to_string(out.distinct_lags) + ")");
  LeastSquaresOptions o = opt;
  if (o.min_points < 0) o.min_points = with_b ? 4 : 3;
  auto model = [&](const Eigen::VectorXd& q) -> Eigen::VectorXd {
    Eigen::VectorXd m = q[0] * X;
    if (with_b) m.array() += q[1];
    return m;
  };
  const std::vector<std::string> names = with_b ? std::vector<std::string>{"kappa", "b"} : std::vector<std::string>{"kappa"};
  Eigen::VectorXd p0 = Eigen::VectorXd::Zero(with_b ? 2 : 1);
  p0[0] = 0.04;
  for (int pass = 0; pass < 4; ++pass) {
    out.fit = weighted_least_squares(what, names, y, s, model, p0, {}, o);
    p0 = out.fit.values;
    const Eigen::VectorXd m = model(out.fit.values);
    for (int i = 0; i < n; ++i) s[i] = std::max(std::abs(m[i]), 1e-12 * std::abs(y.maxCoeff())) * rel[i];
  }
  return out;
}

std::vector<KappaBin> kappa_by_c(const std::vector<DisplacementSample>& samples, double width, double min_strain) {
  const int nb = std::max(1, static_cast<int>(std::lround(1.0 / width)));
  std::vector<double> var(nb, 0), x(nb, 0), dof(nb, 0);
  for (const auto& a : samples) {
    if (a.c < 0 || !(std::abs(a.gammadot) * a.lag >= min_strain) || !(a.d_bar > 0)) continue;
    const int b = std::clamp(static_cast<int>(a.c * nb), 0, nb - 1);
    var[b] += a.variance * a.dof;
    x[b] += 2 * std::abs(a.gammadot) * a.lag * a.d_bar * a.d_bar * a.dof;
    dof[b] += a.dof;
  }
  std::vector<KappaBin> out;
  for (int b = 0; b < nb; ++b)
    if (x[b] > 0) out.push_back({b / static_cast<double>(nb), (b + 1) / static_cast<double>(nb), var[b] / x[b], dof[b]});
  return out;
}

FitResult msd_growth_rate(const std::vector<double>& lag, const std::vector<double>& msd,
                          const std::vector<double>& msd_err, const LeastSquaresOptions& opt) {
  const int n = static_cast<int>(lag.size());
  if (msd.size() != lag.size() || msd_err.size() != lag.size())
    throw std::logic_error("msd_growth_rate: lag, msd and msd_err differ in size");
  Eigen::VectorXd t(n), y(n), s(n);
  for (int i = 0; i < n; ++i) {
    t[i] = lag[static_cast<size_t>(i)];
    y[i] = msd[static_cast<size_t>(i)];
    s[i] = msd_err[static_cast<size_t>(i)];
  }
  // Scale to O(1) internally (D ~ 1e-6 m^2/s), report in SI.
  const double ts = n ? std::max(t.cwiseAbs().maxCoeff(), 1e-300) : 1.0;
  const double ys = n ? std::max(y.cwiseAbs().maxCoeff(), 1e-300) : 1.0;
  auto model = [&](const Eigen::VectorXd& q) -> Eigen::VectorXd { return (2.0 * q[0] * (t.array() / ts) + q[1]).matrix(); };
  Eigen::VectorXd p0(2);
  p0 << 0.5, 0.0;
  FitResult r = weighted_least_squares("MSD growth", {"D", "b"}, y / ys, s / ys, model, p0, {}, opt);
  const double fD = ys / ts, fb = ys;
  r.values[0] *= fD;
  r.values[1] *= fb;
  r.std_errors[0] *= fD;
  r.std_errors[1] *= fb;
  r.covariance(0, 0) *= fD * fD;
  r.covariance(1, 1) *= fb * fb;
  r.covariance(0, 1) *= fD * fb;
  r.covariance(1, 0) *= fD * fb;
  r.residuals *= ys;
  r.rms_residual *= ys;
  return r;
}

}  // namespace granrt::calibration
