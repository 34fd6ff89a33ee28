// Time windows over sampled fields and their mean with standard error (definitions in window_mean.hpp).
#include "granrt/diagnostics/window_mean.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace granrt::diag {

TimeWindow select_window(const std::vector<double>& times_s, double t_s, double width_s) {
  TimeWindow win;
  if (times_s.empty() || !(width_s >= 0)) return win;
  const double first = times_s.front(), last = times_s.back(), half = 0.5 * width_s;
  if (t_s < first - half || t_s > last + half) return win;
  double lo = t_s - half, hi = t_s + half;
  if (last - first <= width_s) {
    lo = first;
    hi = last;
  } else if (lo < first) {
    hi += first - lo;
    lo = first;
  } else if (hi > last) {
    lo -= hi - last;
    hi = last;
  }
  // Output times are sums of float increments: allow a relative round-off at the edges.
  const double eps = 1e-9 * std::max({1.0, std::fabs(lo), std::fabs(hi)});
  double sum = 0;
  for (size_t j = 0; j < times_s.size(); ++j)
    if (times_s[j] >= lo - eps && times_s[j] <= hi + eps) {
      win.members.push_back(j);
      sum += times_s[j];
    }
  win.t_begin_s = lo;
  win.t_end_s = hi;
  if (!win.members.empty()) win.mean_time_s = sum / static_cast<double>(win.members.size());
  return win;
}

SampleMean sample_mean(const std::vector<const std::vector<double>*>& samples) {
  if (samples.empty()) throw std::invalid_argument("sample_mean: no samples");
  const size_t m = samples.front()->size();
  for (const auto* s : samples)
    if (s->size() != m) throw std::invalid_argument("sample_mean: samples of different lengths");
  SampleMean r;
  const size_t n = samples.size();
  r.samples = static_cast<int>(n);
  r.mean.assign(m, 0.0);
  r.standard_error.assign(m, 0.0);
  for (const auto* s : samples)
    for (size_t i = 0; i < m; ++i) r.mean[i] += (*s)[i];
  for (size_t i = 0; i < m; ++i) r.mean[i] /= static_cast<double>(n);
  if (n < 2) return r;
  for (const auto* s : samples)
    for (size_t i = 0; i < m; ++i) {
      const double d = (*s)[i] - r.mean[i];
      r.standard_error[i] += d * d;
    }
  for (size_t i = 0; i < m; ++i)
    r.standard_error[i] = std::sqrt(r.standard_error[i] / static_cast<double>(n - 1) / static_cast<double>(n));
  return r;
}

}  // namespace granrt::diag
