// Schema: key registry, validation, parsing of --set strings, markdown docs.
#include "granrt/case_schema.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <sstream>

#include "granrt/errors.hpp"

namespace granrt {

const Schema& Schema::granrt() {
  static const Schema schema = [] {
    Schema s;
    add_case_keys(s);
    add_material_keys(s);
    add_geometry_keys(s);
    add_initial_keys(s);
    add_run_keys(s);
    add_diagnostics_keys(s);
    add_continuum_keys(s);
    add_dem_keys(s);
    add_stability_keys(s);
    add_channel_keys(s);
    return s;
  }();
  return schema;
}

KeySpec& Schema::add(KeySpec spec) {
  if (index_.count(spec.name)) throw std::logic_error("schema: duplicate key " + spec.name);
  index_[spec.name] = keys_.size();
  keys_.push_back(std::move(spec));
  return keys_.back();
}

KeySpec& Schema::real(const std::string& name, double def, std::string unit, std::string doc,
                      double min, double max) {
  KeySpec k;
  k.name = name;
  k.type = KeyType::Real;
  k.default_value = def;
  k.unit = std::move(unit);
  k.doc = std::move(doc);
  k.min = min;
  k.max = max;
  return add(std::move(k));
}

KeySpec& Schema::optional_real(const std::string& name, std::string unit, std::string doc,
                               double min, double max) {
  KeySpec k;
  k.name = name;
  k.type = KeyType::Real;
  k.unit = std::move(unit);
  k.doc = std::move(doc);
  k.min = min;
  k.max = max;
  return add(std::move(k));
}

KeySpec& Schema::integer(const std::string& name, long long def, std::string unit, std::string doc,
                         long long min, long long max) {
  KeySpec k;
  k.name = name;
  k.type = KeyType::Integer;
  k.default_value = def;
  k.unit = std::move(unit);
  k.doc = std::move(doc);
  k.min = static_cast<double>(min);
  k.max = static_cast<double>(max);
  return add(std::move(k));
}

KeySpec& Schema::boolean(const std::string& name, bool def, std::string doc) {
  KeySpec k;
  k.name = name;
  k.type = KeyType::Bool;
  k.default_value = def;
  k.unit = "-";
  k.doc = std::move(doc);
  return add(std::move(k));
}

KeySpec& Schema::choice(const std::string& name, const std::string& def,
                        std::vector<std::string> choices, std::string doc) {
  KeySpec k;
  k.name = name;
  k.type = KeyType::String;
  k.default_value = def;
  k.unit = "-";
  k.doc = std::move(doc);
  k.choices = std::move(choices);
  return add(std::move(k));
}

KeySpec& Schema::string(const std::string& name, const std::string& def, std::string doc) {
  KeySpec k;
  k.name = name;
  k.type = KeyType::String;
  k.default_value = def;
  k.unit = "-";
  k.doc = std::move(doc);
  return add(std::move(k));
}

const KeySpec* Schema::find(const std::string& name) const {
  auto it = index_.find(name);
  return it == index_.end() ? nullptr : &keys_[it->second];
}

static size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<size_t> prev(b.size() + 1), cur(b.size() + 1);
  for (size_t j = 0; j <= b.size(); ++j) prev[j] = j;
  for (size_t i = 1; i <= a.size(); ++i) {
    cur[0] = i;
    for (size_t j = 1; j <= b.size(); ++j) {
      size_t sub = prev[j - 1] + (std::tolower(a[i - 1]) == std::tolower(b[j - 1]) ? 0 : 1);
      cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1, sub});
    }
    std::swap(prev, cur);
  }
  return prev[b.size()];
}

std::string Schema::nearest(const std::string& name) const {
  // Compare against full names and against the last component, so that a key
  // put in the wrong section ("geometry.seed") still finds "initial.seed".
  std::string best;
  size_t best_d = std::string::npos;
  const auto leaf = name.substr(name.rfind('.') == std::string::npos ? 0 : name.rfind('.') + 1);
  for (const auto& k : keys_) {
    size_t d = edit_distance(name, k.name);
    const auto kl = k.name.substr(k.name.rfind('.') == std::string::npos ? 0 : k.name.rfind('.') + 1);
    d = std::min(d, edit_distance(leaf, kl) + 1);
    // A key that extends what was typed ("geometry.theta" -> "geometry.theta_deg") is the best guess.
    if (k.name.rfind(name, 0) == 0) d = std::min<size_t>(d, 1);
    if (d < best_d) {
      best_d = d;
      best = k.name;
    }
  }
  return best;
}

std::string type_name(KeyType t) {
  switch (t) {
    case KeyType::Real: return "real";
    case KeyType::Integer: return "integer";
    case KeyType::Bool: return "bool";
    case KeyType::String: return "string";
  }
  return "?";
}

std::string format_value(const Value& v) {
  std::ostringstream os;
  os.precision(17);
  if (auto d = std::get_if<double>(&v)) {
    if (std::isfinite(*d) && *d == std::floor(*d) && std::fabs(*d) < 1e15) {
      os << static_cast<long long>(*d) << ".0";
    } else {
      std::ostringstream s2;
      s2.precision(15);
      s2 << *d;
      // Round-trip check: use 15 digits when exact, else 17.
      if (std::strtod(s2.str().c_str(), nullptr) == *d) return s2.str();
      os << *d;
    }
  } else if (auto i = std::get_if<long long>(&v)) {
    os << *i;
  } else if (auto b = std::get_if<bool>(&v)) {
    os << (*b ? "true" : "false");
  } else {
    // TOML basic string: escape quotes, backslashes and every control character,
    // so that any string (multi-line descriptions too) round-trips.
    os << '"';
    for (unsigned char c : std::get<std::string>(v)) {
      switch (c) {
        case '"': os << "\\\""; break;
        case '\\': os << "\\\\"; break;
        case '\n': os << "\\n"; break;
        case '\t': os << "\\t"; break;
        case '\r': os << "\\r"; break;
        case '\b': os << "\\b"; break;
        case '\f': os << "\\f"; break;
        default:
          if (c < 0x20 || c == 0x7f) {
            char buf[8];
            std::snprintf(buf, sizeof buf, "\\u%04x", c);
            os << buf;
          } else {
            os << static_cast<char>(c);
          }
      }
    }
    os << '"';
  }
  return os.str();
}

static std::string range_text(const KeySpec& k) {
  std::ostringstream os;
  os.precision(10);
  if (k.type == KeyType::Bool) return "true or false";
  if (k.type == KeyType::String) {
    if (k.choices.empty()) return "any string";
    std::string s;
    for (size_t i = 0; i < k.choices.size(); ++i) s += (i ? " | " : "") + ("\"" + k.choices[i] + "\"");
    return s;
  }
  const bool lo = std::isfinite(k.min), hi = std::isfinite(k.max);
  if (!lo && !hi) return "any finite number";
  if (lo) os << (k.min_inclusive ? "[" : "(") << k.min;
  else os << "(-inf";
  os << ", ";
  if (hi) os << k.max << (k.max_inclusive ? "]" : ")");
  else os << "inf)";
  return os.str();
}

void Schema::validate(const KeySpec& k, const Value& v) const {
  auto fail = [&](const std::string& why) {
    throw InputError("key '" + k.name + "' = " + format_value(v) + ": " + why + " (allowed: " +
                     range_text(k) + (k.unit.empty() || k.unit == "-" ? "" : ", unit " + k.unit) + ")");
  };
  switch (k.type) {
    case KeyType::Real: {
      const double* d = std::get_if<double>(&v);
      if (!d) fail("expected a real number, got a " + std::string(std::holds_alternative<bool>(v) ? "bool" : std::holds_alternative<std::string>(v) ? "string" : "integer"));
      if (!std::isfinite(*d)) fail("not a finite number");
      if (*d < k.min || (*d == k.min && !k.min_inclusive)) fail("below the allowed range");
      if (*d > k.max || (*d == k.max && !k.max_inclusive)) fail("above the allowed range");
      break;
    }
    case KeyType::Integer: {
      const long long* i = std::get_if<long long>(&v);
      if (!i) fail("expected an integer");
      if (static_cast<double>(*i) < k.min) fail("below the allowed range");
      if (static_cast<double>(*i) > k.max) fail("above the allowed range");
      break;
    }
    case KeyType::Bool:
      if (!std::holds_alternative<bool>(v)) fail("expected true or false");
      break;
    case KeyType::String: {
      const std::string* s = std::get_if<std::string>(&v);
      if (!s) fail("expected a string");
      if (s->size() > 10000) fail("longer than 10000 characters");
      if (!k.choices.empty() && std::find(k.choices.begin(), k.choices.end(), *s) == k.choices.end())
        fail("not one of the allowed values");
      break;
    }
  }
}

Value Schema::parse_string(const KeySpec& k, const std::string& text) const {
  auto bad = [&](const std::string& what) {
    throw InputError("--set " + k.name + "=" + text + ": " + what + " (allowed: " + range_text(k) + ")");
  };
  switch (k.type) {
    case KeyType::Real: {
      char* end = nullptr;
      errno = 0;
      double d = std::strtod(text.c_str(), &end);
      if (text.empty() || end != text.c_str() + text.size()) bad("not a number");
      return d;
    }
    case KeyType::Integer: {
      char* end = nullptr;
      errno = 0;
      long long i = std::strtoll(text.c_str(), &end, 10);
      if (text.empty() || end != text.c_str() + text.size() || errno == ERANGE) bad("not an integer");
      return i;
    }
    case KeyType::Bool:
      if (text == "true" || text == "1" || text == "on" || text == "yes") return true;
      if (text == "false" || text == "0" || text == "off" || text == "no") return false;
      bad("not a bool");
      break;
    case KeyType::String: {
      std::string s = text;
      if (s.size() >= 2 && ((s.front() == '"' && s.back() == '"') || (s.front() == '\'' && s.back() == '\'')))
        s = s.substr(1, s.size() - 2);
      return s;
    }
  }
  return text;
}

std::string Schema::markdown() const {
  std::ostringstream os;
  std::string section = "\x01";
  for (const auto& k : keys_) {
    auto dot = k.name.rfind('.');
    std::string sec = dot == std::string::npos ? "" : k.name.substr(0, dot);
    if (sec != section) {
      section = sec;
      os << "\n### " << (sec.empty() ? "top level" : "[" + sec + "]") << "\n\n";
      os << "| key | type | default | unit | allowed | meaning |\n|---|---|---|---|---|---|\n";
    }
    std::string def = k.default_value ? format_value(*k.default_value) : "unset";
    if (k.derived_default) def = "derived: " + k.derived_doc;
    std::string leaf = dot == std::string::npos ? k.name : k.name.substr(dot + 1);
    std::string doc = k.doc;
    std::replace(doc.begin(), doc.end(), '|', '/');
    std::string range = range_text(k);
    std::string r2;
    for (char c : range) r2 += (c == '|') ? std::string("\\|") : std::string(1, c);
    os << "| `" << leaf << "` | " << type_name(k.type) << " | `" << def << "` | " << k.unit << " | " << r2
       << " | " << doc << " |\n";
  }
  return os.str();
}

}  // namespace granrt
