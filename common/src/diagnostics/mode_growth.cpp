// Lateral mode amplitudes over time and their exponential growth (see mode_growth.hpp).
#include "granrt/diagnostics/mode_growth.hpp"

#include <algorithm>
#include <cmath>

#include "granrt/diagnostics/spectrum.hpp"

namespace granrt::diag {

std::vector<ModeSeries> mode_series(const SpaceTime& st, int m_max) {
  const int nx = static_cast<int>(st.nx());
  m_max = std::min(m_max, nx / 2);
  std::vector<ModeSeries> out(static_cast<size_t>(std::max(m_max, 0)));
  for (int m = 1; m <= m_max; ++m) {
    out[static_cast<size_t>(m - 1)].m = m;
    out[static_cast<size_t>(m - 1)].wavelength = st.W() / m;
  }
  for (size_t k = 0; k < st.times().size(); ++k) {
    const std::vector<double> amp = mode_amplitudes(st.rows()[k]);
    for (int m = 1; m <= m_max; ++m) {
      auto& s = out[static_cast<size_t>(m - 1)];
      s.t.push_back(st.times()[k]);
      s.amplitude.push_back(amp[static_cast<size_t>(m)]);
    }
  }
  return out;
}

namespace {
// Least-squares fit of ln a = ln a0 + rate t over the outputs [i0, i1).
GrowthFit fit_log_linear(const std::vector<double>& t, const std::vector<double>& a, size_t i0, size_t i1) {
  GrowthFit g;
  const int np = static_cast<int>(i1 - i0);
  if (np < 2) return g;
  double st = 0, sy = 0;
  for (size_t i = i0; i < i1; ++i) st += t[i], sy += std::log(a[i]);
  const double mt = st / np, my = sy / np;
  double stt = 0, sty = 0;
  for (size_t i = i0; i < i1; ++i) {
    stt += (t[i] - mt) * (t[i] - mt);
    sty += (t[i] - mt) * (std::log(a[i]) - my);
  }
  if (!(stt > 0)) return g;
  g.rate = sty / stt;
  if (np > 2) {
    double ss = 0;
    for (size_t i = i0; i < i1; ++i) ss += std::pow(std::log(a[i]) - my - g.rate * (t[i] - mt), 2);
    g.rate_err = std::sqrt(ss / (np - 2) / stt);
  }
  g.ok = true;
  g.t_begin = t[i0];
  g.t_end = t[i1 - 1];
  g.points = np;
  return g;
}
}  // namespace

GrowthFit exponential_growth(const std::vector<double>& t, const std::vector<double>& a, double a_lo, double a_hi) {
  const size_t n = std::min(t.size(), a.size());
  size_t i0 = 0;
  while (i0 < n && !(a[i0] >= a_lo)) ++i0;
  size_t i1 = i0;
  while (i1 < n && a[i1] <= a_hi && a[i1] > 0) ++i1;  // [i0, i1): the window
  return fit_log_linear(t, a, i0, i1);
}

std::vector<GrowthFit> windowed_growth(const std::vector<double>& t, const std::vector<double>& a,
                                       const std::vector<double>& centres, double window_s) {
  const size_t n = std::min(t.size(), a.size());
  std::vector<GrowthFit> out;
  for (double tc : centres) {
    size_t i0 = 0;
    while (i0 < n && t[i0] < tc - 0.5 * window_s - 1e-9) ++i0;
    size_t i1 = i0;
    bool positive = true;
    while (i1 < n && t[i1] <= tc + 0.5 * window_s + 1e-9) positive = positive && a[i1] > 0, ++i1;
    GrowthFit g = i1 - i0 >= 3 && positive ? fit_log_linear(t, a, i0, i1) : GrowthFit{};
    out.push_back(g);
  }
  return out;
}

}  // namespace granrt::diag
