#pragma once
// Parametric instability maps (`granrt map`): a 1D or 2D grid of case-key
// values, one evaluation per point (linear stability or a cheap nonlinear
// continuum run), results gathered into map.csv, map.h5 and PNG heat maps.
//
// Parallelism: points are dealt round-robin over the MPI ranks (under
// `mpirun -n P granrt map ...`; one rank otherwise) and, when the evaluator is
// thread-safe, over OpenMP threads within a rank. No scheduler of our own.
// Resume: each finished point is a file points/NNNNNN.toml written atomically;
// re-running the same map into the same directory skips finished points.
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "granrt/case.hpp"

namespace granrt::continuum {

struct MapAxis {
  std::string key;
  double start = 0, stop = 0;
  long long n = 1;
  double value(long long j) const { return n == 1 ? start : start + (stop - start) * static_cast<double>(j) / static_cast<double>(n - 1); }
};

struct PointResult {
  bool ok = true;            ///< false: the point failed; `reason` says why
  std::string reason;
  bool unstable = false;
  std::optional<double> onset_time_s;
  std::optional<double> wavelength_over_H;
  std::optional<double> growth_rate_max_per_s;
};

/// Evaluate one point: the resolved case and a scratch directory for its files.
/// May throw InputError/RunError: the point is then marked failed with the message.
using PointEvaluator = std::function<PointResult(const Case& c, const std::string& point_dir)>;

struct MapSpec {
  std::string case_path;
  std::vector<std::string> sets;  ///< --set overrides applied to every point
  std::vector<MapAxis> axes;      ///< 1 or 2
  std::string method;             ///< "linear" | "nonlinear"
};

struct MapOptions {
  std::string out_dir;
  bool force = false;
  bool quiet = false;
  bool thread_safe = true;  ///< evaluator may run concurrently in threads
};

/// Validate every point's case before anything runs: a bad --set or a value outside a key's
/// range throws InputError. (Points that are valid cases but unphysical fail at evaluation.)
std::vector<std::vector<double>> map_points(const MapSpec& spec);

/// Run (or resume) the map. Returns the number of failed points.
int run_map(const MapSpec& spec, const PointEvaluator& eval, const MapOptions& opt);

}  // namespace granrt::continuum
