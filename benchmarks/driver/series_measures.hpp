#pragma once
// Scalar quantities of a time series (one column against t), the same for a granrt run's
// timeseries.csv and for a reference series (a DEM column's SI(t)): the benchmark driver applies
// one function to both, and the GoogleTests of the same cases use them too (docs/architecture.md,
// "How to add a benchmark").
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <stdexcept>
#include <vector>

namespace granrt::benchmarks {

struct Peak {
  double t = NAN, value = NAN;
  size_t index = 0;  ///< the largest sample of the peak (0: no interior maximum)
};

/// The first interior local maximum of v(t), refined by the parabola through the largest sample
/// and its two neighbours (for a smooth peak sampled much finer than its width the parabola's
/// error is far below the sampling interval). index 0: no maximum before the end.
inline Peak first_peak(const std::vector<double>& t, const std::vector<double>& v) {
  for (size_t j = 1; j + 1 < v.size(); ++j)
    if (v[j] >= v[j - 1] && v[j] >= v[j + 1]) {
      const double a = v[j - 1], b = v[j], c = v[j + 1], h = t[j] - t[j - 1];
      const double den = a - 2 * b + c;
      const double d = den != 0 ? 0.5 * (a - c) / den : 0.0;
      return {t[j] + d * h, b - 0.25 * (a - c) * d, j};
    }
  return {};
}

/// Least-squares slope of ln y(t): the growth rate of an exponential y = y0 exp(sigma t).
inline double log_slope(const std::vector<double>& t, const std::vector<double>& y) {
  double st = 0, sy = 0, stt = 0, sty = 0;
  for (size_t i = 0; i < t.size(); ++i) {
    if (!(y[i] > 0)) throw std::domain_error("log_slope: non-positive sample");
    const double l = std::log(y[i]);
    st += t[i], sy += l, stt += t[i] * t[i], sty += t[i] * l;
  }
  const double n = static_cast<double>(t.size());
  return (n * sty - st * sy) / (n * stt - st * st);
}

/// Mean of the last `fraction` of the samples (at least one): the plateau of a settled series.
inline double tail_mean(const std::vector<double>& v, double fraction) {
  const size_t n = std::max<size_t>(1, static_cast<size_t>(fraction * static_cast<double>(v.size())));
  double m = 0;
  for (size_t i = v.size() - n; i < v.size(); ++i) m += v[i] / static_cast<double>(n);
  return m;
}

/// Time at which v first reaches half-way from its first sample to `final_value` (linear
/// interpolation between samples); NaN if it never does.
inline double half_time(const std::vector<double>& t, const std::vector<double>& v, double final_value) {
  const double target = 0.5 * (v.front() + final_value);
  for (size_t i = 1; i < t.size(); ++i)
    if (v[i] >= target) return t[i - 1] + (t[i] - t[i - 1]) * (target - v[i - 1]) / (v[i] - v[i - 1]);
  return NAN;
}

}  // namespace granrt::benchmarks
