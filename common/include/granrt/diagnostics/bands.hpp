#pragma once
// Concentration bands of the depth-averaged large-grain fraction c_bar(x) and their merging
// (model.md §1, item 3: bands merge from time to time, the wavelength grows, each merge lowers SI).
//
// c_bar is sampled at the nx cell centres x_i = (i + 1/2) W/nx of a periodic width W (the rows of
// spacetime.hpp). With the deviation d_i = c_bar_i - mean(c_bar):
//   a band is a maximal periodic run of cells of one sign of d: sense +1 (large-rich, d > 0) or
//   -1 (large-poor, d < 0). Noise is not allowed to split a band: cells with
//   |d| <= neutral_fraction * max|d| are neutral; a neutral run between cells of the same sign
//   joins that band, a neutral run between opposite signs holds their boundary. Boundaries sit at
//   the zero crossing of d (linear interpolation between cell centres; the one closest to the
//   middle of the neutral run). A band across x = 0 is one band.
//   centre_m = the middle of the band's interval, in [0, W); width_m = its length (the widths of
//   all bands add up to W); peak_m / amplitude = position and value of the largest |d| in it.
//   No bands when max|d| <= absolute_floor (uniform c_bar).
//   Measurement noise (noise_floor, e.g. k times the standard error of a time-averaged c_bar,
//   windowed_bands.hpp): cells with |d| <= noise_floor are neutral too, so a band needs at least
//   one cell where c_bar departs from its mean by more than the noise; no bands when
//   max|d| <= noise_floor. When only one sign clears the threshold (a narrow peak over a broad
//   shallow dip) the neutral cells are the other band: by the plain sign of d when the relative
//   threshold set it, as one band of the other sense per neutral gap when the noise floor set it
//   (the plain sign of d there is noise and would split it).
// wavelength = W / (number of large-rich bands), 0 without bands.
//
// Tracking (BandTracker): the large-rich bands at successive times. A band at the previous time
// continues into the band at the new time whose centre is nearest in the periodic distance
// min(|x1 - x2|, W - |x1 - x2|), provided that distance is at most half the sum of their widths
// (the intervals overlap); otherwise it vanished (a death). A new band with two or more
// predecessors is a merge event (reported at the new time, with the previous time, the ids of the
// merged bands, the band counts and SI before/after when given); it keeps the id of its nearest
// predecessor. A new band without predecessor is a birth (new id).
#include <cstddef>
#include <optional>
#include <vector>

namespace granrt::diag {

struct BandOptions {
  double neutral_fraction = 0.05;  ///< |d| at or below this x max|d| is neutral (see above)
  double absolute_floor = 1e-12;   ///< max|d| at or below this: no bands
  double noise_floor = 0;          ///< |d| at or below this is neutral; max|d| at or below it: no bands
};

struct Band {
  int sense = 0;         ///< +1 large-rich (c_bar above its mean), -1 large-poor
  double centre_m = 0;   ///< middle of the interval, [0, W)
  double width_m = 0;    ///< interval length
  double peak_m = 0;     ///< centre of the cell with the largest |c_bar - mean|
  double amplitude = 0;  ///< that largest |c_bar - mean| (concentration, dimensionless)
};

/// All bands of c_bar (both senses), ordered by centre.
std::vector<Band> find_bands(const std::vector<double>& c_bar, double W, const BandOptions& opt = {});

/// The large-rich bands only (sense +1), ordered by centre.
std::vector<Band> large_rich_bands(const std::vector<double>& c_bar, double W, const BandOptions& opt = {});

/// W / number of large-rich bands (0 when there are none).
double band_wavelength(const std::vector<Band>& large_rich, double W);

/// Periodic distance between two positions in a domain of width W.
double periodic_distance(double a, double b, double W);

struct MergeEvent {
  double time_s = 0;           ///< first time the merged band is seen
  double previous_time_s = 0;  ///< last time the separate bands were seen
  std::vector<int> merged_ids; ///< ids of the bands that merged (ascending)
  int id = 0;                  ///< id of the resulting band (that of its nearest predecessor)
  int count_before = 0, count_after = 0;  ///< large-rich band counts at the two times
  std::optional<double> si_before, si_after;
};

/// One tracked band at one time (BandTracker::tracks).
struct BandSample {
  double t_s = 0;
  int id = 0;
  Band band;
};

class BandTracker {
 public:
  explicit BandTracker(double W, BandOptions opt = {}) : W_(W), opt_(opt) {}
  /// Add the state at time t (times must increase); si: segregation index at t, if known.
  void add(double t, const std::vector<double>& c_bar, std::optional<double> si = std::nullopt);
  /// The same with the large-rich bands at t already found (e.g. above the noise of a window
  /// mean, windowed_bands.hpp); ordered by centre.
  void add_bands(double t, std::vector<Band> large_rich, std::optional<double> si = std::nullopt);

  const std::vector<double>& times() const { return t_; }
  const std::vector<int>& counts() const { return counts_; }            ///< large-rich bands per time
  const std::vector<double>& wavelengths() const { return lambda_; }   ///< W / count, 0 without bands
  const std::vector<MergeEvent>& merges() const { return merges_; }
  int births() const { return births_; }
  int deaths() const { return deaths_; }
  const std::vector<Band>& current() const { return bands_; }
  const std::vector<int>& current_ids() const { return ids_; }
  /// Every band at every time, with its id: the band tracks of the space-time diagram.
  const std::vector<BandSample>& tracks() const { return tracks_; }

 private:
  double W_;
  BandOptions opt_;
  std::vector<double> t_, lambda_;
  std::vector<int> counts_;
  std::vector<MergeEvent> merges_;
  std::vector<Band> bands_;
  std::vector<int> ids_;
  std::vector<BandSample> tracks_;
  std::optional<double> si_;
  int next_id_ = 0, births_ = 0, deaths_ = 0;
};

}  // namespace granrt::diag
