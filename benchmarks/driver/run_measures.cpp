// The measures of run_measures.hpp.
#include "run_measures.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <numbers>
#include <sstream>

#include "granrt/case.hpp"
#include "granrt/errors.hpp"
#include "granrt/field_snapshots.hpp"
#include "interface_amplitude.hpp"
#include "mirror_asymmetry.hpp"
#include "series_measures.hpp"

namespace granrt::benchmarks {

namespace fs = std::filesystem;

TimeSeries read_series_csv(const fs::path& file) {
  std::ifstream in(file);
  if (!in) throw InputError(file.string() + ": cannot read");
  std::stringstream ss;
  ss << in.rdbuf();
  return TimeSeries::from_csv(ss.str());
}

std::optional<double> series_measure(const std::string& name, const TimeSeries& s) {
  // The plateau over the last 20 %: the window of the closure criteria (cases/closure/README.md).
  constexpr double kPlateauFraction = 0.2;
  if (name == "vrms_first_peak_time" || name == "vrms_first_peak_value") {
    const Peak p = first_peak(s.column("t"), s.column("vrms"));
    if (p.index == 0) return NAN;
    return name == "vrms_first_peak_time" ? p.t : p.value;
  }
  if (name == "si_plateau") return tail_mean(s.column("si"), kPlateauFraction);
  if (name == "si_half_time") {
    const auto si = s.column("si");
    return half_time(s.column("t"), si, tail_mean(si, kPlateauFraction));
  }
  return std::nullopt;
}

namespace {

// Least-squares growth rate of the interface mode of the case's perturbation wavelength, over the
// field snapshots (interface_amplitude.hpp).
double interface_growth_rate(const fs::path& run) {
  const Case c = load_case((run / "case.resolved.toml").string());
  const double k = 2 * std::numbers::pi / (c.real("initial.perturbation_wavelength") * c.length_unit_m());
  std::vector<double> t, a;
  for (const FieldSnapshot& s : read_field_snapshots(run.string(), {"c"})) {
    t.push_back(s.t_s);
    a.push_back(interface_amplitude(s.fields.at("c"), k));
  }
  return log_slope(t, a);
}

double max_mirror_asymmetry(const fs::path& run) {
  double worst = 0;
  for (const FieldSnapshot& s : read_field_snapshots(run.string(), {"c"}))
    worst = std::max(worst, mirror_asymmetry(s.fields.at("c")).ratio());
  return worst;
}

// Horizontally averaged c(z) of the last snapshot against a reference profile (columns z_over_d,
// c), in the core 2 d above the base and 2 d below the surface where a coarse-grained DEM profile
// is not dominated by the base roughness and the free surface (cases/closure/README.md, criterion 3).
double core_profile_rms(const fs::path& run, const fs::path& profile_file) {
  const Case c = load_case((run / "case.resolved.toml").string());
  const double d = c.real("material.d_small"), H = c.length_m("geometry.H");
  const auto snaps = read_field_snapshots(run.string(), {"c"});
  if (snaps.empty()) throw InputError(run.string() + ": no field snapshots");
  const diag::Field& f = snaps.back().fields.at("c");
  std::vector<double> c_bar(static_cast<size_t>(f.grid.nz), 0.0);
  for (int k = 0; k < f.grid.nz; ++k)
    for (int i = 0; i < f.grid.nx; ++i) c_bar[static_cast<size_t>(k)] += f.v[f.grid.index(i, k)] / f.grid.nx;
  const TimeSeries prof = read_series_csv(profile_file);
  const auto z = prof.column("z_over_d"), cp = prof.column("c");
  double s2 = 0;
  int n = 0;
  for (size_t j = 0; j < z.size(); ++j) {
    const double zm = z[j] * d;
    if (zm < 2 * d || zm > H - 2 * d) continue;
    const int k = std::clamp(static_cast<int>(zm / f.grid.dz()), 0, f.grid.nz - 1);
    s2 += std::pow(cp[j] - c_bar[static_cast<size_t>(k)], 2);
    ++n;
  }
  return n ? std::sqrt(s2 / n) : NAN;
}

}  // namespace

double run_measure(const std::string& name, const fs::path& run, const fs::path& benchmark_dir, const std::string& input) {
  if (const auto v = series_measure(name, read_series_csv(run / "timeseries.csv"))) return *v;
  if (name == "interface_growth_rate") return interface_growth_rate(run);
  if (name == "mirror_asymmetry") return max_mirror_asymmetry(run);
  if (name == "core_profile_rms") return core_profile_rms(run, benchmark_dir / input);
  throw InputError("unknown measure '" + name + "' (benchmarks/driver/run_measures.hpp lists them)");
}

}  // namespace granrt::benchmarks
