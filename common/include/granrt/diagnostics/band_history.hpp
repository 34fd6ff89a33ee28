#pragma once
// The history of the large-rich bands of a run (model.md §1, item 3: bands merge from time to
// time, each merge lowering SI and lengthening the wavelength), the same for DEM, LAMMPS and the
// continuum: the bands of the depth-averaged c_bar(x, t) (bands.hpp) tracked in time from the
// onset on, with their merge events and SI before and after each merge (summary.json "bands").
//
// Counted from the onset: the first c_bar whose lateral rms reaches diagnostics.onset_threshold.
// Before it the bands are those of the initial noise; a later dip below it does not erase them.
//
// Two ways of reading c_bar(x, t) (the rows of spacetime.hpp):
//   raw       every row as it is: the continuum, whose c_bar carries no grain noise;
//   windowed  the rows averaged over a window of width T around each row (windowed_bands.hpp):
//             DEM and LAMMPS, whose single rows carry the grains' noise, which would make the
//             tracker see bands split and join at every output. A band needs a cell where the
//             window mean departs from its mean by more than k times the noise of that mean;
//             the onset is the first window mean whose lateral rms reaches the threshold; the
//             time of a window is its members' mean time, and SI there is interpolated in the
//             time series. A merge is smeared over about T. The gap between two bands must
//             clear the noise too: two approaching bands read as one once the dip between them
//             is within k noise levels of the mean, so a merge is seen at or before the time the
//             noiseless rows would give (tests/common/test_band_history.cpp).
#include <optional>
#include <string>
#include <vector>

#include "granrt/diagnostics/bands.hpp"
#include "granrt/diagnostics/spacetime.hpp"
#include "granrt/diagnostics/window_mean.hpp"
#include "granrt/json.hpp"

namespace granrt {
class Case;
}

namespace granrt::diag {

/// The large-rich bands of c_bar once the onset has been seen (sets onset_seen when the lateral
/// rms of c_bar reaches threshold; empty before).
std::vector<Band> counted_bands(const std::vector<double>& c_bar, double W, double threshold, bool& onset_seen);

struct BandHistoryOptions {
  double onset_threshold = 0.1;  ///< lateral rms of c_bar (diagnostics.onset_threshold)
  bool windowed = false;         ///< window-average the rows (particle runs), see above
  NoiseWindow window;            ///< the windows when windowed
};

struct BandHistory {
  BandTracker tracker;             ///< from the onset on (its times are those of rows or windows)
  std::vector<Band> final_bands;   ///< large-rich bands of the last row or window (empty before the onset)
  double W = 0;
};

/// The options of a run: the diagnostics.onset_threshold of its case, and for the particle
/// solvers ("dem", "lammps") window means of the NoiseWindow defaults (5 s, k = 5; granrt compare's
/// --window default).
BandHistoryOptions band_history_options(const Case& c, const std::string& solver);

/// The bands of the space-time diagram st tracked from the onset on; t and si: the run's time
/// series (SI at the tracked times, for the merge events).
BandHistory band_history(const SpaceTime& st, const std::vector<double>& t, const std::vector<double>& si,
                         const BandHistoryOptions& opt);

/// summary.json "bands": final_count, final_wavelength_m, merge_count, births, deaths,
/// merge_times_s, merges [{time_s, previous_time_s, merged, count_before, count_after, si_before,
/// si_after}], counted_from ("rows" or "windows"), window_width_s (T, or null for rows).
Json band_history_json(const BandHistory& h, const BandHistoryOptions& opt);

/// bands.csv of a run directory: the band tracks, one line per band and time:
/// t_s,id,centre_m,width_m,amplitude,merged (merged = 1 on the first time of a band formed by a merge).
std::string band_tracks_csv(const BandHistory& h);

}  // namespace granrt::diag
