// Fourier amplitudes of a periodic signal (direct DFT: signals are ~10^2–10^3 samples,
// called once per output, so O(n^2) is cheaper than an FFT dependency).
#include "granrt/diagnostics/spectrum.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace granrt::diag {

std::vector<double> mode_amplitudes(const std::vector<double>& s) {
  const size_t n = s.size();
  std::vector<double> amp(n / 2 + 1, 0.0);
  if (n == 0) return amp;
  for (size_t m = 0; m <= n / 2; ++m) {
    double a = 0, b = 0;
    for (size_t j = 0; j < n; ++j) {
      const double ph = 2.0 * std::numbers::pi * static_cast<double>(m * j % n) / static_cast<double>(n);
      a += s[j] * std::cos(ph);
      b += s[j] * std::sin(ph);
    }
    // Normalise so that A cos(2 pi m x / W) has amplitude A (Nyquist and mean: no factor 2).
    const double norm = (m == 0 || (n % 2 == 0 && m == n / 2)) ? 1.0 / n : 2.0 / n;
    amp[m] = norm * std::hypot(a, b);
  }
  return amp;
}

DominantMode dominant_mode(const std::vector<double>& signal, double W) {
  DominantMode d;
  const auto amp = mode_amplitudes(signal);
  // Round-off leaves ~1e-17 amplitudes in a constant signal: those are not modes.
  double scale = 0;
  for (double v : signal) scale = std::max(scale, std::fabs(v));
  const double floor = 1e-12 * scale;
  for (size_t m = 1; m < amp.size(); ++m)
    if (amp[m] > floor && amp[m] > d.amplitude * (1 + 1e-12)) {
      d.amplitude = amp[m];
      d.mode = static_cast<int>(m);
    }
  if (d.mode > 0) d.wavelength = W / d.mode;
  return d;
}

}  // namespace granrt::diag
