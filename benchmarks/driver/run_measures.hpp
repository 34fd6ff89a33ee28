#pragma once
// The measured quantities of a benchmark, by the names used in tolerances.toml:
//   series measures (of a time series: a run's timeseries.csv, or a reference series such as a
//   DEM column's SI(t), so that one function measures both sides):
//     vrms_first_peak_time, vrms_first_peak_value   first maximum of v_rms (parabola-refined)
//     si_plateau                                    mean SI over the last 20 % of the samples
//     si_half_time                                  time SI reaches half-way to its plateau
//   run measures (need the run directory):
//     interface_growth_rate                         least-squares slope of ln A(t), A the interface
//                                                   mode of initial.perturbation_wavelength (interface_amplitude.hpp)
//     mirror_asymmetry                              max over snapshots of |c(x) - c(W-x)| / lateral deviation
//     core_profile_rms                              rms of c_bar(z) at the last snapshot minus the
//                                                   profile `input` (z_over_d, c), 2 d from base and surface
#include <filesystem>
#include <optional>
#include <string>

#include "granrt/timeseries.hpp"

namespace granrt::benchmarks {

/// The series measure `name` of `s`; nullopt if `name` is not a series measure.
std::optional<double> series_measure(const std::string& name, const TimeSeries& s);

/// The measure `name` of the run directory `run`; `input` is resolved against `benchmark_dir`.
/// Throws granrt::InputError for an unknown measure.
double run_measure(const std::string& name, const std::filesystem::path& run, const std::filesystem::path& benchmark_dir,
                   const std::string& input);

/// A numeric CSV with a header row (timeseries.csv, a reference series).
TimeSeries read_series_csv(const std::filesystem::path& file);

}  // namespace granrt::benchmarks
