// The history of the large-rich bands of a run (band_history.hpp).
#include "granrt/diagnostics/band_history.hpp"

#include <algorithm>
#include <cmath>
#include <set>
#include <sstream>

#include "granrt/case.hpp"
#include "granrt/diagnostics/segregation.hpp"
#include "granrt/diagnostics/windowed_bands.hpp"

namespace granrt::diag {

std::vector<Band> counted_bands(const std::vector<double>& c_bar, double W, double threshold, bool& onset_seen) {
  onset_seen = onset_seen || lateral_rms(c_bar) >= threshold;
  if (!onset_seen) return {};
  return large_rich_bands(c_bar, W);
}

namespace {

// SI at time tt: the series value at that time, linearly interpolated between outputs; none
// outside the series.
std::optional<double> si_at(const std::vector<double>& t, const std::vector<double>& si, double tt) {
  if (t.empty() || t.size() != si.size()) return std::nullopt;
  const double tol = 1e-9 * std::max(1.0, std::abs(tt));
  if (tt < t.front() - tol || tt > t.back() + tol) return std::nullopt;
  const auto it = std::lower_bound(t.begin(), t.end(), tt - tol);
  const size_t j = static_cast<size_t>(it - t.begin());
  if (j >= t.size()) return si.back();
  if (std::abs(t[j] - tt) <= tol || j == 0) return si[j];
  const double a = (tt - t[j - 1]) / (t[j] - t[j - 1]);
  return (1.0 - a) * si[j - 1] + a * si[j];
}

}  // namespace

BandHistoryOptions band_history_options(const Case& c, const std::string& solver) {
  BandHistoryOptions o;
  o.onset_threshold = c.real("diagnostics.onset_threshold");
  o.windowed = solver == "dem" || solver == "lammps";
  return o;
}

BandHistory band_history(const SpaceTime& st, const std::vector<double>& t, const std::vector<double>& si,
                         const BandHistoryOptions& opt) {
  BandHistory h{BandTracker(st.W()), {}, st.W()};
  if (st.rows().empty()) return h;
  bool onset_seen = false;
  if (!opt.windowed) {
    for (size_t r = 0; r < st.rows().size(); ++r) {
      h.final_bands = counted_bands(st.rows()[r], st.W(), opt.onset_threshold, onset_seen);
      if (onset_seen) h.tracker.add_bands(st.times()[r], h.final_bands, si_at(t, si, st.times()[r]));
    }
    return h;
  }
  // A window of width T around every row (near the ends select_window shifts it inside the run,
  // where it repeats the one before: a repeat is skipped). Consecutive windows differ by one row,
  // so the bands move as little between them as between outputs, which the tracker's overlap
  // rule needs.
  std::vector<const std::vector<double>*> rows;
  for (const auto& r : st.rows()) rows.push_back(&r);
  WindowedBandOptions wo;
  wo.window = opt.window;
  std::vector<size_t> previous;
  for (double tc : st.times()) {
    const WindowedBandReport rep = windowed_bands(st.times(), rows, st.W(), tc, wo);
    if (rep.window.members == previous || !rep.noise_known) continue;
    previous = rep.window.members;
    onset_seen = onset_seen || lateral_rms(rep.c_bar_mean) >= opt.onset_threshold;
    if (!onset_seen) continue;
    h.final_bands = rep.large_rich;
    h.tracker.add_bands(rep.window.mean_time_s, rep.large_rich, si_at(t, si, rep.window.mean_time_s));
  }
  return h;
}

Json band_history_json(const BandHistory& h, const BandHistoryOptions& opt) {
  Json b = Json::object();
  b["counted_from"] = opt.windowed ? "windows" : "rows";
  b["window_width_s"] = opt.windowed ? Json(opt.window.width_s) : Json(nullptr);
  b["final_count"] = h.final_bands.size();
  b["final_wavelength_m"] = h.final_bands.empty() ? Json(nullptr) : Json(band_wavelength(h.final_bands, h.W));
  b["merge_count"] = h.tracker.merges().size();
  b["births"] = h.tracker.births();
  b["deaths"] = h.tracker.deaths();
  Json times = Json::array(), events = Json::array();
  for (const auto& e : h.tracker.merges()) {
    times.push_back(e.time_s);
    Json ev = Json::object();
    ev["time_s"] = e.time_s;
    ev["previous_time_s"] = e.previous_time_s;
    ev["merged"] = e.merged_ids.size();
    ev["count_before"] = e.count_before;
    ev["count_after"] = e.count_after;
    ev["si_before"] = e.si_before ? Json(*e.si_before) : Json(nullptr);
    ev["si_after"] = e.si_after ? Json(*e.si_after) : Json(nullptr);
    events.push_back(ev);
  }
  b["merge_times_s"] = times;
  b["merges"] = events;
  return b;
}

std::string band_tracks_csv(const BandHistory& h) {
  // The bands formed by a merge, by (time, id).
  std::set<std::pair<double, int>> merged;
  for (const auto& e : h.tracker.merges()) merged.insert({e.time_s, e.id});
  std::ostringstream os;
  os.precision(10);
  os << "t_s,id,centre_m,width_m,amplitude,merged\n";
  for (const auto& s : h.tracker.tracks())
    os << s.t_s << "," << s.id << "," << s.band.centre_m << "," << s.band.width_m << "," << s.band.amplitude << ","
       << (merged.count({s.t_s, s.id}) ? 1 : 0) << "\n";
  return os.str();
}

}  // namespace granrt::diag
