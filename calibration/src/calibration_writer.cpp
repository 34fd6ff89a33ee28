// Calibration file writer (see calibration_writer.hpp).
#include "granrt/calibration/calibration_writer.hpp"

#include <algorithm>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "granrt/atomic_file.hpp"
#include "granrt/errors.hpp"

namespace fs = std::filesystem;

namespace granrt::calibration {

namespace {

std::string quote(const std::string& s) {
  std::string o = "\"";
  for (char ch : s) {
    if (ch == '"' || ch == '\\') o += '\\';
    if (ch == '\n') {
      o += "\\n";
      continue;
    }
    o += ch;
  }
  return o + "\"";
}

std::string num(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.10g", v);
  std::string s = buf;
  if (s.find_first_of(".eEn") == std::string::npos) s += ".0";  // TOML float, not integer
  return s;
}

const char* section_comment(const std::string& section) {
  if (section == "rheology")
    return "# mu(I) = mu_s + (mu_2 - mu_s) / (I_0 / I + 1), I = gammadot d_bar / sqrt(p / rho_p)";
  if (section == "packing") return "# phi(c) = phi_small (1 - c) + phi_large c + 4 mix_excess c (1 - c)";
  if (section == "segregation")
    return "# Flux F_seg = w_s c (1 - c) along +z (w_s > 0 lifts the large grains).\n"
           "# fan : w_s = gammadot l (C_size ln R_d - C_dens ln R_rho)\n"
           "# duan: w_s = gammadot l [(C_size ln R_d - C_dens ln R_rho) + c (C_size_c ln R_d - C_dens_c ln R_rho)]\n"
           "# asymmetric: w_s = gammadot l [C_size ln R_d e^(beta_size (c - 1/2)) - C_dens ln R_rho e^(beta_dens (c - 1/2))]\n"
           "# pressure_weakening: w_s / (1 + p / (C_p rho_p g d_bar))\n"
           "# pressure_weakens = \"size\": the size term alone is weakened (the density term is not)\n"
           "# inertial_dependence: w_s (I / 0.1)^(-n_I), I = gammadot d_bar / sqrt(p / rho_p) in [1e-3, 10]\n"
           "# C_SI, C_SI_rho (optional): w_s + (C_SI + C_SI_rho ln R_rho) sqrt(g d_small) ln(1 - SI_col), SI_col the column's segregation index\n"
           "# C_wall, l_wall (optional): w_s + C_wall sqrt(g d_small) exp(-zeta / (l_wall d_small)), zeta the height above the base";
  if (section == "diffusion")
    return "# D_x = kappa_x gammadot d_bar^2, D_z = (kappa_z + kappa_collective c (1 - c)) gammadot d_bar^2";
  if (section == "viscosity") return "# eta_t = factor * mu(I) p / gammadot (secant), regularised over surface_layer d_bar";
  return "";
}

}  // namespace

std::string CalibrationProvenance::summary() const {
  std::ostringstream os;
  std::vector<std::string> distinct;
  for (const auto& c : case_names)
    if (std::find(distinct.begin(), distinct.end(), c) == distinct.end()) distinct.push_back(c);
  os << run_dirs.size() << " DEM run" << (run_dirs.size() == 1 ? "" : "s");
  if (!distinct.empty()) {
    os << " of " << distinct.size() << " case" << (distinct.size() == 1 ? "" : "s") << " (";
    for (size_t i = 0; i < distinct.size() && i < 6; ++i) os << (i ? ", " : "") << distinct[i];
    if (distinct.size() > 6) os << ", ...";
    os << ")";
  }
  os << ", listed in [provenance]; granrt " << granrt_version << "; " << date;
  return os.str();
}

std::string repository_relative(const std::string& dir) {
  std::error_code ec;
  const fs::path abs = fs::absolute(dir, ec).lexically_normal();
  const fs::path repo = fs::path(GRANRT_SOURCE_DIR).lexically_normal();
  const fs::path rel = abs.lexically_relative(repo);
  if (ec || rel.empty() || *rel.begin() == "..") return abs.string();
  return rel.string();
}

std::string utc_now_iso8601() {
  const std::time_t t = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

std::string calibration_text(const CalibrationResults& r, const CalibrationProvenance& prov) {
  std::ostringstream os;
  os << "# granrt calibration file: closures of the continuum model (model.md §4).\n"
     << "# Written by granrt calibrate from DEM runs (calibration/README: docs/calibration.md).\n"
     << "# Layout of calibration/default.toml; every coefficient: value, stderr, units, source,\n"
     << "# provenance, fit_range.\n";
  for (const auto& n : r.notes) os << "# " << n << "\n";
  os << "\nformat = \"granrt-calibration\"\nversion = 1\n"
     << "name = " << quote(prov.name) << "\n"
     << "description = " << quote(prov.description.empty() ? "DEM calibration: " + prov.summary() : prov.description)
     << "\n";
  std::string current;
  auto entry_needed = [&](const std::string& name) {
    return continuum::calibration_entry_used(name, r.segregation_law, r.pressure_weakening, r.inertial_dependence);
  };
  for (const auto& spec : continuum::calibration_entry_specs()) {
    const std::string section = spec.name.substr(0, spec.name.find('.'));
    if (section != current) {
      current = section;
      os << "\n# ---------------------------------------------------------------- " << section << "\n"
         << section_comment(section) << "\n";
      if (section == "segregation") {
        os << "[segregation]\nlaw = " << quote(r.segregation_law) << "\nlength_scale = " << quote(r.segregation_length)
           << "\npressure_weakening = " << (r.pressure_weakening ? "true" : "false")
           << "\npressure_weakens = " << quote(r.weaken_size_only ? "size" : "both")
           << "\ninertial_dependence = " << (r.inertial_dependence ? "true" : "false") << "\n";
        if (!r.law_source.empty()) os << "law_source = " << quote(r.law_source) << "\n";
        os << "\n";
      }
      if (section == "viscosity") os << "[viscosity]\nlaw = " << quote(r.viscosity_law) << "\n\n";
    }
    auto it = r.entries.find(spec.name);
    if (it == r.entries.end()) {
      if (entry_needed(spec.name)) throw std::logic_error("calibration_text: entry '" + spec.name + "' missing");
      continue;
    }
    const auto& e = it->second;
    os << "[" << spec.name << "]\n"
       << "value = " << num(e.value) << "\n"
       << "stderr = " << num(e.std_error) << "\n"
       << "units = " << quote(spec.units) << "\n"
       << "source = " << quote(e.source.empty() ? kDemCalibrationSource : e.source) << "\n"
       << "provenance = " << quote(e.provenance.empty() ? prov.summary() : e.provenance) << "\n";
    if (!e.fit_range.empty()) os << "fit_range = " << quote(e.fit_range) << "\n";
    os << "\n";
  }
  os << "# ---------------------------------------------------------------- provenance (not read by granrt continuum)\n"
     << "# One row per DEM run: directory (relative to the repository when inside it), case, seed,\n"
     << "# case hash, granrt version of the run.\n"
     << "[provenance]\nruns = [";
  for (size_t i = 0; i < prov.run_dirs.size(); ++i) os << (i ? ",\n  " : "\n  ") << quote(prov.run_dirs[i]);
  os << "]\ncases = [";
  for (size_t i = 0; i < prov.case_names.size(); ++i) os << (i ? ", " : "") << quote(prov.case_names[i]);
  os << "]\nseeds = [";
  for (size_t i = 0; i < prov.seeds.size(); ++i) os << (i ? ", " : "") << prov.seeds[i];
  os << "]\n";
  if (!prov.case_hashes.empty()) {
    os << "case_hashes = [";
    for (size_t i = 0; i < prov.case_hashes.size(); ++i) os << (i ? ", " : "") << quote(prov.case_hashes[i]);
    os << "]\n";
  }
  if (!prov.run_versions.empty()) {
    os << "run_versions = [";
    for (size_t i = 0; i < prov.run_versions.size(); ++i) os << (i ? ", " : "") << quote(prov.run_versions[i]);
    os << "]\n";
  }
  os << "granrt_version = " << quote(prov.granrt_version) << "\ndate = " << quote(prov.date) << "\n";
  if (!r.fit_statistics.empty()) {
    os << "\n[fit]\n";
    for (const auto& [k, v] : r.fit_statistics) os << quote(k) << " = " << quote(v) << "\n";
  }
  return os.str();
}

continuum::CalibrationFile write_calibration(const std::string& path, const CalibrationResults& r,
                                             const CalibrationProvenance& prov) {
  const std::string text = calibration_text(r, prov);
  // Validate before anything touches the disk under the final name.
  continuum::CalibrationFile parsed;
  try {
    parsed = continuum::parse_calibration_text(text, path);
  } catch (const InputError& e) {
    throw InputError(std::string("calibration refused, nothing written: ") + e.what());
  }
  std::error_code ec;
  const fs::path parent = fs::path(path).parent_path();
  if (!parent.empty()) fs::create_directories(parent, ec);
  const std::string tmp = temp_path_for(path);
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    out << text;
    out.close();
    if (!out) {
      fs::remove(tmp, ec);
      throw RunError("calibration file '" + path + "': cannot write " + tmp);
    }
  }
  // Read back what is on disk and validate it again (what granrt continuum will read).
  try {
    const std::string back = read_file(tmp);
    if (back != text) throw InputError("read-back differs from the text written");
    parsed = continuum::parse_calibration_text(back, path);
  } catch (const InputError& e) {
    fs::remove(tmp, ec);
    throw InputError(std::string("calibration refused, nothing written: ") + e.what());
  }
  commit_temp_file(tmp, path);
  return parsed;
}

}  // namespace granrt::calibration
