// The calibration file: default.toml loads with the literature values; missing and
// out-of-range entries are refused with an InputError naming the entry and the file.
#include <gtest/gtest.h>

#include <fstream>
#include <regex>
#include <sstream>

#include "granrt/continuum/closures/calibration_file.hpp"
#include "granrt/errors.hpp"

using namespace granrt::continuum;

static std::string default_text() {
  std::ifstream in(std::string(GRANRT_SOURCE_DIR) + "/calibration/default.toml");
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

static std::string error_of(const std::string& text) {
  try {
    parse_calibration_text(text, "edited.toml");
  } catch (const granrt::InputError& e) {
    return e.what();
  }
  return "";
}

TEST(CalibrationFile, DefaultLoadsWithLiteratureValuesAndSources) {
  const CalibrationFile cal = load_calibration("default");
  EXPECT_EQ(cal.name, "default");
  EXPECT_NE(cal.path.find("calibration/default.toml"), std::string::npos);
  EXPECT_DOUBLE_EQ(cal.mu_of_i.mu_s, 0.383);
  EXPECT_DOUBLE_EQ(cal.mu_of_i.mu_2, 0.643);
  EXPECT_DOUBLE_EQ(cal.mu_of_i.I_0, 0.279);
  EXPECT_DOUBLE_EQ(cal.segregation.C_size, 0.26);
  EXPECT_DOUBLE_EQ(cal.segregation.C_dens, 0.081);
  EXPECT_EQ(cal.segregation.law, SegregationLaw::fan);
  EXPECT_DOUBLE_EQ(cal.diffusivity.kappa_x, 0.04);
  EXPECT_DOUBLE_EQ(cal.diffusivity.kappa_z, 0.04);
  EXPECT_DOUBLE_EQ(cal.packing.phi_small, 0.60);
  for (const auto& [name, e] : cal.entries) {
    EXPECT_FALSE(e.source.empty()) << name;
    EXPECT_FALSE(e.provenance.empty()) << name;
    EXPECT_EQ(e.std_error, 0.0) << name;  // literature values carry no fitted error
  }
  EXPECT_EQ(cal.content_hash.size(), 16u);
  EXPECT_EQ(cal.entries.count("rheology.mu_s"), 1u);
}

TEST(CalibrationFile, MissingEntryIsNamed) {
  // Drop the whole [diffusion.kappa_z] table.
  std::string t = std::regex_replace(default_text(), std::regex(R"(\[diffusion\.kappa_z\][^\[]*)"), "");
  const std::string err = error_of(t);
  EXPECT_NE(err.find("diffusion.kappa_z"), std::string::npos) << err;
  EXPECT_NE(err.find("missing"), std::string::npos) << err;
  EXPECT_NE(err.find("edited.toml"), std::string::npos) << err;
}

TEST(CalibrationFile, MissingFieldOfAnEntryIsNamed) {
  std::string t = default_text();
  const auto pos = t.find("[rheology.I_0]");
  ASSERT_NE(pos, std::string::npos);
  const auto s = t.find("stderr = 0.0\n", pos);
  t.erase(s, std::string("stderr = 0.0\n").size());
  const std::string err = error_of(t);
  EXPECT_NE(err.find("rheology.I_0"), std::string::npos) << err;
  EXPECT_NE(err.find("stderr"), std::string::npos) << err;
}

TEST(CalibrationFile, OutOfRangeEntriesAreNamed) {
  struct Edit {
    std::string table, from, to, entry;
  };
  for (const Edit& e : std::vector<Edit>{{"[diffusion.kappa_x]", "value = 0.04", "value = -0.04", "diffusion.kappa_x"},
                                          {"[packing.phi_large]", "value = 0.60", "value = 0.80", "packing.phi_large"},
                                          {"[rheology.mu_2]", "value = 0.643", "value = 0.30", "rheology.mu_2"},
                                          {"[segregation.C_size]", "units = \"-\"", "units = \"m\"", "segregation.C_size"}}) {
    std::string t = default_text();
    const auto pos = t.find(e.table);
    ASSERT_NE(pos, std::string::npos) << e.table;
    const auto s = t.find(e.from, pos);
    ASSERT_NE(s, std::string::npos) << e.from;
    t.replace(s, e.from.size(), e.to);
    const std::string err = error_of(t);
    EXPECT_NE(err.find(e.entry), std::string::npos) << e.entry << ": " << err;
  }
}

TEST(CalibrationFile, LawSwitchesDecideTheRequiredEntries) {
  std::string t = default_text();
  t.replace(t.find("law = \"fan\""), 11, "law = \"duan\"");
  t = std::regex_replace(t, std::regex(R"(\[segregation\.C_dens_c\][^\[]*)"), "");
  EXPECT_NE(error_of(t).find("segregation.C_dens_c"), std::string::npos);
  // asymmetric needs its exponents, and fan does not read them.
  std::string a = default_text();
  a.replace(a.find("law = \"fan\""), 11, "law = \"asymmetric\"");
  a = std::regex_replace(a, std::regex(R"(\[segregation\.beta_dens\][^\[]*)"), "");
  EXPECT_NE(error_of(a).find("segregation.beta_dens"), std::string::npos);
  std::string f = std::regex_replace(default_text(), std::regex(R"(\[segregation\.beta_(size|dens)\][^\[]*)"), "");
  EXPECT_EQ(error_of(f), "");
  std::string u = default_text();
  u.replace(u.find("law = \"fan\""), 11, "law = \"gray\"");
  EXPECT_NE(error_of(u).find("segregation.law"), std::string::npos);
}

TEST(CalibrationFile, UnreadableAndInvalidFilesAreInputErrors) {
  EXPECT_THROW(load_calibration("/nonexistent/cal.toml"), granrt::InputError);
  EXPECT_THROW(parse_calibration_text("format = \"granrt-calibration\"\nversion = [", "bad.toml"), granrt::InputError);
}

// A case outside the segregation fit's measured range is named (the continuum logs it and writes
// it to summary.json); literature values carry no measured range and warn about nothing.
TEST(CalibrationFile, ExtrapolationBeyondTheFittedRangeIsNamed) {
  const auto study = granrt::continuum::load_calibration("study");  // R_rho in {1, 1.5, 2}, p up to 2141 Pa
  EXPECT_TRUE(granrt::continuum::extrapolation_warnings(study, 1.5, 1000.0).empty());
  const auto w = granrt::continuum::extrapolation_warnings(study, 2.5, 3000.0);
  ASSERT_EQ(w.size(), 2u);
  EXPECT_NE(w[0].find("density ratio 2.5"), std::string::npos) << w[0];
  EXPECT_NE(w[0].find("[1, 2]"), std::string::npos) << w[0];
  EXPECT_NE(w[1].find("3000 Pa"), std::string::npos) << w[1];
  EXPECT_EQ(granrt::continuum::extrapolation_warnings(study, 0.9, 100.0).size(), 1u);
  const auto def = granrt::continuum::load_calibration("default");
  EXPECT_TRUE(granrt::continuum::extrapolation_warnings(def, 5.0, 1e6).empty());
}

// diffusion.kappa_collective is optional (absent = 0, as in every file written before it
// existed); uphill values are admitted while D_z = (kappa_z + kappa_collective c (1 - c)) gammadot
// d_bar^2 stays positive at every c, and refused, naming the entry, where it would not.
TEST(CalibrationFile, CollectiveDiffusivityIsOptionalAndKeepsDzPositive) {
  EXPECT_DOUBLE_EQ(load_calibration("default").diffusivity.kappa_collective, 0.0);
  auto with = [](double v) {
    std::ostringstream s;
    s << default_text() << "\n[diffusion.kappa_collective]\nvalue = " << v
      << "\nstderr = 0.01\nunits = \"-\"\nsource = \"test\"\nprovenance = \"test\"\n";
    return s.str();
  };
  EXPECT_DOUBLE_EQ(parse_calibration_text(with(0.08), "edited.toml").diffusivity.kappa_collective, 0.08);
  EXPECT_DOUBLE_EQ(parse_calibration_text(with(-0.1), "edited.toml").diffusivity.kappa_collective, -0.1);  // 0.04 - 0.025 > 0
  const std::string err = error_of(with(-0.2));  // 0.04 - 0.05 < 0 at c = 1/2
  EXPECT_NE(err.find("diffusion.kappa_collective"), std::string::npos) << err;
  EXPECT_NE(err.find("negative at c = 1/2"), std::string::npos) << err;
}

// default.toml's text with one more entry NAME = v (an optional coefficient it does not carry).
static std::string default_text_with_entry(const std::string& name, double v) {
  std::ostringstream s;
  s << default_text() << "\n[" << name << "]\nvalue = " << v
    << "\nstderr = 0.001\nunits = \"-\"\nsource = \"test\"\nprovenance = \"test\"\n";
  return s.str();
}

// segregation.C_SI (the column term of w_s, closures/segregation_velocity.hpp) is optional:
// absent = 0 (every file written before it existed, default.toml among them: no column term),
// a value in [-1, 1] loads into the closure, and one outside is refused naming the entry.
TEST(CalibrationFile, ColumnTermCoefficientIsOptionalAndRangeChecked) {
  const CalibrationFile def = load_calibration("default");
  EXPECT_EQ(def.segregation.C_SI, 0.0);
  EXPECT_FALSE(def.segregation.has_column_term());
  EXPECT_EQ(parse_calibration_text(default_text(), "edited.toml").segregation.C_SI, 0.0);
  auto with = [](double v) { return default_text_with_entry("segregation.C_SI", v); };
  const CalibrationFile cal = parse_calibration_text(with(0.007), "edited.toml");
  EXPECT_DOUBLE_EQ(cal.segregation.C_SI, 0.007);
  EXPECT_TRUE(cal.segregation.has_column_term());
  EXPECT_DOUBLE_EQ(cal.segregation.C_size, def.segregation.C_size);  // the rest of the law untouched
  EXPECT_DOUBLE_EQ(parse_calibration_text(with(-1.0), "edited.toml").segregation.C_SI, -1.0);  // inclusive ends
  EXPECT_DOUBLE_EQ(parse_calibration_text(with(1.0), "edited.toml").segregation.C_SI, 1.0);
  for (double bad : {1.5, -1.5}) {
    const std::string err = error_of(with(bad));
    EXPECT_NE(err.find("segregation.C_SI"), std::string::npos) << bad << ": " << err;
    EXPECT_NE(err.find("out of range"), std::string::npos) << err;
    EXPECT_NE(err.find("edited.toml"), std::string::npos) << err;
  }
}

// segregation.C_SI_rho (the column term's density-ratio slope) is optional the same way: absent =
// 0, a value in [-1, 1] loads, one outside is refused naming the entry.
TEST(CalibrationFile, ColumnTermDensityRatioSlopeIsOptionalAndRangeChecked) {
  EXPECT_EQ(load_calibration("default").segregation.C_SI_rho, 0.0);
  auto with = [](double v) { return default_text_with_entry("segregation.C_SI_rho", v); };
  const CalibrationFile cal = parse_calibration_text(with(0.003), "edited.toml");
  EXPECT_DOUBLE_EQ(cal.segregation.C_SI_rho, 0.003);
  EXPECT_TRUE(cal.segregation.has_column_term());
  for (double bad : {1.5, -1.5}) {
    const std::string err = error_of(with(bad));
    EXPECT_NE(err.find("segregation.C_SI_rho"), std::string::npos) << bad << ": " << err;
    EXPECT_NE(err.find("out of range"), std::string::npos) << err;
  }
}

// The basal wall term's entries are optional: absent = no term (C_wall 0, l_wall 1 d_small); values in
// range load; C_wall outside [-1, 1] and l_wall <= 0 or > 20 are refused naming the entry.
TEST(CalibrationFile, WallTermIsOptionalAndRangeChecked) {
  const CalibrationFile def = load_calibration("default");
  EXPECT_EQ(def.segregation.C_wall, 0.0);
  EXPECT_EQ(def.segregation.l_wall, 1.0);
  EXPECT_FALSE(def.segregation.has_wall_term());
  const CalibrationFile cal = parse_calibration_text(default_text_with_entry("segregation.C_wall", 0.07), "edited.toml");
  EXPECT_DOUBLE_EQ(cal.segregation.C_wall, 0.07);
  EXPECT_TRUE(cal.segregation.has_wall_term());
  EXPECT_DOUBLE_EQ(parse_calibration_text(default_text_with_entry("segregation.l_wall", 0.7), "edited.toml").segregation.l_wall, 0.7);
  for (double bad : {1.5, -1.5}) {
    const std::string err = error_of(default_text_with_entry("segregation.C_wall", bad));
    EXPECT_NE(err.find("segregation.C_wall"), std::string::npos) << bad << ": " << err;
    EXPECT_NE(err.find("out of range"), std::string::npos) << err;
  }
  for (double bad : {0.0, -0.5, 25.0}) {
    const std::string err = error_of(default_text_with_entry("segregation.l_wall", bad));
    EXPECT_NE(err.find("segregation.l_wall"), std::string::npos) << bad << ": " << err;
  }
}
