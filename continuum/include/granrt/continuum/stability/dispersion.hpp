#pragma once
// Dispersion relation sigma(k) of one frozen base state and its maximum.
//
// Scan: n_k wavenumbers k = 2 pi / lambda with lambda log-spaced from lambda_max down to
// lambda_min (units of H; so k increases along the scan). sigma = Re of the leading eigenvalue.
// Refinement (refine = true): golden-section search in log k on the bracket around the best
// scanned point until the bracket is below k_tolerance (relative), then the best point seen.
// If the maximum sits at an end of the scanned range, it is reported with interior = false
// (the fastest mode lies outside [lambda_min, lambda_max]: widen the range).
//   lambda_max/H = 2 pi / (k_max H).
// Cost: (n_k + ~log(1/k_tolerance)/0.48) leading-eigenvalue solves.
#include <vector>

#include "granrt/continuum/stability/perturbation_operator.hpp"

namespace granrt::continuum::stability {

struct DispersionSettings {
  double lambda_min_over_H = 0.25;
  double lambda_max_over_H = 10.0;
  int n_k = 64;
  bool refine = true;
  double k_tolerance = 1e-4;  ///< relative bracket width of the golden-section search
  /// InputError unless 0 < lambda_min < lambda_max, n_k >= 1 (n_k >= 2 when lambda_min != lambda_max), tolerance in (0, 0.1].
  void validate() const;
};

struct Dispersion {
  std::vector<double> k;            ///< scanned wavenumbers, 1/m (increasing)
  std::vector<double> sigma;        ///< Re sigma_leading(k), 1/s
  std::vector<double> sigma_imag;   ///< Im sigma_leading(k), 1/s
  double k_max = 0;                 ///< wavenumber of the fastest mode (refined), 1/m
  double sigma_max = 0;             ///< its growth rate, 1/s
  double sigma_max_imag = 0;
  double lambda_max_over_H = 0;     ///< 2 pi / (k_max H)
  bool interior = true;             ///< false: the maximum is at an end of the range
  int evaluations = 0;              ///< eigenvalue solves
};

Dispersion dispersion(const PerturbationOperator& op, const DispersionSettings& s, double H);

}  // namespace granrt::continuum::stability
