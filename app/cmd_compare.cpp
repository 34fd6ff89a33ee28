// granrt compare RUN_DIR...: the same diagnostics of several runs side by side.
//
// Step 1. Read every run (any mix of DEM, LAMMPS import, continuum, stability) with the shared
//         diagnostics (run_record.hpp); a missing or damaged file, a run written by another
//         granrt format (data.h5 without granrt_version, or another major.minor version) is bad
//         input naming the directory (exit 2).
// Step 2. "The same case" means the same physics: the resolved cases may differ only in keys
//         that do not change the physical problem (solver settings, run length, seed, title);
//         a continuum run started from another run's state is compared through that run.
//         Other differences are refused, naming the keys, unless --allow-different.
// Step 3. The output directory (--out; non-empty only with --force).
// Step 4. An unfinished run (last output before run.t_end) is marked incomplete in every table,
//         and every run is compared over the common time span, up to the earliest last output
//         of the unfinished runs: the "final" values, the SI peak, the bands and the matched
//         end time then mean the same times in every run (a DEM reference run still going beside
//         its continuum prediction).
// Step 5. Tables: compare.csv (one row per run), compare.md and compare.json (one row per
//         quantity; for every run after the first its value, the absolute and the relative
//         difference to the first run, the reference).
//         Mode growth (diagnostics/mode_growth.hpp): the amplitudes A_m(t) of the lateral modes
//         m = 1..6 of c_bar(x, t) of every run (modes.csv), and for each run its dominant mode at
//         its last output with the exponential growth rate fitted between twice its initial
//         amplitude (at least 1e-4) and the onset threshold (compare.md, compare.json).
//         Convection (compare_convection.hpp): at the reference's onset, SI peak and end, the
//         rolls of each run's transverse flow averaged over a window (--window, 5 s) of its field snapshots
//         and counted above 5 times the noise of that average (windowed_rolls.hpp), with the
//         bands of its windowed c_bar (windowed_bands.hpp) and the free surface over the bands
//         (free_surface.hpp: band dip and correlation with c_bar) and the convective flux of large
//         grains (convective_flux.hpp): rows in the quantity table, the full
//         reports under "convection" in compare.json, and rolls.csv along each run.
//         Bands (band_history.hpp): the large-rich bands at the end and their merges along each
//         run (counted in window means for DEM and LAMMPS), in the table and a section of compare.md.
// Step 6. Figures (scripts/plot_compare.py): SI(t) and A(t) overlaid, space-time diagrams side
//         by side on one colour scale, c(x, z) with transverse velocity at matched times (onset,
//         SI peak, end), horizontally averaged c(z) and rho*(z), windowed roll strength against
//         its noise along each run (rolls.csv); --time strain puts the
//         accumulated base strain on the time axes.
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <functional>
#include <iomanip>
#include <iostream>
#include <optional>
#include <sstream>

#include "commands.hpp"
#include "compare_convection.hpp"
#include "granrt/atomic_file.hpp"
#include "granrt/case.hpp"
#include "granrt/diagnostics/mode_growth.hpp"
#include "granrt/diagnostics/summary.hpp"
#include "granrt/errors.hpp"
#include "granrt/h5_file.hpp"
#include "granrt/run_directory.hpp"
#include "granrt/run_output.hpp"
#include "granrt/run_record.hpp"
#include "granrt/version.hpp"

namespace fs = std::filesystem;

namespace granrt::cmd {

namespace {

// Keys that do not change the physical case: how it is solved, for how long, with which seed.
const std::vector<std::string> kNotPhysics = {"run.",         "title",      "description",   "continuum.",
                                              "dem.",         "stability.", "diagnostics.",  "map.",
                                              "initial.seed", "initial.noise"};

// The compared quantities (summary.json keys), in table order.
struct Quantity {
  const char* key;
  const char* label;
};
const std::vector<Quantity> kQuantities = {
    {"onset_time_s", "onset time (s)"},
    {"wavelength_over_H", "wavelength at onset / H"},
    {"final_wavelength_over_H", "final wavelength / H"},
    {"si.max", "SI peak"},
    {"si.t_max_s", "time of SI peak (s)"},
    {"si.final", "final SI"},
    {"max_transverse_speed_over_mean_downslope", "max transverse / mean downslope speed (instantaneous; a DEM's is its grains' noise)"},
    {"mean_downslope_speed_m_s", "mean downslope speed (m/s)"},
    {"bands.final_count", "large-rich bands at the end, tracked from the onset (band_history.hpp)"},
    {"bands.merge_count", "band merges"},
};

std::string major_minor(const std::string& v) {
  const auto a = v.find('.');
  if (a == std::string::npos) return v;
  const auto b = v.find('.', a + 1);
  return v.substr(0, b);
}

std::string granrt_version_of(const std::string& dir) {
  H5File h5((fs::path(dir) / "data.h5").string(), H5File::Mode::Read);
  try {
    return h5.read_string_attribute("/", "granrt_version");
  } catch (const std::exception&) {
    throw InputError("run directory '" + dir +
                     "': data.h5 has no granrt_version attribute (written by an incompatible granrt); rerun or "
                     "`granrt analyze` it with this granrt");
  }
}

bool physics_key(const std::string& k) {
  for (const auto& p : kNotPhysics)
    if (k.rfind(p, 0) == 0) return false;
  return true;
}

// The physical keys in which two cases differ. A continuum run started from another run's state
// (initial.kind = "fields") has that run's initial state: its own initial.* keys only say where
// it started, and the run it started from must be the same physical case instead.
std::vector<std::string> physics_differences(const Case& a, const Case& b) {
  const bool a_fields = a.str("initial.kind") == "fields", b_fields = b.str("initial.kind") == "fields";
  std::vector<std::string> out;
  for (const auto& k : a.differing_keys(b))
    if (physics_key(k) && !((a_fields || b_fields) && k.rfind("initial.", 0) == 0)) out.push_back(k);
  for (const Case* f : {&a, &b}) {
    if (f->str("initial.kind") != "fields") continue;
    const Case& other = f == &a ? b : a;
    const std::string source_dir = fs::path(f->str("initial.fields_file")).parent_path().parent_path().string();
    const std::string source_toml = (fs::path(source_dir) / "case.resolved.toml").string();
    std::error_code ec;
    if (!fs::is_regular_file(source_toml, ec)) {
      out.push_back("initial.fields_file (its run " + source_dir + " is not readable)");
      continue;
    }
    const Case source = parse_case_text(read_file(source_toml), source_toml);
    const bool skip_initial = other.str("initial.kind") == "fields" || source.str("initial.kind") == "fields";
    for (const auto& k : source.differing_keys(other))
      if (physics_key(k) && !(skip_initial && k.rfind("initial.", 0) == 0))
        out.push_back(k + " (of the run initial.fields_file started from)");
  }
  return out;
}

std::string fmt_number(std::optional<double> v) {
  if (!v) return "—";
  std::ostringstream os;
  os << std::setprecision(4) << *v;
  return os.str();
}

std::string fmt_time(double t) {
  std::ostringstream os;
  os << std::setprecision(4) << t;
  return os.str();
}

// Rows of the convective state at each matched time: the same layout as the quantity rows
// (value per run, difference and relative difference to the reference); alternation is yes/no.
void add_convection_rows(std::ostringstream& md, Json& diffs, const std::vector<RunRecord>& runs,
                         const std::vector<RunConvection>& conv, const diag::NoiseWindow& window) {
  struct Row {
    std::string key, label;
    bool yes_no;
    std::function<std::optional<double>(const ConvectionAt&)> value;
  };
  auto rolls_known = [](const ConvectionAt& c) { return c.rolls.noise_known; };
  auto strongest = [](const ConvectionAt& c) -> const diag::Roll* {
    const int s = c.rolls.strongest_candidate();
    return s >= 0 ? &c.rolls.candidates[static_cast<size_t>(s)] : nullptr;
  };
  std::ostringstream k;
  k << window.noise_factor;
  const std::vector<Row> rows = {
      {"count", "rolls above " + k.str() + "× noise", false,
       [&](const ConvectionAt& c) { return rolls_known(c) ? std::optional<double>(c.rolls.rolls.count()) : std::nullopt; }},
      {"max_strength_m2_s", "max roll strength, absolute (m²/s)", false,
       [&](const ConvectionAt& c) { return rolls_known(c) ? std::optional<double>(c.rolls.rolls.max_strength_m2_s) : std::nullopt; }},
      {"noise_m2_s", "psi noise at the strongest roll or candidate (m²/s)", false,
       [&](const ConvectionAt& c) -> std::optional<double> {
         if (!rolls_known(c)) return std::nullopt;
         if (c.rolls.rolls.count()) return c.rolls.max_strength_noise_m2_s();
         const int s = c.rolls.strongest_candidate();
         if (s < 0) return std::nullopt;
         return c.rolls.candidate_noise_m2_s[static_cast<size_t>(s)];
       }},
      {"strongest_over_noise", "strongest candidate: abs(psi) / noise", false,
       [&](const ConvectionAt& c) -> std::optional<double> {
         const diag::Roll* r = strongest(c);
         if (!rolls_known(c) || !r) return std::nullopt;
         const double n = c.rolls.candidate_noise_m2_s[static_cast<size_t>(c.rolls.strongest_candidate())];
         if (!(n > 0)) return std::nullopt;
         return std::fabs(r->strength_m2_s) / n;
       }},
      {"alternating", "rolls alternate", true,
       [&](const ConvectionAt& c) { return rolls_known(c) ? std::optional<double>(c.rolls.rolls.alternating) : std::nullopt; }},
      // The transverse flow's strength from the window mean: a DEM's instantaneous maximum
      // (summary max_transverse_speed) is the grains' noise, not the rolls.
      {"flow_rms_m_s", "transverse flow of the window mean, rms over cells (m/s)", false,
       [&](const ConvectionAt& c) {
         return c.rolls.snapshots > 0 ? std::optional<double>(c.rolls.flow_rms_m_s) : std::nullopt;
       }},
      {"flow_standard_error_m_s", "its noise: standard error of the mean flow, rms over cells (m/s)", false,
       [&](const ConvectionAt& c) {
         return rolls_known(c) ? std::optional<double>(c.rolls.flow_standard_error_m_s) : std::nullopt;
       }},
      {"band_count", "large-rich bands of mean c_bar", false,
       [&](const ConvectionAt& c) {
         return c.bands.noise_known ? std::optional<double>(static_cast<double>(c.bands.large_rich.size())) : std::nullopt;
       }},
      {"surface_band_dip_m", "surface over large-rich bands minus over small-rich (m; < 0: dips)", false,
       [&](const ConvectionAt& c) {
         return c.surface.snapshots > 0 ? std::optional<double>(c.surface.band_dip_m) : std::nullopt;
       }},
      {"surface_band_dip_standard_error_m", "its standard error over the window's snapshots (m)", false,
       [&](const ConvectionAt& c) {
         return c.surface.noise_known ? std::optional<double>(c.surface.band_dip_standard_error_m) : std::nullopt;
       }},
      {"surface_correlation", "correlation of surface height with c_bar", false,
       [&](const ConvectionAt& c) {
         return c.surface.snapshots > 0 ? std::optional<double>(c.surface.correlation) : std::nullopt;
       }},
      {"convective_flux_m2_s", "convective flux of large grains, depth-integrated (m²/s; < 0: carried down)", false,
       [&](const ConvectionAt& c) {
         return c.flux.snapshots > 0 ? std::optional<double>(c.flux.integral_m2_s) : std::nullopt;
       }},
      {"convective_flux_standard_error_m2_s", "its standard error over the window's snapshots (m²/s)", false,
       [&](const ConvectionAt& c) {
         return c.flux.noise_known ? std::optional<double>(c.flux.integral_standard_error_m2_s) : std::nullopt;
       }},
      {"snapshots", "flow snapshots in the window", false,
       [&](const ConvectionAt& c) { return std::optional<double>(c.rolls.snapshots); }},
  };
  // The snapshot count shows the window actually used (shifted inside a run near its ends).
  auto show = [](const Row& row, std::optional<double> v, const ConvectionAt& c) {
    if (!v) return std::string("—");
    if (row.key == "snapshots" && c.rolls.snapshots > 0)
      return fmt_number(v) + " (" + fmt_time(c.rolls.window.t_begin_s) + "–" + fmt_time(c.rolls.window.t_end_s) + " s)";
    return row.yes_no ? std::string(*v > 0.5 ? "yes" : "no") : fmt_number(v);
  };
  for (size_t t = 0; t < conv[0].at.size(); ++t) {
    const MatchedTime& when = conv[0].at[t].when;
    for (const auto& row : rows) {
      const std::string key = "convection." + when.key + "." + row.key;
      const auto ref = row.value(conv[0].at[t]);
      md << "| " << row.label << ", " << when.label << " (t = " << fmt_time(when.t_s) << " s, window " << fmt_time(window.width_s)
         << " s) | " << show(row, ref, conv[0].at[t]) << " |";
      for (size_t j = 1; j < runs.size(); ++j) {
        const auto v = row.value(conv[j].at[t]);
        std::optional<double> d, rel;
        if (v && ref && !row.yes_no) d = *v - *ref;
        if (d && *ref != 0) rel = *d / std::abs(*ref);
        md << " " << show(row, v, conv[j].at[t]) << " | " << fmt_number(d) << " | "
           << (rel ? fmt_number(100.0 * *rel) + " %" : std::string("—")) << " |";
        Json e = Json::object();
        e["quantity"] = key;
        e["run"] = runs[j].dir;
        e["t_s"] = when.t_s;
        e["reference_value"] = row.yes_no && ref ? Json(*ref > 0.5) : Json(ref);
        e["value"] = row.yes_no && v ? Json(*v > 0.5) : Json(v);
        e["difference"] = d;
        e["relative_difference"] = rel;
        diffs.push_back(e);
      }
      md << "\n";
    }
  }
}

// rolls.csv: the windowed roll report along each run (windows every T/2), for the figures.
std::string rolls_csv(const std::vector<RunRecord>& runs, const std::vector<RunConvection>& conv) {
  std::ostringstream os;
  os << "run,t_s,snapshots,roll_count,max_strength_m2_s,max_strength_noise_m2_s,strongest_candidate_m2_s,"
        "strongest_candidate_noise_m2_s,flow_rms_m_s,flow_standard_error_m_s,band_count,surface_band_dip_m,"
        "surface_band_dip_standard_error_m,surface_correlation,convective_flux_m2_s,convective_flux_standard_error_m2_s\n";
  for (size_t j = 0; j < runs.size(); ++j)
    for (size_t q = 0; q < conv[j].along.size(); ++q) {
      const auto& r = conv[j].along[q];
      const auto& b = conv[j].along_bands[q];
      const int s = r.strongest_candidate();
      os << runs[j].dir << "," << std::setprecision(8) << r.window.mean_time_s << "," << r.snapshots << ","
         << (r.noise_known ? std::to_string(r.rolls.count()) : "") << "," << r.rolls.max_strength_m2_s << ","
         << r.max_strength_noise_m2_s() << ","
         << (s >= 0 ? std::fabs(r.candidates[static_cast<size_t>(s)].strength_m2_s) : 0.0) << ","
         << (s >= 0 ? r.candidate_noise_m2_s[static_cast<size_t>(s)] : 0.0) << "," << r.flow_rms_m_s << ","
         << r.flow_standard_error_m_s << "," << (b.noise_known ? std::to_string(b.large_rich.size()) : "") << ",";
      const auto& sf = conv[j].along_surface[q];
      if (sf.snapshots > 0) os << sf.band_dip_m;
      os << ",";
      if (sf.noise_known) os << sf.band_dip_standard_error_m;
      os << ",";
      if (sf.snapshots > 0) os << sf.correlation;
      os << ",";
      const auto& fx = conv[j].along_flux[q];
      if (fx.snapshots > 0) os << fx.integral_m2_s;
      os << ",";
      if (fx.noise_known) os << fx.integral_standard_error_m2_s;
      os << "\n";
    }
  return os.str();
}

}  // namespace

int compare(const cli::Args& a) {
  // 1. Read.
  std::vector<RunRecord> runs;
  std::vector<std::string> versions;
  const std::string ours = major_minor(kVersionString);
  for (const auto& d : a.positional) {
    runs.push_back(load_run(d));
    versions.push_back(granrt_version_of(d));
    if (major_minor(versions.back()) != ours)
      throw InputError("run directory '" + d + "' was written by granrt " + versions.back() +
                       ", whose output format is not this granrt's (" + std::string(kVersionString) +
                       "); rerun the case or `granrt analyze` it with this granrt");
  }
  // 2. Same physical case.
  for (size_t j = 1; j < runs.size(); ++j) {
    std::string keys;
    for (const auto& k : physics_differences(runs[0].the_case, runs[j].the_case)) keys += " " + k;
    if (keys.empty()) continue;
    const std::string msg = runs[j].dir + " is not the same physical case as " + runs[0].dir + " (differs in:" + keys + ")";
    if (!a.allow_different) throw InputError("granrt compare: " + msg + "; --allow-different compares them anyway");
    std::cerr << "granrt compare: warning: " << msg << "\n";
  }
  // 3. The output directory, checked before anything is said about the runs.
  std::string out = a.run.out_dir;
  if (out.empty()) {
    out = "runs/compare";
    for (const auto& r : runs) out += "-" + fs::path(r.dir).filename().string();
  }
  RunDirectory dir(out, a.run.force);
  // 4. Completeness.
  std::vector<bool> complete;
  std::vector<double> t_last;
  for (const auto& r : runs) {
    const double t_end = r.the_case.real("run.t_end");
    const double tl = r.series.rows() ? r.series.column("t").back() : 0.0;
    t_last.push_back(tl);
    complete.push_back(tl >= t_end - 1e-6 * std::max(1.0, t_end));
    if (!complete.back())
      std::cerr << "granrt compare: " << r.dir << " is unfinished (last output t = " << tl << " s of run.t_end = " << t_end
                << " s): compared up to its last output and marked incomplete\n";
  }
  std::optional<double> t_common;  // the common time span, when a run is unfinished
  for (size_t j = 0; j < runs.size(); ++j)
    if (!complete[j]) t_common = t_common ? std::min(*t_common, t_last[j]) : t_last[j];
  std::vector<double> t_compared = t_last;
  if (t_common) {
    for (size_t j = 0; j < runs.size(); ++j) {
      if (t_last[j] <= *t_common + 1e-9 * std::max(1.0, *t_common)) continue;
      runs[j] = up_to(runs[j], *t_common);
      t_compared[j] = *t_common;
      std::cerr << "granrt compare: " << runs[j].dir << " is compared up to t = " << *t_common
                << " s, the common time span with the unfinished run(s)\n";
    }
  }
  // 5. Tables.
  std::vector<Json> summaries;
  for (const auto& r : runs) summaries.push_back(summarize(r));

  std::ostringstream csv;
  csv << "run,solver,case,complete,t_last_s,t_end_s,si_initial,si_max,si_t_max_s,si_final,unstable,onset_time_s,"
         "wavelength_over_H,final_wavelength_over_H,mean_downslope_speed_m_s,max_transverse_speed_over_mean_downslope\n";
  auto csv_value = [](const Json& s, const char* k) {
    const auto v = json_number(s, k);
    if (!v) return std::string();
    std::ostringstream os;
    os << std::setprecision(15) << *v;
    return os.str();
  };
  Json all = Json::object();
  Json list = Json::array();
  for (size_t j = 0; j < runs.size(); ++j) {
    Json s = summaries[j];
    csv << runs[j].dir << "," << runs[j].solver << "," << runs[j].the_case.name << "," << (complete[j] ? "true" : "false")
        << ",";
    {
      std::ostringstream os;
      os << std::setprecision(15) << t_last[j];
      csv << os.str();
    }
    for (const char* k : {"t_end_s", "si.initial", "si.max", "si.t_max_s", "si.final"}) csv << "," << csv_value(s, k);
    csv << "," << (json_number(s, "unstable").value_or(0) > 0.5 ? "true" : "false");
    for (const char* k : {"onset_time_s", "wavelength_over_H", "final_wavelength_over_H", "mean_downslope_speed_m_s",
                          "max_transverse_speed_over_mean_downslope"})
      csv << "," << csv_value(s, k);
    csv << "\n";
    s["run_dir"] = runs[j].dir;
    s["complete"] = static_cast<bool>(complete[j]);
    s["t_last_s"] = t_last[j];
    s["compared_up_to_s"] = t_compared[j];
    s["granrt_version_of_run"] = versions[j];
    list.push_back(s);
  }
  all["reference"] = runs[0].dir;
  all["runs"] = list;

  // Differences to the reference (the first run).
  std::ostringstream md;
  md << "# granrt compare\n\nReference (Δ against it): `" << runs[0].dir << "`"
     << (complete[0] ? "" : " (incomplete)") << ".\n\n";
  if (t_common)
    md << "An unfinished run: every run is compared over the common time span 0–" << fmt_number(*t_common)
       << " s (the final values are those of its end).\n\n";
  md << "| quantity |";
  for (size_t j = 0; j < runs.size(); ++j)
    md << " " << fs::path(runs[j].dir).filename().string() << " (" << runs[j].solver << (complete[j] ? "" : ", incomplete")
       << ") |" << (j ? " Δ | Δ rel |" : "");
  md << "\n|---|";
  for (size_t j = 0; j < runs.size(); ++j) md << (j ? "---:|---:|---:|" : "---:|");
  md << "\n";
  Json diffs = Json::array();
  for (const auto& q : kQuantities) {
    const auto ref = json_number(summaries[0], q.key);
    md << "| " << q.label << " | " << fmt_number(ref) << " |";
    for (size_t j = 1; j < runs.size(); ++j) {
      const auto v = json_number(summaries[j], q.key);
      std::optional<double> d, rel;
      if (v && ref) d = *v - *ref;
      if (d && *ref != 0) rel = *d / std::abs(*ref);
      md << " " << fmt_number(v) << " | " << fmt_number(d) << " | "
         << (rel ? fmt_number(100.0 * *rel) + " %" : std::string("—")) << " |";
      Json e = Json::object();
      e["quantity"] = q.key;
      e["run"] = runs[j].dir;
      e["reference_value"] = ref;
      e["value"] = v;
      e["difference"] = d;
      e["relative_difference"] = rel;
      diffs.push_back(e);
    }
    md << "\n";
  }
  // Rolls and bands at the matched times: window-averaged, counted above their noise.
  diag::NoiseWindow window;
  window.width_s = a.window_s;
  const auto times = matched_times(summaries[0], t_compared[0]);
  std::vector<RunConvection> conv;
  for (const auto& r : runs) conv.push_back(run_convection(r, times, window));
  add_convection_rows(md, diffs, runs, conv, window);
  // The band history of each run (summary "bands", band_history.hpp): its merge events.
  md << "\n## Band merges (large-rich bands tracked from the onset)\n\n| run | counted from | bands at the end | "
        "merges: time (s), bands before → after, SI before → after |\n|---|---|---:|---|\n";
  for (size_t j = 0; j < runs.size(); ++j) {
    const Json& s = summaries[j];
    md << "| " << fs::path(runs[j].dir).filename().string() << (complete[j] ? "" : " (incomplete)") << " | ";
    if (!s.contains("bands")) {
      md << "— (no space-time diagram) | | |\n";
      continue;
    }
    const Json& b = s["bands"];
    md << (b["counted_from"] == "windows" ? "windows of " + fmt_number(b["window_width_s"].get<double>()) + " s" : "rows")
       << " | " << b["final_count"].get<int>() << " | ";
    if (b["merges"].empty()) md << "none";
    bool first = true;
    for (const auto& e : b["merges"]) {
      auto num = [&](const char* k) { return e[k].is_null() ? std::string("—") : fmt_number(e[k].get<double>()); };
      md << (first ? "" : "; ") << fmt_number(e["time_s"].get<double>()) << ": " << e["count_before"].get<int>() << " → "
         << e["count_after"].get<int>() << ", SI " << num("si_before") << " → " << num("si_after");
      first = false;
    }
    md << " |\n";
  }
  all["differences"] = diffs;
  all["time_axis"] = a.time_axis;
  {
    Json c = Json::array();
    for (size_t j = 0; j < runs.size(); ++j) {
      Json e = convection_json(conv[j], window);
      e["run"] = runs[j].dir;
      c.push_back(e);
    }
    all["convection"] = c;
  }

  // Mode growth of the lateral modes of c_bar(x, t).
  constexpr int kModes = 6;
  std::ostringstream modes_csv;
  modes_csv << "run,m,lambda_over_H,t_s,amplitude\n";
  // The seed: the modes' amplitudes at the first output (the onset time of a run is set by this
  // seed as much as by the growth rate; a DEM box seeds itself with its grains, docs/results.md §4).
  md << "\n## Lateral modes of c_bar(x, t)\n\n| run | seed: mean A_m at the first output, m = 1–6 | dominant mode at "
        "the last output | λ/H | its A_m at the first output | amplitude | growth rate σ "
        "(1/s) | fitted window (s) |\n|---|---:|---:|---:|---:|---:|---:|---|\n";
  Json growth = Json::array();
  for (size_t j = 0; j < runs.size(); ++j) {
    const auto& r = runs[j];
    const double H = r.the_case.length_m("geometry.H");
    const auto ms = diag::mode_series(r.spacetime, kModes);
    if (ms.empty() || ms.front().t.empty()) {
      md << "| " << fs::path(r.dir).filename().string() << " | — (no space-time diagram) | | | | | | |\n";
      continue;
    }
    for (const auto& s : ms)
      for (size_t k = 0; k < s.t.size(); ++k)
        modes_csv << r.dir << "," << s.m << "," << std::setprecision(6) << s.wavelength / H << "," << s.t[k] << ","
                  << std::setprecision(8) << s.amplitude[k] << "\n";
    size_t best = 0;
    for (size_t i = 1; i < ms.size(); ++i)
      if (ms[i].amplitude.back() > ms[best].amplitude.back()) best = i;
    const auto& s = ms[best];
    const double a_hi = r.the_case.real("diagnostics.onset_threshold");
    const diag::GrowthFit g = diag::exponential_growth(s.t, s.amplitude, std::max(2.0 * s.amplitude.front(), 1e-4), a_hi);
    double seed = 0;
    for (const auto& q : ms) seed += q.amplitude.front() / static_cast<double>(ms.size());
    md << "| " << fs::path(r.dir).filename().string() << (complete[j] ? "" : " (incomplete)") << " | "
       << fmt_number(seed) << " | " << s.m << " | " << fmt_number(s.wavelength / H) << " | "
       << fmt_number(s.amplitude.front()) << " | " << fmt_number(s.amplitude.back()) << " | "
       << (g.ok ? fmt_number(g.rate) + " ± " + fmt_number(g.rate_err) : std::string("— (no growth window)")) << " | "
       << (g.ok ? fmt_number(g.t_begin) + "–" + fmt_number(g.t_end) + " (" + std::to_string(g.points) + " outputs)" : "")
       << " |\n";
    Json e = Json::object();
    e["run"] = r.dir;
    e["dominant_mode"] = s.m;
    e["wavelength_over_H"] = s.wavelength / H;
    e["amplitude_last"] = s.amplitude.back();
    e["amplitude_first"] = s.amplitude.front();
    e["seed_mean_amplitude_first"] = seed;
    e["growth_rate_per_s"] = g.ok ? std::optional<double>(g.rate) : std::nullopt;
    e["growth_rate_err_per_s"] = g.ok ? std::optional<double>(g.rate_err) : std::nullopt;
    Json window = Json::array();
    if (g.ok) {
      window.push_back(g.t_begin);
      window.push_back(g.t_end);
    }
    e["growth_window_s"] = window;
    growth.push_back(e);
  }
  all["mode_growth"] = growth;

  // Growth rate along each run of the reference's dominant mode (least squares of ln A_m over
  // windows of --window s centred every window/2 up to the reference's last output): the stage
  // by stage rates, which a run that starts from another seed or state can still match.
  {
    const auto ms_ref = diag::mode_series(runs[0].spacetime, kModes);
    if (!ms_ref.empty() && !ms_ref.front().t.empty()) {
      size_t best = 0;
      for (size_t i = 1; i < ms_ref.size(); ++i)
        if (ms_ref[i].amplitude.back() > ms_ref[best].amplitude.back()) best = i;
      const int m = ms_ref[best].m;
      const double W = a.window_s;
      std::vector<double> centres;
      for (double tc = ms_ref[best].t.front() + W / 2; tc <= ms_ref[best].t.back() - W / 2 + 1e-9; tc += W / 2)
        centres.push_back(tc);
      md << "\n## Growth rate of mode m = " << m << " (the reference's dominant mode) in " << fmt_number(W)
         << " s windows (1/s)\n\n| window centre (s) |";
      std::vector<std::vector<diag::GrowthFit>> rates;
      for (const auto& r : runs) {
        md << " " << fs::path(r.dir).filename().string() << " |";
        const auto ms = diag::mode_series(r.spacetime, kModes);
        rates.push_back(static_cast<size_t>(m) <= ms.size()
                            ? diag::windowed_growth(ms[static_cast<size_t>(m - 1)].t, ms[static_cast<size_t>(m - 1)].amplitude,
                                                    centres, W)
                            : std::vector<diag::GrowthFit>(centres.size()));
      }
      md << "\n|---:|";
      for (size_t j = 0; j < runs.size(); ++j) md << "---:|";
      md << "\n";
      std::ostringstream gcsv;
      gcsv << "run,m,t_centre_s,growth_rate_per_s,growth_rate_err_per_s,outputs\n";
      Json jr = Json::array();
      for (size_t k = 0; k < centres.size(); ++k) {
        md << "| " << fmt_number(centres[k]) << " |";
        for (size_t j = 0; j < runs.size(); ++j) {
          const auto& g = rates[j][k];
          md << " " << (g.ok ? fmt_number(g.rate) + " ± " + fmt_number(g.rate_err) : std::string("—")) << " |";
          if (g.ok)
            gcsv << runs[j].dir << "," << m << "," << centres[k] << "," << std::setprecision(8) << g.rate << ","
                 << g.rate_err << "," << g.points << "\n";
        }
        md << "\n";
      }
      for (size_t j = 0; j < runs.size(); ++j) {
        Json e = Json::object();
        e["run"] = runs[j].dir;
        e["m"] = m;
        Json rows = Json::array();
        for (size_t k = 0; k < centres.size(); ++k) {
          Json q = Json::object();
          q["t_centre_s"] = centres[k];
          q["growth_rate_per_s"] = rates[j][k].ok ? std::optional<double>(rates[j][k].rate) : std::nullopt;
          q["growth_rate_err_per_s"] = rates[j][k].ok ? std::optional<double>(rates[j][k].rate_err) : std::nullopt;
          rows.push_back(q);
        }
        e["windows"] = rows;
        jr.push_back(e);
      }
      all["windowed_growth"] = jr;
      dir.write_text("growth_rates.csv", gcsv.str());
    }
  }
  dir.write_text("modes.csv", modes_csv.str());
  dir.write_text("rolls.csv", rolls_csv(runs, conv));
  dir.write_text("compare.csv", csv.str());
  dir.write_text("compare.md", md.str());
  dir.write_text("compare.json", json_text(all));
  std::string listfile;
  for (const auto& r : runs) listfile += fs::absolute(r.dir).string() + "\n";
  dir.write_text("runs.txt", listfile);

  // 6. Figures through the plotting script.
  std::string py = fs::exists("/usr/bin/python3") ? "/usr/bin/python3" : "python3";
  const std::string script = std::string(GRANRT_SOURCE_DIR) + "/scripts/plot_compare.py";
  std::string cmd = py + " '" + script + "' '" + dir.path() + "' --time " + a.time_axis + " > '" + dir.path() +
                    "/figures/plot.log' 2>&1";
  if (std::system(cmd.c_str()) != 0) std::cerr << "granrt compare: figures failed; see " << dir.path() << "/figures/plot.log\n";
  std::cout << md.str() << "\ngranrt compare: tables in " << dir.path() << "/compare.{md,csv,json}, figures in "
            << dir.path() << "/figures/\n";
  return 0;
}

}  // namespace granrt::cmd
