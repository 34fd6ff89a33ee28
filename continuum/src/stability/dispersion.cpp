// sigma(k) scan and refined maximum (see dispersion.hpp).
#include "granrt/continuum/stability/dispersion.hpp"

#include <cmath>
#include <numbers>
#include <sstream>

#include "granrt/errors.hpp"

namespace granrt::continuum::stability {

void DispersionSettings::validate() const {
  std::ostringstream os;
  if (!(lambda_min_over_H > 0) || !(lambda_max_over_H > 0) || !(lambda_min_over_H <= lambda_max_over_H)) {
    os << "stability.lambda_min = " << lambda_min_over_H << " H and stability.lambda_max = " << lambda_max_over_H
       << " H: need 0 < lambda_min <= lambda_max";
    throw InputError(os.str());
  }
  if (n_k < 1 || (n_k < 2 && lambda_min_over_H != lambda_max_over_H)) {
    os << "stability.n_k = " << n_k << ": need at least 2 wavenumbers for a range (1 when lambda_min = lambda_max)";
    throw InputError(os.str());
  }
  if (lambda_min_over_H == lambda_max_over_H && n_k != 1) {
    os << "stability.lambda_min = stability.lambda_max = " << lambda_min_over_H << " H: set stability.n_k = 1";
    throw InputError(os.str());
  }
  if (!(k_tolerance > 0 && k_tolerance <= 0.1)) {
    os << "stability.k_tolerance = " << k_tolerance << ": need 0 < k_tolerance <= 0.1";
    throw InputError(os.str());
  }
}

Dispersion dispersion(const PerturbationOperator& op, const DispersionSettings& s, double H) {
  s.validate();
  Dispersion d;
  const int n = s.n_k;
  for (int j = 0; j < n; ++j) {
    const double f = n == 1 ? 0.0 : static_cast<double>(j) / (n - 1);
    const double lam = s.lambda_max_over_H * std::pow(s.lambda_min_over_H / s.lambda_max_over_H, f) * H;
    const double k = 2 * std::numbers::pi / lam;
    const auto sg = op.leading_growth_rate(k);
    d.k.push_back(k);
    d.sigma.push_back(sg.real());
    d.sigma_imag.push_back(sg.imag());
    ++d.evaluations;
  }
  size_t best = 0;
  for (size_t j = 1; j < d.k.size(); ++j)
    if (d.sigma[j] > d.sigma[best]) best = j;
  d.k_max = d.k[best];
  d.sigma_max = d.sigma[best];
  d.sigma_max_imag = d.sigma_imag[best];
  d.interior = n >= 3 && best > 0 && best + 1 < d.k.size();
  if (s.refine && d.interior) {
    // Golden section on u = ln k over [u_{best-1}, u_{best+1}].
    double a = std::log(d.k[best - 1]), b = std::log(d.k[best + 1]);
    const double g = 0.5 * (std::sqrt(5.0) - 1.0);
    double x1 = b - g * (b - a), x2 = a + g * (b - a);
    auto eval = [&](double u) {
      ++d.evaluations;
      const auto sg = op.leading_growth_rate(std::exp(u));
      if (sg.real() > d.sigma_max) {
        d.sigma_max = sg.real();
        d.sigma_max_imag = sg.imag();
        d.k_max = std::exp(u);
      }
      return sg.real();
    };
    double f1 = eval(x1), f2 = eval(x2);
    while (b - a > s.k_tolerance) {
      if (f1 > f2) {
        b = x2;
        x2 = x1;
        f2 = f1;
        x1 = b - g * (b - a);
        f1 = eval(x1);
      } else {
        a = x1;
        x1 = x2;
        f1 = f2;
        x2 = a + g * (b - a);
        f2 = eval(x2);
      }
    }
  }
  d.lambda_max_over_H = 2 * std::numbers::pi / (d.k_max * H);
  return d;
}

}  // namespace granrt::continuum::stability
