#pragma once
// The three downstream positions of the steady channel (docs/channel.md), from the diagnostics
// sampled at the stations y_0 = 0 (inlet) < y_1 < ... < y_N = channel.length:
//
//   segregation  y_SI: first y where SI(y) reaches half-way from its inlet value to its plateau,
//                SI_inlet + (SI_plateau - SI_inlet) / 2 (= SI_plateau / 2 for a mixed inlet), with
//                SI_plateau = max_y SI (a mixed inlet segregates to a maximum of SI, which the
//                destabilisation then lowers). plateau_reached = the maximum lies before the last
//                station; if not, SI still rises at the outlet and y_SI is a lower bound.
//   onset        y_A: first y where the lateral rms A(y) of the depth-averaged c_bar(x) exceeds
//                diagnostics.onset_threshold.
//   bands        y_B: first station at or after the onset station with at least one large-rich band
//                of c_bar (diag::large_rich_bands) from which the tracked band set (diag::BandTracker)
//                goes through kBandPersistence further stations without a birth, death or merge: the
//                bands are carried downstream unchanged.
// Crossings are interpolated linearly between stations (diag::detect_onset). Every position is
// empty when it is not reached within the channel.
// Cost: O(stations nx). Reported in summary.json by `granrt channel` (channel/channel_run.hpp); tested on
// synthetic stations in tests/continuum/test_channel_positions.cpp.
#include <optional>
#include <vector>

namespace granrt::continuum {

/// Stations after y_B without band births, deaths or merges for the bands to count as established.
inline constexpr int kBandPersistence = 2;

struct ChannelPositions {
  double si_inlet = 0, si_plateau = 0;
  double si_plateau_y_m = 0;
  bool si_plateau_reached = false;
  std::optional<double> segregation_y_m;  ///< y_SI
  std::optional<double> onset_y_m;        ///< y_A
  std::optional<size_t> onset_station;    ///< first station with A >= threshold
  std::optional<double> bands_y_m;        ///< y_B
  int bands_count = 0;                    ///< large-rich bands at y_B
};

/// y (m), SI and c_bar rows at the stations (same length, y increasing); W the width (m).
ChannelPositions channel_positions(const std::vector<double>& y, const std::vector<double>& si,
                                   const std::vector<std::vector<double>>& c_bar, double W, double onset_threshold);

}  // namespace granrt::continuum
