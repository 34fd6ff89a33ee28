// Case: load, override, validate and serialise a case file (toml11).
#include "granrt/case.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <toml.hpp>

#include "granrt/errors.hpp"
#include "granrt/toml_error.hpp"

namespace fs = std::filesystem;

namespace granrt {

Case::Case() {
  for (const auto& k : Schema::granrt().keys())
    if (k.default_value) values_[k.name] = *k.default_value;
}

static const KeySpec& spec_or_throw(const std::string& key) {
  const KeySpec* k = Schema::granrt().find(key);
  if (!k) throw InputError("unknown key '" + key + "' (nearest valid key: '" + Schema::granrt().nearest(key) + "')");
  return *k;
}

const Value& Case::value(const std::string& key) const {
  auto it = values_.find(key);
  if (it == values_.end()) {
    spec_or_throw(key);
    throw std::logic_error("case key '" + key + "' is unset (optional key read without has())");
  }
  return it->second;
}

double Case::real(const std::string& key) const { return std::get<double>(value(key)); }
long long Case::integer(const std::string& key) const { return std::get<long long>(value(key)); }
bool Case::flag(const std::string& key) const { return std::get<bool>(value(key)); }
const std::string& Case::str(const std::string& key) const { return std::get<std::string>(value(key)); }
bool Case::has(const std::string& key) const { return values_.count(key) > 0; }

double Case::length_unit_m() const {
  return str("geometry.length_unit") == "m" ? 1.0 : real("material.d_small");
}

double Case::length_m(const std::string& key) const { return real(key) * length_unit_m(); }

void Case::set(const std::string& key, const Value& v_in) {
  const KeySpec& k = spec_or_throw(key);
  Value v = v_in;
  // An integer literal is a fine real number ("H = 20").
  if (k.type == KeyType::Real && std::holds_alternative<long long>(v))
    v = static_cast<double>(std::get<long long>(v));
  Schema::granrt().validate(k, v);
  values_[key] = v;
  explicitly_set_[key] = true;
}

void Case::set_from_string(const std::string& assignment) {
  auto eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0)
    throw InputError("--set '" + assignment + "': expected KEY=VALUE, e.g. --set geometry.theta_deg=24");
  std::string key = assignment.substr(0, eq);
  std::string text = assignment.substr(eq + 1);
  const KeySpec& k = spec_or_throw(key);
  set(key, Schema::granrt().parse_string(k, text));
  overrides.push_back(assignment);
}

void Case::unset(const std::string& key) {
  const KeySpec& k = spec_or_throw(key);
  if (k.default_value) throw InputError("key '" + key + "' cannot be unset (it has a default)");
  values_.erase(key);
  explicitly_set_.erase(key);
}

void Case::resolve() {
  for (const auto& k : Schema::granrt().keys()) {
    if (k.derived_default && !explicitly_set_.count(k.name)) {
      Value v = k.derived_default(*this);
      Schema::granrt().validate(k, v);
      values_[k.name] = v;
    }
  }
  // Cross-key constraints.
  if (real("run.output_interval") > real("run.t_end"))
    throw InputError("key 'run.output_interval' = " + format_value(value("run.output_interval")) +
                     " is longer than run.t_end = " + format_value(value("run.t_end")) +
                     " (allowed: at most t_end)");
  if (real("stability.lambda_min") >= real("stability.lambda_max"))
    throw InputError("key 'stability.lambda_min' must be below stability.lambda_max");
  const double H = real("geometry.H") * length_unit_m();
  if (str("initial.kind") == "two_layer" && real("initial.perturbation_wavelength") > 0) {
    // The sinusoid must be periodic in W, or the periodic box gets a kink.
    const double ratio = real("geometry.W") / real("initial.perturbation_wavelength");
    if (std::fabs(ratio - std::round(ratio)) > 1e-9)
      throw InputError("key 'initial.perturbation_wavelength' = " + format_value(value("initial.perturbation_wavelength")) +
                       ": W / perturbation_wavelength = " + std::to_string(ratio) +
                       " must be an integer (the box is periodic in x)");
  }
  if ((str("initial.kind") == "fields") != !str("initial.fields_file").empty())
    throw InputError(str("initial.kind") == "fields"
                         ? "key 'initial.kind' = \"fields\" needs initial.fields_file (a RUN/fields/NNNNNN.h5 snapshot)"
                         : "key 'initial.fields_file' is set but initial.kind = \"" + str("initial.kind") +
                               "\" (allowed: only with initial.kind = \"fields\")");
  if (str("initial.noise_kind") == "grains" && str("initial.kind") != "homogeneous")
    throw InputError("key 'initial.noise_kind' = \"grains\" is for initial.kind = \"homogeneous\" (not \"" +
                     str("initial.kind") + "\": a two-layer start is seeded by initial.noise, a fields start by its source)");
  if (str("initial.noise_kind") == "modes") {
    if (str("initial.kind") != "two_layer")
      throw InputError("key 'initial.noise_kind' = \"modes\" is for initial.kind = \"two_layer\" (not \"" +
                       str("initial.kind") + "\")");
    // Modes m = 1..M with W/m >= H/4 all at amplitude initial.noise: the interface moves by at
    // most M noise H, which must stay inside the layer.
    const double M = std::floor(4.0 * real("geometry.W") / real("geometry.H"));
    const double h0 = real("initial.interface_height");
    if (M * real("initial.noise") >= std::min(h0, 1.0 - h0))
      throw InputError("key 'initial.noise' = " + std::to_string(real("initial.noise")) + " with noise_kind = \"modes\": " +
                       std::to_string(static_cast<int>(M)) + " modes of that amplitude can move the interface by up to " +
                       std::to_string(M * real("initial.noise")) + " H, out of the layer (interface_height " +
                       std::to_string(h0) + ")");
  }
  (void)H;
  if (name.empty()) name = str("title");
}

// ---- TOML reading ----------------------------------------------------------

static Value toml_to_value(const toml::value& v, const std::string& key) {
  switch (v.type()) {
    case toml::value_t::floating: return v.as_floating();
    case toml::value_t::integer: return static_cast<long long>(v.as_integer());
    case toml::value_t::boolean: return v.as_boolean();
    case toml::value_t::string: return std::string(v.as_string().str);
    default:
    {
      std::ostringstream t;
      t << v.type();
      throw InputError("key '" + key + "': unsupported TOML value type (" + t.str() +
                       "); expected a number, bool or string");
    }
  }
}

static void flatten(const toml::value& table, const std::string& prefix, Case& c) {
  for (const auto& [k, v] : table.as_table()) {
    const std::string key = prefix.empty() ? k : prefix + "." + k;
    if (v.is_table()) {
      // A known leaf key given as a table is a type error, not an unknown section.
      if (Schema::granrt().find(key))
        throw InputError("key '" + key + "': expected a value, got a table");
      bool any = false;
      for (const auto& spec : Schema::granrt().keys())
        if (spec.name.rfind(key + ".", 0) == 0) any = true;
      if (!any)
        throw InputError("unknown section '[" + key + "]' (nearest valid key: '" + Schema::granrt().nearest(key) + "')");
      flatten(v, key, c);
    } else {
      if (!Schema::granrt().find(key))
        throw InputError("unknown key '" + key + "' (nearest valid key: '" + Schema::granrt().nearest(key) + "')");
      c.set(key, toml_to_value(v, key));
    }
  }
}

Case parse_case_text(const std::string& text, const std::string& origin, const std::vector<std::string>& overrides) {
  if (const long long bad = first_invalid_utf8(text); bad >= 0)
    throw InputError("invalid TOML in " + origin + ": not valid UTF-8 at byte " + std::to_string(bad));
  toml::value root;
  try {
    std::istringstream is(text);
    root = toml::parse(is, origin);
  } catch (const std::exception& e) {
    throw InputError("invalid TOML in " + origin + toml_error_one_line(e.what()));
  }
  Case c;
  c.source_path = origin;
  flatten(root, "", c);
  for (const auto& o : overrides) c.set_from_string(o);
  c.resolve();
  return c;
}

Case load_case(const std::string& path, const std::vector<std::string>& overrides) {
  std::error_code ec;
  if (!fs::exists(path, ec)) throw InputError("case file '" + path + "' does not exist");
  if (fs::is_directory(path, ec)) throw InputError("case file '" + path + "' is a directory, not a file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError("case file '" + path + "' cannot be read (permission denied?)");
  std::ostringstream ss;
  ss << in.rdbuf();
  if (in.bad()) throw InputError("case file '" + path + "' cannot be read");
  const std::string text = ss.str();
  if (text.find_first_not_of(" \t\r\n") == std::string::npos)
    throw InputError("case file '" + path + "' is empty");
  if (text.find('\0') != std::string::npos) throw InputError("case file '" + path + "' is not a text file (NUL byte)");
  Case c = parse_case_text(text, path, overrides);
  if (c.str("title").empty()) c.name = fs::path(path).stem().string();
  return c;
}

// ---- serialisation ---------------------------------------------------------

std::string Case::to_toml() const {
  std::ostringstream os;
  auto one_line = [](std::string s) {
    for (auto& ch : s)
      if (ch == '\n' || ch == '\r') ch = ' ';
    return s;
  };
  os << "# granrt resolved case '" << one_line(name) << "'";
  if (!source_path.empty()) os << " (from " << one_line(source_path) << ")";
  os << "\n# every key with its value; defaults filled in\n";
  for (const auto& o : overrides) os << "# --set " << one_line(o) << "\n";
  std::string section = "\x01";
  for (const auto& k : Schema::granrt().keys()) {
    auto dot = k.name.rfind('.');
    std::string sec = dot == std::string::npos ? "" : k.name.substr(0, dot);
    std::string leaf = dot == std::string::npos ? k.name : k.name.substr(dot + 1);
    if (sec != section) {
      section = sec;
      if (!sec.empty()) os << "\n[" << sec << "]\n";
    }
    auto it = values_.find(k.name);
    if (it == values_.end()) {
      os << "# " << leaf << " = (unset)\n";
      continue;
    }
    os << leaf << " = " << format_value(it->second);
    if (!k.unit.empty() && k.unit != "-") os << "  # " << k.unit;
    os << "\n";
  }
  return os.str();
}

static std::string fnv1a_hex(const std::string& s) {
  uint64_t h = 1469598103934665603ULL;
  for (unsigned char ch : s) {
    h ^= ch;
    h *= 1099511628211ULL;
  }
  std::ostringstream os;
  os << std::hex;
  os.width(16);
  os.fill('0');
  os << h;
  return os.str();
}

std::string Case::hash(const std::vector<std::string>& ignore_prefixes) const {
  std::string s;
  for (const auto& [k, v] : values_) {
    bool skip = false;
    for (const auto& p : ignore_prefixes)
      if (k.rfind(p, 0) == 0) skip = true;
    if (skip) continue;
    s += k + "=" + format_value(v) + "\n";
  }
  return fnv1a_hex(s);
}

std::vector<std::string> Case::differing_keys(const Case& other) const {
  std::set<std::string> keys;
  for (const auto& [k, v] : values_) keys.insert(k);
  for (const auto& [k, v] : other.values_) keys.insert(k);
  std::vector<std::string> out;
  for (const auto& k : keys) {
    auto a = values_.find(k), b = other.values_.find(k);
    if (a == values_.end() || b == other.values_.end() || !(a->second == b->second)) out.push_back(k);
  }
  return out;
}

}  // namespace granrt
