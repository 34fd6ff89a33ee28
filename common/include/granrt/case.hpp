#pragma once
// A resolved case: every key of the schema with a value (defaults filled in),
// validated. One case file drives DEM, continuum and stability alike.
//
//   granrt::Case c = granrt::load_case("cases/self_induced_H20.toml", {"geometry.theta_deg=24"});
//   double H = c.length_m("geometry.H");     // metres, whatever length_unit says
//   double theta = c.real("geometry.theta_deg");
#include <map>
#include <string>
#include <vector>

#include "granrt/case_schema.hpp"

namespace granrt {

class Case {
 public:
  Case();  ///< all defaults

  double real(const std::string& key) const;
  long long integer(const std::string& key) const;
  bool flag(const std::string& key) const;
  const std::string& str(const std::string& key) const;
  bool has(const std::string& key) const;  ///< false for an unset optional key
  const Value& value(const std::string& key) const;

  /// A length key in metres: geometry lengths are in d_small unless geometry.length_unit = "m".
  double length_m(const std::string& key) const;
  /// Metres per case length unit (d_small, or 1 with length_unit = "m").
  double length_unit_m() const;

  /// Set a key with full validation (type, range, choices). Throws InputError.
  void set(const std::string& key, const Value& v);
  /// Set from "key=value" text (the --set syntax).
  void set_from_string(const std::string& assignment);
  /// Remove an optional key (back to unset).
  void unset(const std::string& key);

  /// Fill derived defaults and check cross-key constraints. Called by load_case.
  void resolve();

  /// The resolved case as TOML (every key, grouped by section, with units as comments).
  std::string to_toml() const;
  /// Stable hash (hex) of the resolved physical case: the TOML without the [run] output keys.
  std::string hash(const std::vector<std::string>& ignore_prefixes = {}) const;
  /// Keys whose values differ between two cases.
  std::vector<std::string> differing_keys(const Case& other) const;

  std::string name;         ///< case name: `title` key or the file stem
  std::string source_path;  ///< the file it came from ("" if none)
  std::vector<std::string> overrides;  ///< the --set assignments applied, in order

  const std::map<std::string, Value>& values() const { return values_; }

 private:
  std::map<std::string, Value> values_;
  std::map<std::string, bool> explicitly_set_;
};

/// Read a case file, apply --set overrides, resolve and validate.
/// Throws InputError (missing/unreadable file, invalid TOML, unknown key, wrong type, out of range).
Case load_case(const std::string& path, const std::vector<std::string>& overrides = {});
/// Parse case text (for tests and the fuzzer).
Case parse_case_text(const std::string& text, const std::string& origin = "<string>",
                     const std::vector<std::string>& overrides = {});

}  // namespace granrt
