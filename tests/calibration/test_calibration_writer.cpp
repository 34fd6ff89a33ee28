// The calibration writer: default.toml layout, round trip through load_calibration,
// refusal of out-of-range values with nothing written.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "granrt/atomic_file.hpp"
#include "granrt/calibration/calibration_writer.hpp"
#include "granrt/errors.hpp"

using namespace granrt::calibration;
namespace fs = std::filesystem;

namespace {

fs::path scratch(const std::string& name) {
  fs::path d = fs::temp_directory_path() / ("granrt_calib_writer_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

CalibrationProvenance prov() {
  CalibrationProvenance p;
  p.name = "test";
  p.run_dirs = {"/runs/a", "/runs/b"};
  p.case_names = {"a", "b"};
  p.seeds = {3, 4};
  p.granrt_version = "0.test";
  p.date = "2026-01-01T00:00:00Z";
  return p;
}

// Every entry measured with distinct values and standard errors.
CalibrationResults results(const std::string& law, bool weak) {
  CalibrationResults r;
  r.segregation_law = law;
  r.segregation_length = "d_bar";
  r.pressure_weakening = weak;
  r.law_source = "test \"quoted\" law source";
  const std::map<std::string, double> values = {
      {"rheology.mu_s", 0.371},        {"rheology.mu_2", 0.612},         {"rheology.I_0", 0.287},
      {"packing.phi_small", 0.591},    {"packing.phi_large", 0.583},     {"packing.mix_excess", 0.0123},
      {"segregation.C_size", 0.244},   {"segregation.C_dens", 0.09},     {"segregation.C_size_c", -0.11},
      {"segregation.C_dens_c", 0.05},  {"segregation.beta_size", 2.1},   {"segregation.beta_dens", 0.7},
      {"segregation.C_p", 3.5},        {"segregation.n_I", 0.4},        {"segregation.C_SI", 0.0064},     {"segregation.C_SI_rho", 0.003},     {"segregation.C_wall", 0.05},     {"segregation.l_wall", 0.8},     {"diffusion.kappa_x", 0.031},     {"diffusion.kappa_z", 0.047},
      {"diffusion.kappa_collective", -0.012},
      {"viscosity.factor", 1.0},       {"viscosity.surface_layer", 0.5}};
  size_t i = 0;
  for (const auto& spec : granrt::continuum::calibration_entry_specs()) {
    granrt::continuum::CalibrationEntry e;
    e.value = values.at(spec.name);
    e.std_error = 0.001 * static_cast<double>(i + 1);
    e.source = kDemCalibrationSource;
    e.provenance = prov().summary();
    e.fit_range = "I in [0.01, 0.5] (" + spec.name + ")";
    r.entries[spec.name] = e;
    ++i;
  }
  r.fit_statistics["mu_of_i"] = "mu(I): chi2/dof = 1.02";
  return r;
}

}  // namespace

TEST(CalibrationWriter, RoundTripsEveryEntryThroughLoadCalibration) {
  const fs::path d = scratch("roundtrip");
  const std::string path = (d / "dem.toml").string();
  const CalibrationResults r = results("duan", true);
  write_calibration(path, r, prov());
  const auto cal = granrt::continuum::load_calibration(path);
  EXPECT_EQ(cal.name, "test");
  EXPECT_EQ(cal.settings.at("segregation.law"), "duan");
  EXPECT_EQ(cal.settings.at("segregation.length_scale"), "d_bar");
  EXPECT_EQ(cal.settings.at("segregation.pressure_weakening"), "true");
  ASSERT_EQ(cal.entries.size(), granrt::continuum::calibration_entry_specs().size());
  for (const auto& spec : granrt::continuum::calibration_entry_specs()) {
    const auto& want = r.entries.at(spec.name);
    const auto& got = cal.entries.at(spec.name);
    EXPECT_NEAR(got.value, want.value, 1e-9 * std::max(1.0, std::abs(want.value))) << spec.name;  // %.10g
    EXPECT_NEAR(got.std_error, want.std_error, 1e-12) << spec.name;
    EXPECT_EQ(got.units, spec.units) << spec.name;
    EXPECT_EQ(got.source, "granrt DEM calibration") << spec.name;
    EXPECT_EQ(got.provenance, want.provenance) << spec.name;
    EXPECT_EQ(got.fit_range, want.fit_range) << spec.name;
  }
  EXPECT_DOUBLE_EQ(cal.segregation.C_p, r.entries.at("segregation.C_p").value);
  EXPECT_DOUBLE_EQ(cal.mu_of_i.I_0, r.entries.at("rheology.I_0").value);
  EXPECT_DOUBLE_EQ(cal.diffusivity.kappa_collective, r.entries.at("diffusion.kappa_collective").value);
  EXPECT_DOUBLE_EQ(cal.segregation.C_SI, r.entries.at("segregation.C_SI").value);
  EXPECT_DOUBLE_EQ(cal.segregation.C_SI_rho, r.entries.at("segregation.C_SI_rho").value);
  EXPECT_DOUBLE_EQ(cal.segregation.C_wall, r.entries.at("segregation.C_wall").value);
  EXPECT_DOUBLE_EQ(cal.segregation.l_wall, r.entries.at("segregation.l_wall").value);
  const std::string text = granrt::read_file(path);
  EXPECT_NE(text.find("[provenance]"), std::string::npos);
  EXPECT_NE(text.find("seeds = [3, 4]"), std::string::npos);
  EXPECT_NE(text.find("granrt_version = \"0.test\""), std::string::npos);
  EXPECT_NE(text.find("date = \"2026-01-01T00:00:00Z\""), std::string::npos);
  fs::remove_all(d);
}

TEST(CalibrationWriter, SameLayoutAsDefaultToml) {
  // The table headers of the written file, in order, equal those of calibration/default.toml.
  const std::string def = granrt::read_file(std::string(GRANRT_SOURCE_DIR) + "/calibration/default.toml");
  CalibrationResults r = results("duan", true);
  r.entries.erase("diffusion.kappa_collective");  // optional; default.toml has none
  r.entries.erase("segregation.C_SI");            // optional too
  r.entries.erase("segregation.C_SI_rho");
  r.entries.erase("segregation.C_wall");
  r.entries.erase("segregation.l_wall");
  const std::string ours = calibration_text(r, prov());
  auto headers = [](const std::string& t) {
    std::vector<std::string> h;
    std::istringstream is(t);
    std::string line;
    while (std::getline(is, line))
      if (!line.empty() && line[0] == '[' && line != "[provenance]" && line != "[fit]") h.push_back(line);
    return h;
  };
  EXPECT_EQ(headers(ours), headers(def));
}

TEST(CalibrationWriter, FanLawOmitsTheDuanAndPressureEntries) {
  const fs::path d = scratch("fan");
  CalibrationResults r = results("fan", false);
  r.entries.erase("segregation.C_size_c");
  r.entries.erase("segregation.C_dens_c");
  r.entries.erase("segregation.C_p");
  write_calibration((d / "fan.toml").string(), r, prov());
  const auto cal = granrt::continuum::load_calibration((d / "fan.toml").string());
  EXPECT_EQ(cal.entries.count("segregation.C_p"), 0u);
  EXPECT_EQ(cal.settings.at("segregation.law"), "fan");
  fs::remove_all(d);
}

TEST(CalibrationWriter, OutOfRangeValueIsRefusedAndNothingWritten) {
  const fs::path d = scratch("refuse");
  const std::string path = (d / "dem.toml").string();
  write_calibration(path, results("fan", false), prov());
  const std::string before = granrt::read_file(path);
  CalibrationResults bad = results("fan", false);
  bad.entries["packing.phi_small"].value = 0.81;  // above the random close packing range (0.3, 0.74)
  try {
    write_calibration(path, bad, prov());
    FAIL() << "phi_small = 0.81 accepted";
  } catch (const granrt::InputError& e) {
    const std::string w = e.what();
    EXPECT_NE(w.find("refused"), std::string::npos) << w;
    EXPECT_NE(w.find("packing.phi_small"), std::string::npos) << w;
  }
  EXPECT_EQ(granrt::read_file(path), before);  // the earlier file is untouched
  size_t files = 0;
  for (const auto& e : fs::directory_iterator(d)) files += e.is_regular_file();
  EXPECT_EQ(files, 1u);  // no temporary left behind
  // A fresh path: nothing at all.
  EXPECT_THROW(write_calibration((d / "new.toml").string(), bad, prov()), granrt::InputError);
  EXPECT_FALSE(fs::exists(d / "new.toml"));
  fs::remove_all(d);
}

TEST(CalibrationWriter, MuTwoBelowMuSIsRefused) {
  const fs::path d = scratch("mu2");
  CalibrationResults bad = results("fan", false);
  bad.entries["rheology.mu_2"].value = 0.3;  // < mu_s = 0.371
  EXPECT_THROW(write_calibration((d / "x.toml").string(), bad, prov()), granrt::InputError);
  EXPECT_FALSE(fs::exists(d / "x.toml"));
  fs::remove_all(d);
}

TEST(CalibrationWriter, MissingRequiredEntryIsAProgrammingError) {
  CalibrationResults r = results("duan", false);
  r.entries.erase("segregation.C_size_c");
  EXPECT_THROW(calibration_text(r, prov()), std::logic_error);
}
