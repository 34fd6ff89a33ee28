// phi(c) fit (see packing_fit.hpp).
#include "granrt/calibration/packing_fit.hpp"

#include <cmath>

namespace granrt::calibration {

continuum::Packing PackingFit::packing() const {
  return {fit.value("phi_small"), fit.value("phi_large"), fit.value("mix_excess")};
}

double PackingFit::rho_star(double c, double density_ratio) const {
  return packing().phi(c) * (1.0 - c + density_ratio * c);
}

PackingFit fit_packing(const std::vector<PackingPoint>& points, const LeastSquaresOptions& opt) {
  const int n = static_cast<int>(points.size());
  Eigen::VectorXd c(n), y(n), s(n);
  for (int i = 0; i < n; ++i) {
    c[i] = points[static_cast<size_t>(i)].c;
    y[i] = points[static_cast<size_t>(i)].phi;
    s[i] = points[static_cast<size_t>(i)].phi_err;
  }
  auto model = [&](const Eigen::VectorXd& q) -> Eigen::VectorXd {
    return (q[0] * (1.0 - c.array()) + q[1] * c.array() + 4.0 * q[2] * c.array() * (1.0 - c.array())).matrix();
  };
  Eigen::VectorXd p0(3);
  p0 << 0.6, 0.6, 0.0;
  PackingFit out;
  out.fit = weighted_least_squares("phi(c)", {"phi_small", "phi_large", "mix_excess"}, y, s, model, p0, {}, opt);
  out.c_min = n ? c.minCoeff() : 0;
  out.c_max = n ? c.maxCoeff() : 0;
  double ss = 0;
  int m = 0;
  for (const auto& p : points)
    if (p.rho_star > 0) {
      const double r = p.rho_star - out.rho_star(p.c, p.density_ratio);
      ss += r * r;
      ++m;
    }
  out.rho_star_rms_residual = m ? std::sqrt(ss / m) : 0.0;
  return out;
}

}  // namespace granrt::calibration
