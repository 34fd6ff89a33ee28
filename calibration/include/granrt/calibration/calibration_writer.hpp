#pragma once
// Writing a calibration file in exactly the layout of calibration/default.toml
// (closures/calibration_file.hpp): format, version, name, description; one table per numeric
// entry of continuum::calibration_entry_specs() with value, stderr, units (from the
// spec), source, provenance, fit_range; the [segregation] and [viscosity] switches;
// plus a [provenance] table (DEM run directories, case names, seeds, granrt version,
// date) and a [fit] table of fit statistics, both ignored by the reader.
//
// write_calibration() writes a temporary sibling, reads it back, validates it with
// continuum::parse_calibration_text (the reader granrt continuum uses: every entry
// present, in range, right units) and only then renames it over `path`. A refused
// calibration (e.g. a fitted value out of range) throws InputError and leaves
// nothing behind; an existing file at `path` is untouched.
#include <map>
#include <string>
#include <vector>

#include "granrt/continuum/closures/calibration_file.hpp"

namespace granrt::calibration {

/// Source string of every measured entry.
inline constexpr const char* kDemCalibrationSource = "granrt DEM calibration";

// Provenance is written once per file, in the [provenance] table: one row per run (directory
// relative to the repository when it lies inside it, case name, seed, case hash, granrt
// version). Each measured entry refers to it with summary().
struct CalibrationProvenance {
  std::string name = "dem";         ///< calibration name (file key `name`)
  std::string description;
  std::vector<std::string> run_dirs;
  std::vector<std::string> case_names;
  std::vector<long long> seeds;
  std::vector<std::string> case_hashes;     ///< per run (may be empty for older callers)
  std::vector<std::string> run_versions;    ///< granrt version of each run (may be empty)
  std::string granrt_version;
  std::string date;                 ///< ISO 8601 (UTC)
  /// One line: "N DEM runs (cases a, b, ...; table [provenance]); granrt X; 2026-...".
  std::string summary() const;
};

/// `dir` relative to the repository (GRANRT_SOURCE_DIR) when inside it, else as given.
std::string repository_relative(const std::string& dir);

struct CalibrationResults {
  std::map<std::string, continuum::CalibrationEntry> entries;  ///< by dotted spec name; units filled from the spec
  std::string segregation_law = "fan";            ///< "fan" | "duan" | "asymmetric"
  std::string segregation_length = "d_small";     ///< "d_small" | "d_bar"
  bool pressure_weakening = false;
  bool inertial_dependence = false;
  bool weaken_size_only = false;  ///< pressure_weakens = "size" (else "both")
  std::string law_source;                         ///< why this law (model selection)
  std::string viscosity_law = "secant";
  std::vector<std::string> notes;                 ///< comment lines at the top
  std::map<std::string, std::string> fit_statistics;  ///< [fit] table: key -> text
};

/// The file text. std::logic_error if an entry the switches require is missing.
std::string calibration_text(const CalibrationResults& r, const CalibrationProvenance& prov);

/// Validate and write atomically (see above). Returns the parsed calibration.
continuum::CalibrationFile write_calibration(const std::string& path, const CalibrationResults& r,
                                             const CalibrationProvenance& prov);

/// Current UTC time as "YYYY-MM-DDTHH:MM:SSZ".
std::string utc_now_iso8601();

}  // namespace granrt::calibration
