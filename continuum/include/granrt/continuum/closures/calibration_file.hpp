#pragma once
// The calibration file: every closure coefficient of the continuum model, with
// value, standard error, units and provenance.
//
//   format  = "granrt-calibration"
//   version = 1
//   name    = "default"
//   [rheology.mu_s]                 # one table per coefficient
//   value = 0.383
//   stderr = 0.0                    # 0 for literature values
//   units = "-"
//   source = "Jop, Forterre & Pouliquen 2006, Nature 441, 727"
//   provenance = "literature"       # or DEM cases, seeds, granrt version, date
//   fit_range = "..."               # optional
//   [segregation]
//   law = "fan"                     # plain keys: choices and switches
//
// load_calibration() refuses a missing entry, a missing field of an entry, a
// wrong unit or an out-of-range value with granrt::InputError naming the entry and
// the file. The shipped names resolve to calibration/<name>.toml of the source tree
// (compile definition) or next to the executable (see named_calibration_path()):
// "default" (literature values) and "study" (measured by `granrt calibrate` for the
// study's materials, the study cases' choice).
#include <map>
#include <string>
#include <vector>

#include "granrt/continuum/closures/diffusivity.hpp"
#include "granrt/continuum/closures/mu_of_i.hpp"
#include "granrt/continuum/closures/packing.hpp"
#include "granrt/continuum/closures/segregation_velocity.hpp"
#include "granrt/continuum/closures/transverse_viscosity.hpp"

namespace granrt::continuum {

struct CalibrationEntry {
  double value = 0.0;
  double std_error = 0.0;  ///< standard error ("stderr" in the file); 0 for literature values
  std::string units;
  std::string source;
  std::string provenance;
  std::string fit_range;   ///< optional
};

struct CalibrationFile {
  std::string path;         ///< file it was read from ("<string>" for text)
  std::string name;
  std::string description;
  std::string content_hash; ///< FNV-1a hex of the file text (recorded in run summaries)
  std::map<std::string, CalibrationEntry> entries;  ///< numeric entries by dotted name
  std::map<std::string, std::string> settings;      ///< string/bool settings by dotted name

  MuOfI mu_of_i;
  Packing packing;
  SegregationVelocity segregation;
  Diffusivity diffusivity;
  TransverseViscosity viscosity;

  /// One line for logs and summaries: name, path and hash.
  std::string describe() const;
};

/// Where a case lies outside what the calibration's segregation fit measured: its density ratio
/// outside the fitted R_rho values, or a base pressure above the largest fitted p (the
/// fit_range of segregation.C_size: "... p in [lo, hi] Pa, R_rho in {a, b, ...}"). One message per
/// extrapolation; empty when inside, or when the entry has no such range (literature values).
std::vector<std::string> extrapolation_warnings(const CalibrationFile& cal, double density_ratio, double base_pressure_pa);

/// Load and validate a calibration file: a path, or a shipped name ("default", "study").
CalibrationFile load_calibration(const std::string& path_or_default);
/// Parse calibration text (tests); `origin` names it in error messages.
CalibrationFile parse_calibration_text(const std::string& text, const std::string& origin);
/// Where "default" resolves: $GRANRT_CALIBRATION_DIR/default.toml, then the
/// source-tree calibration/default.toml (compile definition), then
/// <exe>/../../calibration/default.toml (build/app/granrt) and
/// <exe>/../share/granrt/calibration/default.toml (installed). InputError listing
/// the places searched if none exists.
std::string default_calibration_path();
/// The same search for a shipped calibration <name>.toml ("default", "study", "columns", ...).
std::string named_calibration_path(const std::string& name);
/// True for the names named_calibration_path() resolves: a bare name, no '/' and no extension.
bool is_shipped_calibration_name(const std::string& s);

/// Specification of every numeric entry (name, units, range): used by the
/// validator and by the calibration writer.
struct CalibrationEntrySpec {
  std::string name;
  std::string units;
  double min, max;
  bool min_inclusive, max_inclusive;
  std::string doc;
};
const std::vector<CalibrationEntrySpec>& calibration_entry_specs();
/// Whether entry `name` is read (and required) for a segregation law ("fan", "duan",
/// "asymmetric") with or without pressure weakening and inertial-number dependence: the law's
/// own coefficients only.
bool calibration_entry_used(const std::string& name, const std::string& segregation_law, bool pressure_weakening,
                            bool inertial_dependence = false);

}  // namespace granrt::continuum
