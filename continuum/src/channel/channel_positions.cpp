// Downstream positions of the steady channel (see channel/channel_positions.hpp).
#include "granrt/continuum/channel/channel_positions.hpp"

#include <algorithm>
#include <stdexcept>

#include "granrt/diagnostics/bands.hpp"
#include "granrt/diagnostics/onset.hpp"
#include "granrt/diagnostics/segregation.hpp"

namespace granrt::continuum {

ChannelPositions channel_positions(const std::vector<double>& y, const std::vector<double>& si,
                                   const std::vector<std::vector<double>>& c_bar, double W, double onset_threshold) {
  if (y.empty() || si.size() != y.size() || c_bar.size() != y.size())
    throw std::logic_error("channel_positions: y, SI and c_bar need one entry per station");
  ChannelPositions p;
  p.si_inlet = si.front();
  const size_t imax = static_cast<size_t>(std::max_element(si.begin(), si.end()) - si.begin());
  p.si_plateau = si[imax];
  p.si_plateau_y_m = y[imax];
  p.si_plateau_reached = imax + 1 < si.size();
  if (p.si_plateau > p.si_inlet)
    if (const auto h = diag::detect_onset(y, si, p.si_inlet + 0.5 * (p.si_plateau - p.si_inlet))) p.segregation_y_m = h->time;

  std::vector<double> A(y.size());
  for (size_t s = 0; s < y.size(); ++s) A[s] = diag::lateral_rms(c_bar[s]);
  const auto onset = diag::detect_onset(y, A, onset_threshold);
  if (!onset) return p;
  p.onset_y_m = onset->time;
  p.onset_station = onset->index;

  // Track the large-rich bands from the onset station on; a station is quiet when adding it
  // changed nothing (no birth, death or merge).
  diag::BandTracker tracker(W);
  std::vector<bool> quiet;
  std::vector<int> counts;
  for (size_t s = onset->index; s < y.size(); ++s) {
    const int b0 = tracker.births(), d0 = tracker.deaths();
    const size_t m0 = tracker.merges().size();
    tracker.add(y[s], c_bar[s]);
    quiet.push_back(tracker.births() == b0 && tracker.deaths() == d0 && tracker.merges().size() == m0);
    counts.push_back(static_cast<int>(tracker.current().size()));
  }
  for (size_t r = 0; r + kBandPersistence < quiet.size(); ++r) {
    if (counts[r] == 0) continue;
    bool persists = true;
    for (size_t q = r + 1; q <= r + kBandPersistence; ++q) persists = persists && quiet[q];
    if (persists) {
      p.bands_y_m = y[onset->index + r];
      p.bands_count = counts[r];
      break;
    }
  }
  return p;
}

}  // namespace granrt::continuum
