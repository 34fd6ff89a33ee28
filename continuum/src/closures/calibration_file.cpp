// Calibration file parser and validator (see closures/calibration_file.hpp).
#include "granrt/continuum/closures/calibration_file.hpp"

#include <algorithm>
#include <climits>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <toml.hpp>
#include <unistd.h>

#include "granrt/errors.hpp"
#include "granrt/toml_error.hpp"

namespace fs = std::filesystem;

namespace granrt::continuum {

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();

std::string fnv1a_hex(const std::string& s) {
  unsigned long long h = 1469598103934665603ULL;
  for (unsigned char ch : s) {
    h ^= ch;
    h *= 1099511628211ULL;
  }
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", h);
  return buf;
}

std::string range_text(const CalibrationEntrySpec& s) {
  std::ostringstream os;
  os << (s.min_inclusive ? "[" : "(") << s.min << ", " << s.max << (s.max_inclusive ? "]" : ")");
  return os.str();
}

/// Walk a dotted path ("segregation.C_size") through nested tables; nullptr if absent.
const toml::value* find_path(const toml::value& root, const std::string& dotted) {
  const toml::value* v = &root;
  std::stringstream ss(dotted);
  std::string part;
  while (std::getline(ss, part, '.')) {
    if (!v->is_table() || !v->contains(part)) return nullptr;
    v = &v->as_table().at(part);
  }
  return v;
}

bool is_number(const toml::value& v) { return v.is_floating() || v.is_integer(); }
double as_number(const toml::value& v) {
  return v.is_floating() ? v.as_floating() : static_cast<double>(v.as_integer());
}
}  // namespace

bool calibration_entry_used(const std::string& name, const std::string& segregation_law, bool pressure_weakening,
                            bool inertial_dependence) {
  if (name == "segregation.n_I") return inertial_dependence;
  if (name == "segregation.C_size_c" || name == "segregation.C_dens_c") return segregation_law == "duan";
  if (name == "segregation.beta_size" || name == "segregation.beta_dens") return segregation_law == "asymmetric";
  if (name == "segregation.C_p") return pressure_weakening;
  if (name == "diffusion.kappa_collective") return false;  // optional: absent means 0
  if (name == "segregation.C_SI") return false;             // optional: absent means 0
  if (name == "segregation.C_SI_rho") return false;         // optional: absent means 0
  if (name == "segregation.C_wall") return false;           // optional: absent means 0
  if (name == "segregation.l_wall") return false;           // optional: absent means 1
  return true;
}

const std::vector<CalibrationEntrySpec>& calibration_entry_specs() {
  static const std::vector<CalibrationEntrySpec> specs = {
      {"rheology.mu_s", "-", 0.0, 2.0, false, false, "static friction coefficient of mu(I)"},
      {"rheology.mu_2", "-", 0.0, 3.0, false, false, "limiting friction coefficient of mu(I) (> mu_s)"},
      {"rheology.I_0", "-", 0.0, 10.0, false, false, "inertial-number scale of mu(I)"},
      {"packing.phi_small", "-", 0.3, 0.74, false, false, "solid fraction of the flowing pure small phase"},
      {"packing.phi_large", "-", 0.3, 0.74, false, false, "solid fraction of the flowing pure large phase"},
      {"packing.mix_excess", "-", -0.2, 0.2, true, true, "phi(1/2) - (phi_small + phi_large)/2"},
      {"segregation.C_size", "-", 0.0, 5.0, true, true, "size-segregation coefficient: S_size = C_size l ln R_d"},
      {"segregation.C_dens", "-", 0.0, 5.0, true, true, "density-segregation coefficient: S_dens = C_dens l ln R_rho"},
      {"segregation.C_size_c", "-", -10.0, 10.0, true, true, "duan law: c-slope of the size coefficient"},
      {"segregation.C_dens_c", "-", -10.0, 10.0, true, true, "duan law: c-slope of the density coefficient"},
      {"segregation.beta_size", "-", -10.0, 10.0, true, true, "asymmetric law: c-exponent of the size term"},
      {"segregation.beta_dens", "-", -10.0, 10.0, true, true, "asymmetric law: c-exponent of the density term"},
      {"segregation.C_p", "-", 0.0, 1e6, false, true, "pressure-weakening scale p_ref = C_p rho_p g d_bar"},
      {"segregation.n_I", "-", -5.0, 5.0, true, true, "inertial-number exponent: w_s ∝ (I / 0.1)^(-n_I)"},
      {"segregation.C_SI", "-", -1.0, 1.0, true, true,
       "column term: w_s += C_SI sqrt(g d_small) ln(1 - SI_col), SI_col the column's segregation index "
       "(optional, 0)"},
      {"segregation.C_SI_rho", "-", -1.0, 1.0, true, true,
       "density-ratio slope of the column term: its strength is C_SI + C_SI_rho ln R_rho (optional, 0)"},
      {"segregation.C_wall", "-", -1.0, 1.0, true, true,
       "basal wall term: w_s += C_wall sqrt(g d_small) exp(-zeta / (l_wall d_small)), zeta the height above the base "
       "(optional, 0)"},
      {"segregation.l_wall", "-", 0.0, 20.0, false, true, "decay length of the basal wall term over d_small (optional, 1)"},
      {"diffusion.kappa_x", "-", 0.0, 10.0, true, true, "diffusivity coefficient across the flow: D_x = kappa_x gammadot d_bar^2"},
      {"diffusion.kappa_z", "-", 0.0, 10.0, true, true, "diffusivity coefficient normal to the bed: D_z = kappa_z gammadot d_bar^2"},
      {"diffusion.kappa_collective", "-", -10.0, 10.0, true, true,
       "collective diffusivity normal to the bed: D_z = (kappa_z + kappa_collective c (1 - c)) gammadot d_bar^2, "
       "kappa_z + kappa_collective / 4 > 0 (optional, 0)"},
      {"viscosity.factor", "-", 0.0, 1e6, false, true, "transverse viscosity over the secant mu(I) viscosity"},
      {"viscosity.surface_layer", "d_bar", 0.0, 10.0, false, true, "free-surface regularisation depth of the viscosity"},
  };
  return specs;
}

std::string CalibrationFile::describe() const {
  return "calibration '" + name + "' (" + path + ", fnv1a " + content_hash + ")";
}

std::vector<std::string> extrapolation_warnings(const CalibrationFile& cal, double density_ratio, double base_pressure_pa) {
  std::vector<std::string> out;
  const auto it = cal.entries.find("segregation.C_size");
  if (it == cal.entries.end()) return out;
  const std::string& fr = it->second.fit_range;
  if (const auto a = fr.find("R_rho in {"); a != std::string::npos) {
    const auto b = fr.find('}', a);
    std::stringstream ss(fr.substr(a + 10, b - a - 10));
    double lo = 1e300, hi = -1e300;
    for (std::string v; std::getline(ss, v, ',');) {
      const double x = std::strtod(v.c_str(), nullptr);
      lo = std::min(lo, x), hi = std::max(hi, x);
    }
    if (lo <= hi && (density_ratio < lo * (1 - 1e-9) || density_ratio > hi * (1 + 1e-9))) {
      std::ostringstream os;
      os << "extrapolation: density ratio " << density_ratio << " outside the segregation fit's R_rho range [" << lo
         << ", " << hi << "] (" << cal.describe() << ")";
      out.push_back(os.str());
    }
  }
  if (const auto a = fr.find("p in ["); a != std::string::npos) {
    const auto comma = fr.find(',', a);
    const double hi = std::strtod(fr.c_str() + comma + 1, nullptr);
    if (hi > 0 && base_pressure_pa > hi) {
      std::ostringstream os;
      os << "extrapolation: base pressure " << base_pressure_pa << " Pa above the segregation fit's largest p = " << hi
         << " Pa (" << cal.describe() << ")";
      out.push_back(os.str());
    }
  }
  return out;
}

CalibrationFile parse_calibration_text(const std::string& text, const std::string& origin) {
  if (const long long bad = first_invalid_utf8(text); bad >= 0)
    throw InputError("calibration file '" + origin + "': invalid TOML: not valid UTF-8 at byte " + std::to_string(bad));
  toml::value root;
  try {
    std::istringstream is(text);
    root = toml::parse(is, origin);
  } catch (const std::exception& e) {
    throw InputError("calibration file '" + origin + "': invalid TOML" + toml_error_one_line(e.what()));
  }
  auto fail = [&](const std::string& entry, const std::string& why) -> void {
    throw InputError("calibration file '" + origin + "', entry '" + entry + "': " + why);
  };
  auto get_string = [&](const std::string& key, const std::vector<std::string>& allowed) -> std::string {
    const toml::value* v = find_path(root, key);
    if (!v) fail(key, "missing");
    if (!v->is_string()) fail(key, "must be a string");
    std::string s = v->as_string().str;
    if (!allowed.empty()) {
      bool ok = false;
      std::string list;
      for (const auto& a : allowed) {
        ok = ok || a == s;
        list += (list.empty() ? "" : ", ") + ("\"" + a + "\"");
      }
      if (!ok) fail(key, "\"" + s + "\" is not one of " + list);
    }
    return s;
  };
  auto get_bool = [&](const std::string& key) -> bool {
    const toml::value* v = find_path(root, key);
    if (!v) fail(key, "missing");
    if (!v->is_boolean()) fail(key, "must be true or false");
    return v->as_boolean();
  };
  auto get_bool_or = [&](const std::string& key, bool def) -> bool {  // optional switch
    return find_path(root, key) ? get_bool(key) : def;
  };

  CalibrationFile cal;
  cal.path = origin;
  cal.content_hash = fnv1a_hex(text);
  if (get_string("format", {"granrt-calibration"}).empty()) fail("format", "empty");
  {
    const toml::value* v = find_path(root, "version");
    if (!v) fail("version", "missing");
    if (!v->is_integer() || v->as_integer() != 1) fail("version", "only version = 1 is understood");
  }
  cal.name = get_string("name", {});
  if (const toml::value* d = find_path(root, "description"); d && d->is_string()) cal.description = d->as_string().str;

  // Switches first: they decide which numeric entries are required.
  const std::string law = get_string("segregation.law", {"fan", "duan", "asymmetric"});
  const std::string len = get_string("segregation.length_scale", {"d_small", "d_bar"});
  const bool weak = get_bool("segregation.pressure_weakening");
  const bool inertial = get_bool_or("segregation.inertial_dependence", false);
  const std::string weakens =
      find_path(root, "segregation.pressure_weakens") ? get_string("segregation.pressure_weakens", {"both", "size"}) : "both";
  const std::string visc = get_string("viscosity.law", {"secant"});
  cal.settings["segregation.law"] = law;
  cal.settings["segregation.length_scale"] = len;
  cal.settings["segregation.pressure_weakening"] = weak ? "true" : "false";
  cal.settings["segregation.inertial_dependence"] = inertial ? "true" : "false";
  cal.settings["segregation.pressure_weakens"] = weakens;
  cal.settings["viscosity.law"] = visc;

  for (const auto& spec : calibration_entry_specs()) {
    const bool needed = calibration_entry_used(spec.name, law, weak, inertial);
    const toml::value* t = find_path(root, spec.name);
    if (!t) {
      if (needed) fail(spec.name, "missing (" + spec.doc + ")");
      continue;
    }
    if (!t->is_table()) fail(spec.name, "must be a table with value, stderr, units, source, provenance");
    CalibrationEntry e;
    auto field = [&](const char* f) -> const toml::value* {
      return t->contains(f) ? &t->as_table().at(f) : nullptr;
    };
    const toml::value* val = field("value");
    if (!val) fail(spec.name, "field 'value' missing");
    if (!is_number(*val)) fail(spec.name, "field 'value' must be a number");
    e.value = as_number(*val);
    const toml::value* se = field("stderr");
    if (!se) fail(spec.name, "field 'stderr' missing (0 for literature values)");
    if (!is_number(*se)) fail(spec.name, "field 'stderr' must be a number");
    e.std_error = as_number(*se);
    for (const char* f : {"units", "source", "provenance"}) {
      const toml::value* s = field(f);
      if (!s) fail(spec.name, std::string("field '") + f + "' missing");
      if (!s->is_string() || s->as_string().str.empty()) fail(spec.name, std::string("field '") + f + "' must be a non-empty string");
    }
    e.units = field("units")->as_string().str;
    e.source = field("source")->as_string().str;
    e.provenance = field("provenance")->as_string().str;
    if (const toml::value* fr = field("fit_range"); fr && fr->is_string()) e.fit_range = fr->as_string().str;

    if (!std::isfinite(e.value)) fail(spec.name, "value is not finite");
    const bool lo_ok = spec.min_inclusive ? e.value >= spec.min : e.value > spec.min;
    const bool hi_ok = spec.max_inclusive ? e.value <= spec.max : e.value < spec.max;
    if (!lo_ok || !hi_ok) {
      std::ostringstream os;
      os << "value " << e.value << " out of range " << range_text(spec) << " (" << spec.doc << ")";
      fail(spec.name, os.str());
    }
    if (!(e.std_error >= 0.0) || !std::isfinite(e.std_error)) fail(spec.name, "stderr must be finite and >= 0");
    if (e.units != spec.units) fail(spec.name, "units \"" + e.units + "\", expected \"" + spec.units + "\"");
    cal.entries[spec.name] = e;
  }

  auto val = [&](const std::string& n, double def) {
    auto it = cal.entries.find(n);
    return it == cal.entries.end() ? def : it->second.value;
  };
  cal.mu_of_i = {val("rheology.mu_s", 0), val("rheology.mu_2", 0), val("rheology.I_0", 0)};
  if (!(cal.mu_of_i.mu_2 > cal.mu_of_i.mu_s))
    fail("rheology.mu_2", "must exceed rheology.mu_s (" + std::to_string(cal.mu_of_i.mu_2) + " <= " +
                              std::to_string(cal.mu_of_i.mu_s) + ")");
  cal.packing = {val("packing.phi_small", 0), val("packing.phi_large", 0), val("packing.mix_excess", 0)};
  cal.packing.validate("calibration file '" + origin + "', entry 'packing.mix_excess'");
  SegregationVelocity& s = cal.segregation;
  s.law = law == "fan" ? SegregationLaw::fan : law == "duan" ? SegregationLaw::duan : SegregationLaw::asymmetric;
  s.length = len == "d_small" ? SegregationLength::d_small : SegregationLength::d_bar;
  s.C_size = val("segregation.C_size", 0);
  s.C_dens = val("segregation.C_dens", 0);
  s.C_size_c = val("segregation.C_size_c", 0);
  s.C_dens_c = val("segregation.C_dens_c", 0);
  s.beta_size = val("segregation.beta_size", 0);
  s.beta_dens = val("segregation.beta_dens", 0);
  s.pressure_weakening = weak;
  s.C_p = val("segregation.C_p", 1.0);
  s.inertial_dependence = inertial;
  s.weaken_size_only = weakens == "size";
  s.n_I = val("segregation.n_I", 0.0);
  s.C_SI = val("segregation.C_SI", 0.0);
  s.C_SI_rho = val("segregation.C_SI_rho", 0.0);
  s.C_wall = val("segregation.C_wall", 0.0);
  s.l_wall = val("segregation.l_wall", 1.0);
  cal.diffusivity = {val("diffusion.kappa_x", 0), val("diffusion.kappa_z", 0), val("diffusion.kappa_collective", 0)};
  // Uphill (negative) collective diffusion is admissible while D_z stays positive at every c
  // (its minimum is at c = 1/2): else the transport equation is ill-posed.
  if (cal.diffusivity.kappa_collective < 0 && !(cal.diffusivity.kappa_z + 0.25 * cal.diffusivity.kappa_collective > 0))
    fail("diffusion.kappa_collective", "kappa_z + kappa_collective / 4 = " +
                                           std::to_string(cal.diffusivity.kappa_z + 0.25 * cal.diffusivity.kappa_collective) +
                                           " <= 0: D_z would be negative at c = 1/2");
  cal.viscosity = {val("viscosity.factor", 1.0), val("viscosity.surface_layer", 0.5)};
  return cal;
}

static std::string exe_dir() {
  char buf[PATH_MAX];
  const ssize_t n = readlink("/proc/self/exe", buf, sizeof buf - 1);
  if (n <= 0) return "";
  buf[n] = '\0';
  return fs::path(buf).parent_path().string();
}

// A bare name (no directory, no extension) that names nothing here is a calibration kept in the
// repository's calibration/; anything else is a path (an existing file or directory of that name
// wins, so its own message says what is wrong with it).
bool is_shipped_calibration_name(const std::string& s) {
  std::error_code ec;
  return !s.empty() && s.find('/') == std::string::npos && !fs::path(s).has_extension() && !fs::exists(s, ec);
}

std::string named_calibration_path(const std::string& name) {
  const std::string file = name + ".toml";
  std::vector<std::string> candidates;
  if (const char* env = std::getenv("GRANRT_CALIBRATION_DIR"); env && *env)
    candidates.push_back((fs::path(env) / file).string());
#ifdef GRANRT_CALIBRATION_SOURCE_DIR
  candidates.push_back((fs::path(GRANRT_CALIBRATION_SOURCE_DIR) / file).string());
#endif
  if (const std::string e = exe_dir(); !e.empty()) {
    candidates.push_back((fs::path(e) / ".." / ".." / "calibration" / file).lexically_normal().string());
    candidates.push_back((fs::path(e) / ".." / "share" / "granrt" / "calibration" / file).lexically_normal().string());
  }
  for (const auto& c : candidates)
    if (fs::is_regular_file(c)) return c;
  std::string list;
  for (const auto& c : candidates) list += (list.empty() ? "" : ", ") + c;
  throw InputError("continuum.calibration = \"" + name + "\": calibration/" + file + " not found (searched: " + list + ")");
}

std::string default_calibration_path() { return named_calibration_path("default"); }

CalibrationFile load_calibration(const std::string& path_or_default) {
  const std::string path =
      is_shipped_calibration_name(path_or_default) ? named_calibration_path(path_or_default) : path_or_default;
  std::error_code ec;
  if (!fs::exists(path, ec)) throw InputError("calibration file '" + path + "' does not exist (continuum.calibration)");
  if (fs::is_directory(path, ec))
    throw InputError("calibration file '" + path + "' is a directory, not a file (continuum.calibration)");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError("calibration file '" + path + "': cannot be read (continuum.calibration)");
  std::ostringstream ss;
  ss << in.rdbuf();
  return parse_calibration_text(ss.str(), path);
}

}  // namespace granrt::continuum
