// summary.json: the same reduction of a run's time series for every solver.
#include "granrt/diagnostics/summary.hpp"

#include <algorithm>
#include <cmath>

#include "granrt/case.hpp"
#include "granrt/diagnostics/onset.hpp"
#include "granrt/diagnostics/segregation.hpp"
#include "granrt/diagnostics/band_history.hpp"
#include "granrt/diagnostics/spacetime.hpp"
#include "granrt/diagnostics/spectrum.hpp"
#include "granrt/version.hpp"

namespace granrt::diag {

Json build_summary(const SummaryInputs& in) {
  const Case& c = *in.the_case;
  const TimeSeries& ts = *in.series;
  Json j = Json::object();
  j["solver"] = in.solver;
  j["case"] = c.name;
  j["case_hash"] = c.hash({"run.", "title", "description"});
  j["granrt_version"] = std::string(kVersionString);
  j["seed"] = c.integer("initial.seed");
  j["interrupted"] = in.interrupted;
  const double H = c.length_m("geometry.H");
  const double fraction = c.real("diagnostics.final_window");
  const double threshold = c.real("diagnostics.onset_threshold");
  if (ts.rows() == 0) {
    j["t_end_s"] = nullptr;
    j["wall_time_s"] = in.wall_time_s;
    return j;
  }
  const auto t = ts.column("t");
  const auto si = ts.column("si");
  const auto A = ts.column("lateral_rms");
  j["t_end_s"] = t.back();
  j["si"]["initial"] = si.front();
  const size_t imax = static_cast<size_t>(std::max_element(si.begin(), si.end()) - si.begin());
  j["si"]["max"] = si[imax];
  j["si"]["t_max_s"] = t[imax];
  j["si"]["final"] = tail_mean(t, si, fraction);
  const auto onset = detect_onset(t, A, threshold);
  j["unstable"] = onset.has_value();
  j["onset_threshold"] = threshold;
  j["onset_time_s"] = onset ? Json(onset->time) : Json(nullptr);
  j["lateral_rms"]["max"] = *std::max_element(A.begin(), A.end());
  j["lateral_rms"]["final"] = tail_mean(t, A, fraction);

  // Wavelengths from the space-time diagram: at onset, and averaged over the final window
  // (only rows that carry lateral structure above the onset threshold count).
  Json wl_onset = nullptr, wl_final = nullptr;
  if (in.spacetime && in.spacetime->rows().size() > 0) {
    const auto& st = *in.spacetime;
    if (onset) {
      // The space-time row closest in time to the onset crossing.
      size_t best = 0;
      for (size_t r = 0; r < st.times().size(); ++r)
        if (std::abs(st.times()[r] - t[onset->index]) < std::abs(st.times()[best] - t[onset->index])) best = r;
      const auto m = dominant_mode(st.rows()[best], st.W());
      if (m.mode > 0) wl_onset = m.wavelength / H;
    }
    const double t0 = st.times().back() - fraction * (st.times().back() - st.times().front());
    double sum = 0;
    int n = 0;
    for (size_t r = 0; r < st.rows().size(); ++r) {
      if (st.times()[r] < t0 - 1e-12) continue;
      if (lateral_rms(st.rows()[r]) < threshold) continue;
      const auto m = dominant_mode(st.rows()[r], st.W());
      if (m.mode > 0) {
        sum += m.wavelength / H;
        ++n;
      }
    }
    if (n > 0) wl_final = sum / n;
  }
  j["wavelength_over_H"] = wl_onset;
  j["final_wavelength_over_H"] = wl_final;
  // The large-rich bands tracked from the onset, with their merges (band_history.hpp): particle
  // runs through window means, whose noise a band must clear.
  if (in.spacetime && !in.spacetime->rows().empty()) {
    const BandHistoryOptions bo = band_history_options(c, in.solver);
    j["bands"] = band_history_json(band_history(*in.spacetime, t, si, bo), bo);
  }

  Json v_mean = nullptr, ratio = nullptr;
  if (ts.has("mean_downslope_speed")) {
    const double v = tail_mean(t, ts.column("mean_downslope_speed"), fraction);
    v_mean = v;
    if (ts.has("max_transverse_speed") && v > 0) ratio = tail_mean(t, ts.column("max_transverse_speed"), fraction) / v;
  }
  j["max_transverse_speed_over_mean_downslope"] = ratio;
  j["mean_downslope_speed_m_s"] = v_mean;
  if (ts.has("vrms")) j["vrms"]["final_m_s"] = tail_mean(t, ts.column("vrms"), fraction);
  j["final_window_fraction"] = fraction;
  j["wall_time_s"] = in.wall_time_s;
  return j;
}

}  // namespace granrt::diag
