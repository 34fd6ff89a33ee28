#pragma once
// What a benchmark folder declares (benchmarks/<name>/tolerances.toml): the granrt command that
// runs its case.toml, and per quantity the measure, the reference and the tolerance with its
// justification. Layout and steps: docs/architecture.md, "How to add a benchmark".
#include <filesystem>
#include <string>
#include <vector>

namespace granrt::benchmarks {

/// Where the reference value of a quantity comes from.
struct ReferenceSpec {
  enum class Kind { value, csv, series, analytic } kind = Kind::value;
  double value = 0;     ///< Kind::value: the number itself
  std::string name;     ///< csv / series: file in the benchmark folder; analytic: registered name
  std::string source;   ///< Kind::value: where the number comes from (printed)
};

struct QuantitySpec {
  std::string name;      ///< label in the output, row name in a reference csv
  std::string measure;   ///< run_measures.hpp
  std::string input;     ///< extra file of the measure (e.g. a DEM profile), "" if none
  ReferenceSpec reference;
  double absolute = 0, relative = 0;  ///< |value - reference| <= absolute + relative |reference|
  std::string why;       ///< the one-line justification of the tolerance (required)
  double tolerance(double reference_value) const;
  /// The verdict: a finite value within tolerance(reference_value) of the reference (the edge passes).
  bool passes(double value, double reference_value) const;
};

struct BenchmarkSpec {
  std::string name;                ///< the folder name
  std::filesystem::path dir;       ///< the folder
  std::string command = "continuum";
  std::vector<std::string> args;   ///< extra command-line arguments after the case
  std::string known_failing;       ///< why the model does not meet it yet ("" = expected to pass)
  std::vector<QuantitySpec> quantities;
};

/// Reads DIR/tolerances.toml; throws granrt::InputError naming the file, the quantity and the key
/// for a malformed entry (an unknown key, a missing reference, a tolerance that is not positive or
/// has no justification, a reference of unknown kind, invalid TOML).
BenchmarkSpec read_benchmark_spec(const std::filesystem::path& dir);

}  // namespace granrt::benchmarks
