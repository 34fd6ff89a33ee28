// Onset detection and tail averages over time series.
#include "granrt/diagnostics/onset.hpp"

#include <stdexcept>

namespace granrt::diag {

std::optional<Onset> detect_onset(const std::vector<double>& t, const std::vector<double>& A, double threshold) {
  if (t.size() != A.size()) throw std::invalid_argument("detect_onset: t and A differ in length");
  for (size_t j = 0; j < A.size(); ++j) {
    if (A[j] >= threshold) {
      Onset o;
      o.index = j;
      o.time = t[j];
      if (j > 0 && A[j] > A[j - 1]) {
        const double f = (threshold - A[j - 1]) / (A[j] - A[j - 1]);
        o.time = t[j - 1] + f * (t[j] - t[j - 1]);
      }
      return o;
    }
  }
  return std::nullopt;
}

double tail_mean(const std::vector<double>& t, const std::vector<double>& y, double fraction) {
  if (t.empty() || t.size() != y.size()) throw std::invalid_argument("tail_mean: empty or mismatched series");
  const double t0 = t.back() - fraction * (t.back() - t.front());
  double s = 0;
  size_t n = 0;
  for (size_t j = 0; j < t.size(); ++j)
    if (t[j] >= t0 - 1e-12 * (1 + std::abs(t0))) {
      s += y[j];
      ++n;
    }
  return n ? s / static_cast<double>(n) : y.back();
}

}  // namespace granrt::diag
