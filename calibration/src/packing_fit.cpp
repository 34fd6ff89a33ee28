// phi(c, I) fit (see packing_fit.hpp).
#include "granrt/calibration/packing_fit.hpp"
#include "granrt/mixture.hpp"

#include <cmath>

namespace granrt::calibration {

std::pair<double, double> PackingFit::coefficient(const std::string& name, double I) const {
  if (name == "mix_excess" || !dilatancy) return {fit.value(name), fit.std_error(name)};
  const double v = fit.value(name) + fit.value("phi_I") * I;
  const double var = fit.cov(name, name) + I * I * fit.cov("phi_I", "phi_I") + 2 * I * fit.cov(name, "phi_I");
  return {v, std::sqrt(std::max(var, 0.0))};
}

continuum::Packing PackingFit::packing(double I) const {
  return {coefficient("phi_small", I).first, coefficient("phi_large", I).first, fit.value("mix_excess")};
}

double PackingFit::rho_star(double c, double density_ratio, double I) const {
  return Mixture::reduced_density(c, packing(I).phi(c), density_ratio);
}

PackingFit fit_packing(const std::vector<PackingPoint>& points, const LeastSquaresOptions& opt) {
  const int n = static_cast<int>(points.size());
  Eigen::VectorXd c(n), I(n), y(n), s(n);
  for (int i = 0; i < n; ++i) {
    const auto& p = points[static_cast<size_t>(i)];
    c[i] = p.c;
    I[i] = p.I;
    y[i] = p.phi;
    s[i] = p.phi_err;
  }
  PackingFit out;
  out.c_min = n ? c.minCoeff() : 0;
  out.c_max = n ? c.maxCoeff() : 0;
  out.I_min = n ? I.minCoeff() : 0;
  out.I_max = n ? I.maxCoeff() : 0;
  out.dilatancy = n > 0 && out.I_max - out.I_min > 1e-9 * std::max(1.0, std::abs(out.I_max));
  auto model = [&](const Eigen::VectorXd& q) -> Eigen::VectorXd {
    Eigen::ArrayXd m = q[0] * (1.0 - c.array()) + q[1] * c.array() + 4.0 * q[2] * c.array() * (1.0 - c.array());
    if (q.size() > 3) m += q[3] * I.array();
    return m.matrix();
  };
  std::vector<std::string> names = {"phi_small", "phi_large", "mix_excess"};
  Eigen::VectorXd p0(out.dilatancy ? 4 : 3);
  p0.head(3) << 0.6, 0.6, 0.0;
  if (out.dilatancy) {
    names.push_back("phi_I");
    p0[3] = 0.0;
  }
  out.fit = weighted_least_squares("phi(c, I)", names, y, s, model, p0, {}, opt);
  double ss = 0;
  int m = 0;
  for (const auto& p : points)
    if (p.rho_star > 0) {
      const double r = p.rho_star - out.rho_star(p.c, p.density_ratio, p.I);
      ss += r * r;
      ++m;
    }
  out.rho_star_rms_residual = m ? std::sqrt(ss / m) : 0.0;
  return out;
}

}  // namespace granrt::calibration
