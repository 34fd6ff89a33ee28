// Reader of benchmarks/<name>/tolerances.toml (benchmark_spec.hpp).
#include "benchmark_spec.hpp"

#include <cmath>
#include <initializer_list>

#include <toml.hpp>

#include "granrt/errors.hpp"
#include "granrt/toml_error.hpp"

namespace granrt::benchmarks {

namespace fs = std::filesystem;

double QuantitySpec::tolerance(double reference_value) const {
  return absolute + relative * std::abs(reference_value);
}

bool QuantitySpec::passes(double value, double reference_value) const {
  return std::isfinite(value) && std::fabs(value - reference_value) <= tolerance(reference_value);
}

namespace {

// Every key of a table must be one the reader knows: a misspelt tolerance (`relativ = 0.01`)
// would otherwise be dropped and the quantity judged against another tolerance than the one written.
void check_keys(const toml::value& table, std::initializer_list<const char*> allowed, const std::string& where) {
  for (const auto& [key, v] : table.as_table()) {
    bool known = false;
    for (const char* a : allowed) known = known || key == a;
    if (known) continue;
    std::string list;
    for (const char* a : allowed) list += (list.empty() ? "" : ", ") + std::string(a);
    throw InputError(where + ": unknown key '" + key + "' (allowed: " + list + ")");
  }
}

std::string text(const toml::value& t, const std::string& key, const std::string& where, const std::string& fallback) {
  if (!t.contains(key)) return fallback;
  const toml::value& v = t.at(key);
  if (!v.is_string()) throw InputError(where + ": '" + key + "' must be a string");
  return v.as_string();
}

std::string required_text(const toml::value& t, const std::string& key, const std::string& where) {
  if (!t.contains(key)) throw InputError(where + ": no '" + key + "'");
  return text(t, key, where, "");
}

// A number, integer or floating (`absolute = 1` means 1.0).
double number(const toml::value& t, const std::string& key, const std::string& where, double fallback) {
  if (!t.contains(key)) return fallback;
  const toml::value& v = t.at(key);
  if (v.is_integer()) return static_cast<double>(v.as_integer());
  if (v.is_floating()) return v.as_floating();
  throw InputError(where + ": '" + key + "' must be a number");
}

ReferenceSpec read_reference(const toml::value& q, const std::string& where) {
  if (!q.contains("reference")) throw InputError(where + ": no 'reference'");
  const toml::value& r = q.at("reference");
  const std::string at = where + ".reference";
  if (!r.is_table()) throw InputError(at + ": must be a table, e.g. { value = 0.0, source = \"...\" }");
  check_keys(r, {"value", "source", "csv", "series", "analytic"}, at);
  const int kinds = r.contains("value") + r.contains("csv") + r.contains("series") + r.contains("analytic");
  if (kinds != 1) throw InputError(at + ": needs exactly one of value, csv, series, analytic");
  ReferenceSpec s;
  if (r.contains("value")) {
    s.kind = ReferenceSpec::Kind::value;
    s.value = number(r, "value", at, 0.0);
    s.source = text(r, "source", at, "");
  } else if (r.contains("csv")) {
    s.kind = ReferenceSpec::Kind::csv;
    s.name = text(r, "csv", at, "");
  } else if (r.contains("series")) {
    s.kind = ReferenceSpec::Kind::series;
    s.name = text(r, "series", at, "");
  } else {
    s.kind = ReferenceSpec::Kind::analytic;
    s.name = text(r, "analytic", at, "");
  }
  return s;
}

QuantitySpec read_quantity(const toml::value& q, const std::string& file) {
  if (!q.is_table()) throw InputError(file + ": every [[quantity]] must be a table");
  QuantitySpec s;
  s.name = required_text(q, "name", file + " [[quantity]]");
  const std::string where = file + " quantity '" + s.name + "'";
  check_keys(q, {"name", "measure", "input", "reference", "absolute", "relative", "why"}, where);
  s.measure = required_text(q, "measure", where);
  s.input = text(q, "input", where, "");
  s.reference = read_reference(q, where);
  s.absolute = number(q, "absolute", where, 0.0);
  s.relative = number(q, "relative", where, 0.0);
  if (!(s.absolute >= 0 && s.relative >= 0) || (s.absolute == 0 && s.relative == 0))
    throw InputError(where + ": needs a positive 'absolute' or 'relative' tolerance");
  s.why = text(q, "why", where, "");
  if (s.why.empty()) throw InputError(where + ": a tolerance needs its justification ('why')");
  return s;
}

}  // namespace

BenchmarkSpec read_benchmark_spec(const fs::path& dir) {
  const fs::path file = dir / "tolerances.toml";
  if (!fs::exists(file)) throw InputError(file.string() + ": no such file");
  toml::value root;
  try {
    root = toml::parse(file.string());
  } catch (const std::exception& e) {
    throw InputError("invalid TOML in " + file.string() + toml_error_one_line(e.what()));
  }
  const std::string where = file.string();
  check_keys(root, {"command", "args", "known_failing", "quantity"}, where);
  BenchmarkSpec b;
  b.dir = dir;
  b.name = fs::weakly_canonical(dir).filename().string();
  b.command = text(root, "command", where, "continuum");
  if (root.contains("args")) {
    const toml::value& args = root.at("args");
    if (!args.is_array()) throw InputError(where + ": 'args' must be an array of strings");
    for (const toml::value& a : args.as_array()) {
      if (!a.is_string()) throw InputError(where + ": 'args' must be an array of strings");
      b.args.push_back(a.as_string());
    }
  }
  b.known_failing = text(root, "known_failing", where, "");
  if (root.contains("quantity")) {
    const toml::value& qs = root.at("quantity");
    if (!qs.is_array()) throw InputError(where + ": 'quantity' must be an array of tables ([[quantity]])");
    for (const toml::value& q : qs.as_array()) b.quantities.push_back(read_quantity(q, where));
  }
  if (b.quantities.empty()) throw InputError(where + ": no [[quantity]]");
  return b;
}

}  // namespace granrt::benchmarks
