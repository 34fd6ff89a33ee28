// Weighted nonlinear least squares (see least_squares.hpp).
#include "granrt/calibration/least_squares.hpp"

#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

#include <unsupported/Eigen/LevenbergMarquardt>

namespace granrt::calibration {

namespace {

// Internal coordinates q: q_j = ln p_j for positive parameters, p_j otherwise.
Eigen::VectorXd to_p(const Eigen::VectorXd& q, const std::vector<bool>& pos) {
  Eigen::VectorXd p = q;
  for (int j = 0; j < q.size(); ++j)
    if (pos[static_cast<size_t>(j)]) p[j] = std::exp(q[j]);
  return p;
}

Eigen::VectorXd weighted_residual(const ModelFunction& f, const Eigen::VectorXd& p, const Eigen::VectorXd& y,
                                  const Eigen::VectorXd& sigma) {
  const Eigen::VectorXd m = f(p);
  if (m.size() != y.size()) throw std::logic_error("weighted_least_squares: model returned a wrong number of values");
  return ((y - m).array() / sigma.array()).matrix();
}

// J_ij = d r_i / d x_j by central differences around x (x = p or q).
template <class Map>
Eigen::MatrixXd jacobian(const Map& r_of, const Eigen::VectorXd& x, Eigen::Index n) {
  Eigen::MatrixXd J(n, x.size());
  for (int j = 0; j < x.size(); ++j) {
    const double h = 1e-6 * std::max(std::abs(x[j]), 1e-3);
    Eigen::VectorXd xp = x, xm = x;
    xp[j] += h;
    xm[j] -= h;
    J.col(j) = (r_of(xp) - r_of(xm)) / (2.0 * h);
  }
  return J;
}

bool finite(const Eigen::VectorXd& v) { return v.allFinite(); }

}  // namespace

double FitResult::aic() const { return n_points * std::log(std::max(chi2, 1e-300) / n_points) + 2.0 * n_parameters; }
double FitResult::aicc() const {
  const int d = n_points - n_parameters - 1;
  return d > 0 ? aic() + 2.0 * n_parameters * (n_parameters + 1) / d : std::numeric_limits<double>::infinity();
}
int FitResult::index(const std::string& name) const {
  for (size_t j = 0; j < names.size(); ++j)
    if (names[j] == name) return static_cast<int>(j);
  throw std::out_of_range("fit '" + what + "' has no parameter '" + name + "'");
}
double FitResult::value(const std::string& name) const { return values[index(name)]; }
double FitResult::std_error(const std::string& name) const { return std_errors[index(name)]; }
double FitResult::cov(const std::string& a, const std::string& b) const { return covariance(index(a), index(b)); }

FitResult weighted_least_squares(const std::string& what, const std::vector<std::string>& names,
                                 const Eigen::VectorXd& y, const Eigen::VectorXd& sigma, const ModelFunction& model,
                                 const Eigen::VectorXd& p0, const std::vector<bool>& positive_in,
                                 const LeastSquaresOptions& opt) {
  const int k = static_cast<int>(names.size());
  const int n = static_cast<int>(y.size());
  if (p0.size() != k) throw std::logic_error("weighted_least_squares: start vector and names differ in size");
  if (sigma.size() != n) throw std::logic_error("weighted_least_squares: y and sigma differ in size");
  std::vector<bool> pos = positive_in.empty() ? std::vector<bool>(static_cast<size_t>(k), false) : positive_in;
  auto reject = [&](const std::string& why) { throw FitRejected("fit '" + what + "' rejected: " + why); };
  std::string plist;
  for (const auto& s : names) plist += (plist.empty() ? "" : ", ") + s;
  const int min_points = opt.min_points > 0 ? opt.min_points : k + 1;
  if (n < min_points)
    reject(std::to_string(n) + " data point(s) for " + std::to_string(k) + " parameter(s) (" + plist + "); at least " +
           std::to_string(min_points) + " needed");
  if (!finite(y) || !finite(sigma)) reject("non-finite data or uncertainty");
  for (int i = 0; i < n; ++i)
    if (!(sigma[i] > 0)) reject("uncertainty of point " + std::to_string(i) + " is not > 0");
  for (int j = 0; j < k; ++j)
    if (pos[static_cast<size_t>(j)] && !(p0[j] > 0))
      throw std::logic_error("weighted_least_squares: positive parameter with start <= 0");

  auto r_of_q = [&](const Eigen::VectorXd& q) { return weighted_residual(model, to_p(q, pos), y, sigma); };
  Eigen::VectorXd q = p0;
  for (int j = 0; j < k; ++j)
    if (pos[static_cast<size_t>(j)]) q[j] = std::log(p0[j]);
  if (!finite(r_of_q(q))) reject("model is not finite at the starting point");
  // MINPACK's Levenberg–Marquardt on r(q) with our central-difference Jacobian; a trial step
  // where the model is not finite counts as a failed step (the trust region shrinks).
  struct Residuals : Eigen::DenseFunctor<double> {
    const decltype(r_of_q)& r_of;
    Residuals(const decltype(r_of_q)& f, int k, int n) : DenseFunctor(k, n), r_of(f) {}
    int operator()(const Eigen::VectorXd& x, Eigen::VectorXd& r) const { r = r_of(x); return 0; }
    int df(const Eigen::VectorXd& x, Eigen::MatrixXd& J) const { J = jacobian(r_of, x, values()); return 0; }
  } residuals(r_of_q, k, n);
  Eigen::LevenbergMarquardt<Residuals> lm(residuals);
  // It also stops where chi2 no longer falls beyond round-off: along a direction the data do
  // not constrain (a C_p running to infinity) that is before the sensitivity vanishes exactly.
  lm.setFtol(opt.tolerance);
  lm.setXtol(1e-10);
  lm.setMaxfev(opt.max_iterations);
  lm.minimize(q);
  const int it = static_cast<int>(lm.iterations());

  FitResult res;
  res.what = what;
  res.names = names;
  res.values = to_p(q, pos);
  res.n_points = n;
  res.n_parameters = k;
  res.iterations = it;
  auto r_of_p = [&](const Eigen::VectorXd& p) { return weighted_residual(model, p, y, sigma); };
  const Eigen::VectorXd rr = r_of_p(res.values);
  res.normalised_residuals = rr;
  res.residuals = (rr.array() * sigma.array()).matrix();
  res.chi2 = rr.squaredNorm();
  res.rms_residual = std::sqrt(res.residuals.squaredNorm() / n);
  res.residual_variance = n > k ? res.chi2 / (n - k) : std::numeric_limits<double>::quiet_NaN();
  const Eigen::MatrixXd Jp = jacobian(r_of_p, res.values, n);
  const Eigen::VectorXd norms = Jp.colwise().norm().transpose();
  for (int j = 0; j < k; ++j)
    if (!(norms[j] > 0) || !std::isfinite(norms[j]))
      reject("the data do not constrain parameter '" + names[static_cast<size_t>(j)] + "' (zero sensitivity)");
  Eigen::MatrixXd Jn = Jp;
  for (int j = 0; j < k; ++j) Jn.col(j) /= norms[j];
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(Jn, Eigen::ComputeThinV);
  const Eigen::VectorXd sv = svd.singularValues();
  res.condition_number = sv[sv.size() - 1] > 0 ? sv[0] / sv[sv.size() - 1] : std::numeric_limits<double>::infinity();
  if (!(res.condition_number <= opt.max_condition)) {
    std::ostringstream os;
    os << "ill-conditioned: condition number " << res.condition_number << " of the normalised Jacobian exceeds "
       << opt.max_condition << " (parameters " << plist
       << " are not separately determined by these data; widen the range covered)";
    reject(os.str());
  }
  // (J^T J)^-1 = D^-1 (Jn^T Jn)^-1 D^-1 with D = diag(norms), via the SVD of Jn.
  const Eigen::MatrixXd V = svd.matrixV();
  Eigen::MatrixXd inv = V * sv.array().square().inverse().matrix().asDiagonal() * V.transpose();
  for (int a = 0; a < k; ++a)
    for (int b = 0; b < k; ++b) inv(a, b) /= norms[a] * norms[b];
  const double s2 = opt.scale_by_residual_variance ? res.residual_variance : 1.0;
  res.covariance = s2 * inv;
  res.std_errors = res.covariance.diagonal().cwiseMax(0.0).cwiseSqrt();
  if (!finite(res.std_errors) || !finite(res.values)) reject("non-finite parameter or standard error");
  return res;
}

FitResult weighted_least_squares_multistart(const std::string& what, const std::vector<std::string>& names,
                                            const Eigen::VectorXd& y, const Eigen::VectorXd& sigma,
                                            const ModelFunction& model, const std::vector<Eigen::VectorXd>& starts,
                                            const std::vector<bool>& positive, const LeastSquaresOptions& opt) {
  bool have = false;
  FitResult best;
  std::string last;
  for (const auto& p0 : starts) {
    try {
      FitResult r = weighted_least_squares(what, names, y, sigma, model, p0, positive, opt);
      if (!have || r.chi2 < best.chi2) best = std::move(r);
      have = true;
    } catch (const FitRejected& e) {
      last = e.what();
    }
  }
  if (!have) throw FitRejected(last.empty() ? "fit '" + what + "' rejected: no starting point" : last);
  return best;
}

std::string describe(const FitResult& r) {
  std::ostringstream os;
  os.precision(5);
  os << r.what << ": ";
  for (size_t j = 0; j < r.names.size(); ++j)
    os << (j ? ", " : "") << r.names[j] << " = " << r.values[static_cast<int>(j)] << " +- "
       << r.std_errors[static_cast<int>(j)];
  os << " (n = " << r.n_points << ", chi2/dof = " << r.residual_variance << ", rms residual = " << r.rms_residual
     << ", cond = " << r.condition_number << ", AIC = " << r.aic() << ")";
  return os.str();
}

}  // namespace granrt::calibration
