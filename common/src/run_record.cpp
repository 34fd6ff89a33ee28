// Reading a run directory back (analyze, compare, calibration).
#include "granrt/run_record.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "granrt/atomic_file.hpp"
#include "granrt/diagnostics/summary.hpp"
#include "granrt/errors.hpp"
#include "granrt/h5_file.hpp"

namespace fs = std::filesystem;

namespace granrt {

RunRecord load_run(const std::string& dir) {
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) throw InputError("run directory '" + dir + "' does not exist or is not a directory");
  for (const char* f : {"case.resolved.toml", "timeseries.csv", "data.h5"})
    if (!fs::exists(fs::path(dir) / f))
      throw InputError("run directory '" + dir + "' is missing " + f + " (not a granrt run directory, or unfinished)");
  RunRecord r;
  r.dir = dir;
  const std::string toml_path = (fs::path(dir) / "case.resolved.toml").string();
  r.the_case = parse_case_text(read_file(toml_path), toml_path);
  H5File h5((fs::path(dir) / "data.h5").string(), H5File::Mode::Read);
  r.solver = h5.read_string_attribute("/", "solver");
  if (r.solver == "channel")
    throw InputError("run directory '" + dir + "' is a steady-channel run (granrt channel): its stations are positions "
                     "along the flow, not times, and analyze/compare read time histories; its summary.json and "
                     "figures (scripts/plot_channel.py) are complete (docs/channel.md)");
  r.the_case.name = h5.read_string_attribute("/", "case_name");
  r.series = TimeSeries::from_csv(read_file((fs::path(dir) / "timeseries.csv").string()));
  if (r.solver == "stability" && !r.series.has("lateral_rms") && r.series.has("linear_amplitude")) {
    // The linear prediction of A(t): the seeded amplitude grown by the accumulated growth
    // (stability_run.hpp). Stored as lateral_rms so the shared onset diagnostic reads it.
    auto cols = r.series.columns();
    cols.push_back("lateral_rms");
    TimeSeries ts(cols);
    const auto A = r.series.column("linear_amplitude");
    for (size_t j = 0; j < r.series.rows(); ++j) {
      std::vector<double> row;
      for (const auto& c : r.series.columns()) row.push_back(r.series.column(c)[j]);
      row.push_back(A[j]);
      ts.add_row(row);
    }
    r.series = ts;
  }
  for (const char* col : {"t", "si", "lateral_rms"})
    if (!r.series.has(col)) throw InputError("run directory '" + dir + "': timeseries.csv has no column '" + col + "'");
  r.spacetime = diag::SpaceTime(h5.read_double_attribute("/grid", "W"));
  if (h5.exists("/spacetime/c_bar")) {
    std::vector<size_t> dims;
    auto flat = h5.read("/spacetime/c_bar", &dims);
    auto t = h5.read("/spacetime/t");
    if (dims.size() != 2 || dims[0] != t.size()) throw InputError("run directory '" + dir + "': damaged /spacetime in data.h5");
    for (size_t j = 0; j < dims[0]; ++j)
      r.spacetime.add(t[j], std::vector<double>(flat.begin() + static_cast<long>(j * dims[1]),
                                                flat.begin() + static_cast<long>((j + 1) * dims[1])));
  }
  if (r.series.has("wall_s") && r.series.rows() > 0) r.wall_time_s = r.series.column("wall_s").back();
  return r;
}

RunRecord up_to(const RunRecord& r, double t_max_s) {
  RunRecord out = r;
  const double tol = 1e-9 * std::max(1.0, std::abs(t_max_s));
  const auto& cols = r.series.columns();
  const size_t it = static_cast<size_t>(std::find(cols.begin(), cols.end(), "t") - cols.begin());
  if (it == cols.size()) return out;  // load_run guarantees a t column
  out.series = TimeSeries(cols);
  for (size_t j = 0; j < r.series.rows(); ++j)
    if (r.series.row(j)[it] <= t_max_s + tol) out.series.add_row(r.series.row(j));
  out.spacetime = diag::SpaceTime(r.spacetime.W());
  for (size_t j = 0; j < r.spacetime.rows().size(); ++j)
    if (r.spacetime.times()[j] <= t_max_s + tol) out.spacetime.add(r.spacetime.times()[j], r.spacetime.rows()[j]);
  return out;
}

Json summarize(const RunRecord& r) {
  diag::SummaryInputs in;
  in.solver = r.solver;
  in.the_case = &r.the_case;
  in.series = &r.series;
  in.spacetime = &r.spacetime;
  in.wall_time_s = r.wall_time_s;
  Json s = diag::build_summary(in);
  if (r.solver == "stability" && r.series.has("lambda_max_over_H") && r.series.rows() > 0) {
    // No space-time diagram: the wavelength is the fastest-growing one at onset / at the end.
    const auto t = r.series.column("t");
    const auto lam = r.series.column("lambda_max_over_H");
    if (const auto onset = json_number(s, "onset_time_s")) {
      size_t j = 0;
      while (j + 1 < t.size() && t[j] < *onset) ++j;
      s["wavelength_over_H"] = lam[j];
    }
    s["final_wavelength_over_H"] = lam.back();
  }
  return s;
}

}  // namespace granrt
