#pragma once
// Weighted nonlinear least squares (Levenberg–Marquardt), the engine of every
// calibration fit.
//
//   minimise  chi2(p) = sum_i r_i(p)^2,   r_i = (y_i - f_i(p)) / sigma_i
//
// Steps: Eigen's Levenberg–Marquardt (the MINPACK trust-region form, Moré 1978: the
// damping follows the step's agreement with the linear model, columns scaled by the
// norms of J). J = d r / d p by central differences. Parameters flagged `positive` are
// optimised as ln p (they cannot cross zero), the covariance is always reported for p itself.
//
// Statistics at the optimum (J evaluated in p):
//   s^2   = chi2 / (n - k)                       residual variance (reduced chi^2)
//   Cov   = s^2 (J^T J)^-1   (or (J^T J)^-1 with scale_by_residual_variance = false,
//                             when the sigma_i are trusted as absolute)
//   stderr_j = sqrt(Cov_jj)
//   cond  = condition number of J with unit-norm columns (invariant to parameter units)
//   AIC   = n ln(chi2 / n) + 2 k,   AICc = AIC + 2 k (k + 1) / (n - k - 1)
//
// Rejection (FitRejected, an InputError: exit 2, no calibration file written):
// fewer than k + 1 points (min_points), non-finite data or sigma <= 0, a Jacobian
// column identically zero (a parameter the data do not constrain), cond above
// max_condition, or a non-finite standard error.
#include <functional>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "granrt/errors.hpp"

namespace granrt::calibration {

/// A fit the data cannot support; the message names the fit and the reason.
class FitRejected : public InputError {
 public:
  explicit FitRejected(const std::string& what) : InputError(what) {}
};

struct LeastSquaresOptions {
  int max_iterations = 500;        ///< model evaluations of the iteration, at most
  double tolerance = 1e-12;        ///< relative reduction of chi2 that ends the iteration
  double max_condition = 1e7;      ///< of the column-normalised Jacobian
  int min_points = -1;             ///< -1: k + 1
  bool scale_by_residual_variance = true;
};

struct FitResult {
  std::string what;                        ///< name of the fit (messages, reports)
  std::vector<std::string> names;          ///< parameter names
  Eigen::VectorXd values, std_errors;
  Eigen::MatrixXd covariance;
  Eigen::VectorXd residuals;               ///< y - f(p) (data units)
  Eigen::VectorXd normalised_residuals;    ///< (y - f(p)) / sigma
  double chi2 = 0;                         ///< sum of squared normalised residuals
  int n_points = 0, n_parameters = 0;
  double residual_variance = 0;            ///< chi2 / (n - k)
  double rms_residual = 0;                 ///< sqrt(mean residual^2), data units
  double condition_number = 0;
  int iterations = 0;

  double aic() const;
  double aicc() const;
  /// Value / standard error of the parameter `name` (std::out_of_range if unknown).
  double value(const std::string& name) const;
  double std_error(const std::string& name) const;
  /// Covariance element between two named parameters.
  double cov(const std::string& a, const std::string& b) const;
  int index(const std::string& name) const;
};

/// Model: values f_i(p) at every data point, in data order.
using ModelFunction = std::function<Eigen::VectorXd(const Eigen::VectorXd& p)>;

/// Fit `model` to (y, sigma) from the start `p0`. `positive[j]` keeps p_j > 0
/// (p0_j must then be > 0). Throws FitRejected (see the header comment).
FitResult weighted_least_squares(const std::string& what, const std::vector<std::string>& names,
                                 const Eigen::VectorXd& y, const Eigen::VectorXd& sigma, const ModelFunction& model,
                                 const Eigen::VectorXd& p0, const std::vector<bool>& positive = {},
                                 const LeastSquaresOptions& opt = {});

/// The best of several starts (smallest chi2); rejections of single starts are
/// tolerated, the last reason is rethrown if every start fails.
FitResult weighted_least_squares_multistart(const std::string& what, const std::vector<std::string>& names,
                                            const Eigen::VectorXd& y, const Eigen::VectorXd& sigma,
                                            const ModelFunction& model, const std::vector<Eigen::VectorXd>& starts,
                                            const std::vector<bool>& positive = {},
                                            const LeastSquaresOptions& opt = {});

/// "mu_s = 0.3812 +- 0.0031, ..." and the fit statistics, one line.
std::string describe(const FitResult& r);

}  // namespace granrt::calibration
