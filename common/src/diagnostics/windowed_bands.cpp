// Bands of the window-averaged c_bar above its noise (definitions in windowed_bands.hpp).
#include "granrt/diagnostics/windowed_bands.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace granrt::diag {

WindowedBandReport windowed_bands(const std::vector<double>& times_s, const std::vector<const std::vector<double>*>& c_bar,
                                  double W_m, double t_s, const WindowedBandOptions& opt) {
  if (c_bar.size() != times_s.size()) throw std::invalid_argument("windowed_bands: one c_bar row per time");
  WindowedBandReport rep;
  rep.window = select_window(times_s, t_s, opt.window.width_s);
  rep.rows = static_cast<int>(rep.window.members.size());
  if (rep.window.empty()) return rep;
  std::vector<const std::vector<double>*> rows;
  for (size_t j : rep.window.members) rows.push_back(c_bar[j]);
  const SampleMean m = sample_mean(rows);
  rep.c_bar_mean = m.mean;
  double s2 = 0, mean = 0;
  for (size_t i = 0; i < m.mean.size(); ++i) {
    s2 += m.standard_error[i] * m.standard_error[i];
    mean += m.mean[i];
  }
  const double nx = static_cast<double>(std::max<size_t>(1, m.mean.size()));
  rep.noise = std::sqrt(s2 / nx);
  mean /= nx;
  for (double c : m.mean) rep.max_deviation = std::max(rep.max_deviation, std::fabs(c - mean));
  rep.noise_known = rep.rows >= std::max(2, opt.window.min_snapshots);
  if (!rep.noise_known) return rep;
  BandOptions bo = opt.bands;
  bo.noise_floor = opt.window.noise_factor * rep.noise;
  rep.bands = find_bands(rep.c_bar_mean, W_m, bo);
  for (const auto& b : rep.bands)
    if (b.sense > 0) rep.large_rich.push_back(b);
  return rep;
}

}  // namespace granrt::diag
