// Case files: defaults, units, derived defaults, validation (file and --set),
// serialisation round trip, hashing, differing keys.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include "granrt/case.hpp"
#include "granrt/case_schema.hpp"
#include "granrt/errors.hpp"
#include "test_support.hpp"

using granrt::Case;
using granrt::InputError;
using granrt::parse_case_text;
using testsupport::TempDir;

namespace {

// The InputError message of parsing `text` (fails the test if no InputError is thrown).
std::string parse_error(const std::string& text) {
  try {
    parse_case_text(text, "test.toml");
  } catch (const InputError& e) {
    return e.what();
  } catch (const std::exception& e) {
    ADD_FAILURE() << "expected granrt::InputError, got another exception: " << e.what() << "\nfor:\n" << text;
    return "";
  }
  ADD_FAILURE() << "expected granrt::InputError for:\n" << text;
  return "";
}

std::string set_error(const std::string& assignment) {
  Case c;
  try {
    c.set_from_string(assignment);
  } catch (const InputError& e) {
    return e.what();
  } catch (const std::exception& e) {
    ADD_FAILURE() << "expected granrt::InputError, got: " << e.what() << " for --set " << assignment;
    return "";
  }
  ADD_FAILURE() << "expected granrt::InputError for --set " << assignment;
  return "";
}

std::string load_error(const std::string& path) {
  try {
    granrt::load_case(path);
  } catch (const InputError& e) {
    return e.what();
  } catch (const std::exception& e) {
    ADD_FAILURE() << "expected granrt::InputError, got: " << e.what() << " for " << path;
    return "";
  }
  ADD_FAILURE() << "expected granrt::InputError loading " << path;
  return "";
}

bool contains(const std::string& hay, const std::string& needle) { return hay.find(needle) != std::string::npos; }

}  // namespace

// ---- defaults and resolution ------------------------------------------------

TEST(CaseDefaults, EveryDefaultFilledAndValid) {
  const Case c = parse_case_text("", "empty.toml");
  const auto& schema = granrt::Schema::granrt();
  ASSERT_GT(schema.keys().size(), 40u);
  for (const auto& k : schema.keys()) {
    if (k.default_value) {
      ASSERT_TRUE(c.has(k.name)) << k.name;
      EXPECT_EQ(c.value(k.name), *k.default_value) << k.name;
      EXPECT_NO_THROW(schema.validate(k, *k.default_value)) << k.name;
    }
  }
  EXPECT_DOUBLE_EQ(c.real("geometry.H"), 20.0);
  EXPECT_DOUBLE_EQ(c.real("geometry.theta_deg"), 23.0);
  EXPECT_DOUBLE_EQ(c.real("diagnostics.onset_threshold"), 0.1);
  EXPECT_EQ(c.str("initial.kind"), "homogeneous");
  EXPECT_EQ(c.integer("initial.seed"), 1);
  EXPECT_TRUE(c.flag("continuum.model.segregation"));
  // Optional key without derived default stays unset; reading it without has() is a logic error.
  EXPECT_FALSE(c.has("continuum.model.diffusivity_value"));
  EXPECT_THROW(c.value("continuum.model.diffusivity_value"), std::logic_error);
}

TEST(CaseDefaults, DerivedInterfaceHeightIsOneMinusLargeFraction) {
  const Case a = parse_case_text("", "a");
  ASSERT_TRUE(a.has("initial.interface_height"));
  EXPECT_DOUBLE_EQ(a.real("initial.interface_height"), 0.5);

  const Case b = parse_case_text("[initial]\nlarge_fraction = 0.3\n", "b");
  EXPECT_DOUBLE_EQ(b.real("initial.interface_height"), 1.0 - 0.3);

  // An explicit value wins over the derived default.
  const Case e = parse_case_text("[initial]\nlarge_fraction = 0.3\ninterface_height = 0.4\n", "e");
  EXPECT_DOUBLE_EQ(e.real("initial.interface_height"), 0.4);

  // --set of large_fraction re-derives; --set of interface_height wins.
  const Case s = parse_case_text("", "s", {"initial.large_fraction=0.25"});
  EXPECT_DOUBLE_EQ(s.real("initial.interface_height"), 0.75);
  const Case s2 = parse_case_text("[initial]\nlarge_fraction = 0.25\n", "s2", {"initial.interface_height=0.6"});
  EXPECT_DOUBLE_EQ(s2.real("initial.interface_height"), 0.6);

  // Resolving a default-constructed case fills it too.
  Case d;
  d.set("initial.large_fraction", 0.2);
  d.resolve();
  EXPECT_DOUBLE_EQ(d.real("initial.interface_height"), 0.8);
}

TEST(CaseUnits, LengthInSmallDiametersOrMetres) {
  const Case d = parse_case_text("[material]\nd_small = 0.004\n[geometry]\nH = 25\nW = 100\n", "d");
  EXPECT_DOUBLE_EQ(d.length_unit_m(), 0.004);
  EXPECT_NEAR(d.length_m("geometry.H"), 0.1, 1e-15);
  EXPECT_NEAR(d.length_m("geometry.W"), 0.4, 1e-15);
  EXPECT_DOUBLE_EQ(d.real("geometry.H"), 25.0);  // the raw value stays in case units

  const Case m = parse_case_text("[material]\nd_small = 0.004\n[geometry]\nlength_unit = \"m\"\nH = 0.25\n", "m");
  EXPECT_DOUBLE_EQ(m.length_unit_m(), 1.0);
  EXPECT_DOUBLE_EQ(m.length_m("geometry.H"), 0.25);
}

TEST(CaseParse, IntegerLiteralAcceptedForRealKey) {
  const Case c = parse_case_text("[geometry]\nH = 30\ntheta_deg = 25\n", "i");
  ASSERT_TRUE(std::holds_alternative<double>(c.value("geometry.H")));
  EXPECT_DOUBLE_EQ(c.real("geometry.H"), 30.0);
  EXPECT_DOUBLE_EQ(c.real("geometry.theta_deg"), 25.0);
  // and in set():
  Case s;
  s.set("geometry.W", granrt::Value(120LL));
  EXPECT_DOUBLE_EQ(s.real("geometry.W"), 120.0);
}

TEST(CaseParse, NameIsTitleOrFileStem) {
  TempDir tmp;
  testsupport::spit(tmp / "my_case.toml", "[geometry]\nH = 10\n");
  EXPECT_EQ(granrt::load_case(tmp / "my_case.toml").name, "my_case");
  testsupport::spit(tmp / "titled.toml", "title = \"nice_name\"\n");
  const Case c = granrt::load_case(tmp / "titled.toml");
  EXPECT_EQ(c.name, "nice_name");
  EXPECT_EQ(c.source_path, tmp / "titled.toml");
}

// Every case file under cases/ (and its subfolders: closure/, ...) loads.
TEST(CaseParse, RealCaseFilesOfTheRepositoryLoad) {
  const std::filesystem::path dir = std::filesystem::path(GRANRT_SOURCE_DIR) / "cases";
  if (!std::filesystem::is_directory(dir)) GTEST_SKIP() << "no cases/ directory";
  int n = 0;
  for (auto it = std::filesystem::recursive_directory_iterator(dir); it != std::filesystem::recursive_directory_iterator(); ++it) {
    const auto& e = *it;
    // reference/ folders hold benchmark data (e.g. the calibration a closure test uses), not cases.
    if (e.is_directory() && e.path().filename() == "reference") {
      it.disable_recursion_pending();
      continue;
    }
    if (e.path().extension() != ".toml") continue;
    EXPECT_NO_THROW(granrt::load_case(e.path().string())) << e.path();
    ++n;
  }
  EXPECT_GT(n, 0);
}

// Every benchmark's case (benchmarks/<name>/case.toml) loads.
TEST(CaseParse, BenchmarkCaseFilesLoad) {
  const std::filesystem::path dir = std::filesystem::path(GRANRT_SOURCE_DIR) / "benchmarks";
  int n = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir)) {
    const auto file = e.path() / "case.toml";
    if (!std::filesystem::exists(file)) continue;
    EXPECT_NO_THROW(granrt::load_case(file.string())) << file;
    ++n;
  }
  EXPECT_GE(n, 4);
}

// ---- rejection of bad case files --------------------------------------------

TEST(CaseReject, WrongType) {
  auto m = parse_error("[geometry]\nH = \"tall\"\n");
  EXPECT_TRUE(contains(m, "geometry.H")) << m;
  EXPECT_TRUE(contains(m, "real")) << m;
  m = parse_error("[geometry]\nH = true\n");
  EXPECT_TRUE(contains(m, "geometry.H")) << m;
  m = parse_error("[initial]\nseed = 1.5\n");
  EXPECT_TRUE(contains(m, "initial.seed")) << m;
  EXPECT_TRUE(contains(m, "integer")) << m;
  m = parse_error("[initial]\nkind = 3\n");
  EXPECT_TRUE(contains(m, "initial.kind")) << m;
  m = parse_error("[continuum.model]\nsegregation = \"yes\"\n");
  EXPECT_TRUE(contains(m, "continuum.model.segregation")) << m;
  m = parse_error("[geometry]\nH = [1, 2]\n");
  EXPECT_TRUE(contains(m, "geometry.H")) << m;
  m = parse_error("[geometry]\nH = 1979-05-27\n");
  EXPECT_TRUE(contains(m, "geometry.H")) << m;
}

TEST(CaseReject, NanAndInfinity) {
  for (const char* v : {"nan", "inf", "-inf", "+inf", "+nan"}) {
    const auto m = parse_error(std::string("[geometry]\ntheta_deg = ") + v + "\n");
    EXPECT_TRUE(contains(m, "geometry.theta_deg")) << v << ": " << m;
    EXPECT_TRUE(contains(m, "finite")) << v << ": " << m;
  }
  // A key without a finite bound must still refuse infinity.
  const auto m = parse_error("[dem]\nk_n = inf\n");
  EXPECT_TRUE(contains(m, "dem.k_n")) << m;
}

TEST(CaseReject, OutOfRangeNamesKeyAndRange) {
  auto m = parse_error("[geometry]\ntheta_deg = 95\n");
  EXPECT_TRUE(contains(m, "geometry.theta_deg")) << m;
  EXPECT_TRUE(contains(m, "95")) << m;
  EXPECT_TRUE(contains(m, "[0, 90)")) << m;
  m = parse_error("[material]\nsize_ratio = 0.5\n");
  EXPECT_TRUE(contains(m, "material.size_ratio")) << m;
  EXPECT_TRUE(contains(m, "[1, 4]")) << m;
  m = parse_error("[continuum]\nnx = 2\n");
  EXPECT_TRUE(contains(m, "continuum.nx")) << m;
  m = parse_error("[initial]\nseed = -1\n");
  EXPECT_TRUE(contains(m, "initial.seed")) << m;
  m = parse_error("[initial]\nkind = \"three_layer\"\n");
  EXPECT_TRUE(contains(m, "initial.kind")) << m;
  EXPECT_TRUE(contains(m, "two_layer")) << m;  // lists the allowed choices
}

TEST(CaseReject, ZeroWhereBoundIsExclusive) {
  for (const char* t : {"[geometry]\nH = 0\n", "[geometry]\nW = 0.0\n", "[material]\nrestitution = 0\n",
                        "[run]\nt_end = 0\n", "[run]\noutput_interval = 0\n", "[diagnostics]\nonset_threshold = 0\n",
                        "[initial]\nlarge_fraction = 0\n", "[initial]\nlarge_fraction = 1\n",
                        "[geometry]\ntheta_deg = 90\n"}) {
    const auto m = parse_error(t);
    EXPECT_TRUE(contains(m, "allowed")) << t << m;
  }
  // ... while the inclusive bounds are accepted.
  EXPECT_NO_THROW(parse_case_text("[geometry]\ntheta_deg = 0\n[material]\nrestitution = 1\nfriction = 0\n", "ok"));
}

TEST(CaseReject, UnknownKeyNamesNearestValidKey) {
  auto m = parse_error("[geometry]\nHh = 20\n");
  EXPECT_TRUE(contains(m, "geometry.Hh")) << m;
  EXPECT_TRUE(contains(m, "'geometry.H'")) << m;
  m = parse_error("[geometry]\nthetadeg = 20\n");
  EXPECT_TRUE(contains(m, "'geometry.theta_deg'")) << m;
  m = parse_error("[run]\ntend = 20\n");
  EXPECT_TRUE(contains(m, "'run.t_end'")) << m;
  m = parse_error("[geometry]\nseed = 3\n");  // right key, wrong section
  EXPECT_TRUE(contains(m, "'initial.seed'")) << m;
  m = parse_error("titel = \"x\"\n");
  EXPECT_TRUE(contains(m, "'title'")) << m;
  m = parse_error("[material]\nrestitusion = 0.8\n");
  EXPECT_TRUE(contains(m, "'material.restitution'")) << m;
}

TEST(CaseReject, NearestKeyPrefersAKeyThatExtendsTheTypedName) {
  // "theta" is a truncation of "theta_deg"; plain edit distance ties it with "H"
  // (case-insensitive 'h' in "theta") and the first key in schema order wins.
  auto m = parse_error("[geometry]\ntheta = 20\n");
  EXPECT_TRUE(contains(m, "'geometry.theta_deg'")) << m;
  m = parse_error("[material]\nd = 0.005\n");
  EXPECT_TRUE(contains(m, "'material.d_small'")) << m;
}

TEST(CaseReject, UnknownSection) {
  auto m = parse_error("[geometri]\nH = 20\n");
  EXPECT_TRUE(contains(m, "geometri")) << m;
  EXPECT_TRUE(contains(m, "section")) << m;
  m = parse_error("[continuum.modle]\nsegregation = false\n");
  EXPECT_TRUE(contains(m, "continuum.modle")) << m;
}

TEST(CaseReject, TableWhereValueExpected) {
  auto m = parse_error("[geometry.H]\nvalue = 20\n");
  EXPECT_TRUE(contains(m, "geometry.H")) << m;
  EXPECT_TRUE(contains(m, "table")) << m;
  m = parse_error("[geometry]\nH = { value = 20 }\n");
  EXPECT_TRUE(contains(m, "geometry.H")) << m;
  EXPECT_TRUE(contains(m, "table")) << m;
}

TEST(CaseReject, InvalidToml) {
  for (const char* t : {"[geometry\nH = 1\n", "[geometry]\nH = = 3\n", "[geometry]\nH = 1\nH = 2\n",
                        "title = \"unterminated\n", "just some words\n"}) {
    const auto m = parse_error(t);
    EXPECT_TRUE(contains(m, "invalid TOML")) << t << m;
    EXPECT_TRUE(contains(m, "test.toml")) << m;  // names the file
  }
}

TEST(CaseReject, FileProblems) {
  TempDir tmp;
  // missing
  auto m = load_error(tmp / "nope.toml");
  EXPECT_TRUE(contains(m, tmp / "nope.toml")) << m;
  EXPECT_TRUE(contains(m, "does not exist")) << m;
  // directory
  std::filesystem::create_directory(tmp / "dir.toml");
  m = load_error(tmp / "dir.toml");
  EXPECT_TRUE(contains(m, "directory")) << m;
  // empty and whitespace-only
  testsupport::spit(tmp / "empty.toml", "");
  m = load_error(tmp / "empty.toml");
  EXPECT_TRUE(contains(m, "empty")) << m;
  EXPECT_TRUE(contains(m, tmp / "empty.toml")) << m;
  testsupport::spit(tmp / "blank.toml", "  \n\t\n");
  m = load_error(tmp / "blank.toml");
  EXPECT_TRUE(contains(m, "empty")) << m;
  // binary
  testsupport::spit(tmp / "bin.toml", std::string("title = \"a\"\n\0\x01", 14));
  m = load_error(tmp / "bin.toml");
  EXPECT_TRUE(contains(m, "bin.toml")) << m;
  // invalid TOML through load_case names the file
  testsupport::spit(tmp / "bad.toml", "[geometry\n");
  m = load_error(tmp / "bad.toml");
  EXPECT_TRUE(contains(m, "invalid TOML")) << m;
  EXPECT_TRUE(contains(m, tmp / "bad.toml")) << m;
  // an unknown key in a file names the key
  testsupport::spit(tmp / "unk.toml", "[run]\nt_ende = 3\n");
  m = load_error(tmp / "unk.toml");
  EXPECT_TRUE(contains(m, "run.t_ende")) << m;
  EXPECT_TRUE(contains(m, "'run.t_end'")) << m;
}

TEST(CaseReject, CrossKeyConstraints) {
  auto m = parse_error("[run]\nt_end = 1\noutput_interval = 2\n");
  EXPECT_TRUE(contains(m, "run.output_interval")) << m;
  m = parse_error("[stability]\nlambda_min = 5\nlambda_max = 2\n");
  EXPECT_TRUE(contains(m, "stability.lambda_min")) << m;
  m = parse_error("[geometry]\nW = 80\n[initial]\nkind = \"two_layer\"\nperturbation_wavelength = 30\n");
  EXPECT_TRUE(contains(m, "initial.perturbation_wavelength")) << m;
  EXPECT_NO_THROW(parse_case_text("[geometry]\nW = 80\n[initial]\nkind = \"two_layer\"\nperturbation_wavelength = 20\n"));
}

// ---- --set overrides ----------------------------------------------------------

TEST(CaseSet, AppliesTypedValues) {
  Case c;
  c.set_from_string("geometry.theta_deg=24.5");
  EXPECT_DOUBLE_EQ(c.real("geometry.theta_deg"), 24.5);
  c.set_from_string("geometry.H=30");  // integer text for a real key
  EXPECT_DOUBLE_EQ(c.real("geometry.H"), 30.0);
  c.set_from_string("initial.seed=12345");
  EXPECT_EQ(c.integer("initial.seed"), 12345);
  c.set_from_string("continuum.model.segregation=false");
  EXPECT_FALSE(c.flag("continuum.model.segregation"));
  c.set_from_string("continuum.model.segregation=true");
  EXPECT_TRUE(c.flag("continuum.model.segregation"));
  c.set_from_string("initial.kind=two_layer");
  EXPECT_EQ(c.str("initial.kind"), "two_layer");
  c.set_from_string("title=\"quoted title\"");
  EXPECT_EQ(c.str("title"), "quoted title");
  c.set_from_string("description=a=b");  // only the first '=' separates
  EXPECT_EQ(c.str("description"), "a=b");
  c.set_from_string("continuum.model.diffusivity_value=1e-6");
  EXPECT_TRUE(c.has("continuum.model.diffusivity_value"));
  EXPECT_DOUBLE_EQ(c.real("continuum.model.diffusivity_value"), 1e-6);
  ASSERT_EQ(c.overrides.size(), 9u);
  EXPECT_EQ(c.overrides.front(), "geometry.theta_deg=24.5");
}

TEST(CaseSet, OverridesApplyAfterTheFile) {
  const Case c = parse_case_text("[geometry]\ntheta_deg = 22\n", "f", {"geometry.theta_deg=26"});
  EXPECT_DOUBLE_EQ(c.real("geometry.theta_deg"), 26.0);
  ASSERT_EQ(c.overrides.size(), 1u);
  // and they are recorded in the resolved TOML
  EXPECT_NE(c.to_toml().find("geometry.theta_deg=26"), std::string::npos);
}

TEST(CaseSet, SameValidationAsFile) {
  auto m = set_error("geometry.thetadeg=24");
  EXPECT_TRUE(contains(m, "geometry.thetadeg")) << m;
  EXPECT_TRUE(contains(m, "'geometry.theta_deg'")) << m;
  m = set_error("geometry.theta_deg=abc");
  EXPECT_TRUE(contains(m, "geometry.theta_deg")) << m;
  EXPECT_TRUE(contains(m, "not a number")) << m;
  m = set_error("geometry.theta_deg=24deg");
  EXPECT_TRUE(contains(m, "not a number")) << m;
  m = set_error("geometry.theta_deg=");
  EXPECT_TRUE(contains(m, "geometry.theta_deg")) << m;
  m = set_error("geometry.theta_deg=95");
  EXPECT_TRUE(contains(m, "geometry.theta_deg")) << m;
  EXPECT_TRUE(contains(m, "[0, 90)")) << m;
  m = set_error("geometry.H=0");
  EXPECT_TRUE(contains(m, "geometry.H")) << m;
  for (const char* v : {"nan", "inf", "-inf", "NAN", "infinity", "1e400"}) {
    m = set_error(std::string("geometry.H=") + v);
    EXPECT_TRUE(contains(m, "geometry.H")) << v << ": " << m;
  }
  m = set_error("initial.seed=1.5");
  EXPECT_TRUE(contains(m, "initial.seed")) << m;
  m = set_error("initial.seed=99999999999999999999999");
  EXPECT_TRUE(contains(m, "initial.seed")) << m;
  m = set_error("continuum.nx=2");
  EXPECT_TRUE(contains(m, "continuum.nx")) << m;
  m = set_error("continuum.model.segregation=maybe");
  EXPECT_TRUE(contains(m, "continuum.model.segregation")) << m;
  EXPECT_TRUE(contains(m, "true or false")) << m;
  m = set_error("initial.kind=three_layer");
  EXPECT_TRUE(contains(m, "initial.kind")) << m;
  EXPECT_TRUE(contains(m, "two_layer")) << m;
  m = set_error("geometry.length_unit=cm");
  EXPECT_TRUE(contains(m, "geometry.length_unit")) << m;
  m = set_error("geometry.theta_deg");  // no '='
  EXPECT_TRUE(contains(m, "KEY=VALUE")) << m;
  m = set_error("=24");
  EXPECT_TRUE(contains(m, "KEY=VALUE")) << m;
  m = set_error("geometry=24");  // a section, not a key
  EXPECT_TRUE(contains(m, "geometry")) << m;
}

TEST(CaseSet, FailedSetLeavesValueUnchanged) {
  Case c;
  EXPECT_THROW(c.set_from_string("geometry.theta_deg=95"), InputError);
  EXPECT_DOUBLE_EQ(c.real("geometry.theta_deg"), 23.0);
  EXPECT_TRUE(c.overrides.empty());
  EXPECT_THROW(c.unset("geometry.H"), InputError);  // has a default
  c.set_from_string("continuum.model.diffusivity_value=2e-6");
  c.unset("continuum.model.diffusivity_value");
  EXPECT_FALSE(c.has("continuum.model.diffusivity_value"));
}

TEST(CaseSet, UnknownKeyInAccessorsIsInputError) {
  Case c;
  try {
    c.real("geometry.Hx");
    FAIL() << "no exception";
  } catch (const InputError& e) {
    EXPECT_TRUE(contains(e.what(), "'geometry.H'")) << e.what();
  }
}

// ---- serialisation, hash, differences ----------------------------------------

namespace {
Case nondefault_case() {
  const std::string text = R"(title = "round \"trip\" \\ case"
description = "tab	and quotes ' inside"
[material]
d_small = 0.0061
rho_small = 1234.5678901234567
size_ratio = 1.7320508075688772
density_ratio = 0.30000000000000004
[geometry]
H = 24
W = 96.5
theta_deg = 24.123456789012345
[initial]
kind = "two_layer"
large_fraction = 0.37
perturbation_amplitude = 0.05
perturbation_wavelength = 24.125
seed = 9007199254740991
[run]
t_end = 12.5
output_interval = 0.1
[continuum]
nx = 64
min_dt = 1e-10
rtol = 3.3e-5
[continuum.model]
segregation = false
viscosity = "constant"
viscosity_value = 123456789012.34567
diffusivity_value = 7.5e-7
[dem]
k_n = 999999999999.0
dt_over_contact_time = 0.015625
)";
  return parse_case_text(text, "nondefault.toml");
}
}  // namespace

TEST(CaseToml, RoundTripGivesIdenticalValuesAndHash) {
  for (const Case& c : {parse_case_text("", "defaults.toml"), nondefault_case()}) {
    const std::string toml = c.to_toml();
    Case back;
    ASSERT_NO_THROW(back = parse_case_text(toml, "resolved.toml")) << toml;
    EXPECT_EQ(back.values(), c.values()) << toml;
    EXPECT_TRUE(c.differing_keys(back).empty());
    EXPECT_EQ(back.hash(), c.hash());
    EXPECT_EQ(back.to_toml().substr(back.to_toml().find('\n')), toml.substr(toml.find('\n')))
        << "second serialisation differs";
  }
  // the non-default case really is non-default and keeps its unset/set optional keys
  const Case n = nondefault_case();
  EXPECT_EQ(n.integer("initial.seed"), 9007199254740991LL);
  EXPECT_DOUBLE_EQ(n.real("continuum.model.diffusivity_value"), 7.5e-7);
  EXPECT_NE(n.hash(), Case().hash());
}

TEST(CaseToml, RoundTripOfAnUnsetOptionalKey) {
  const Case c = parse_case_text("", "x");
  ASSERT_FALSE(c.has("continuum.model.diffusivity_value"));
  const Case back = parse_case_text(c.to_toml(), "y");
  EXPECT_FALSE(back.has("continuum.model.diffusivity_value"));
}

TEST(CaseToml, RoundTripOfExtremeButValidReals) {
  // Values at the edges of what the schema allows must survive case.resolved.toml.
  Case c;
  c.set("continuum.rtol", 1e-300);
  c.set("continuum.atol", 4.9406564584124654e-324);  // smallest subnormal, inside (0, 1]
  c.set("dem.k_n", 1e12);
  c.set("geometry.H", 1e6);
  c.set("material.d_small", 1e-6);
  c.set("geometry.theta_deg", std::nextafter(90.0, 0.0));
  c.resolve();
  Case back;
  ASSERT_NO_THROW(back = parse_case_text(c.to_toml(), "extreme.toml")) << c.to_toml();
  EXPECT_EQ(back.values(), c.values());
}

TEST(CaseToml, RoundTripOfMultiLineStrings) {
  // A valid case file may hold a multi-line description (TOML """...""");
  // case.resolved.toml must still be valid TOML with the same value.
  const Case c = parse_case_text("description = \"\"\"line one\nline two\"\"\"\n", "ml.toml");
  ASSERT_EQ(c.str("description"), "line one\nline two");
  Case back;
  ASSERT_NO_THROW(back = parse_case_text(c.to_toml(), "resolved.toml"))
      << "to_toml() of a string with a newline is not valid TOML:\n" << c.to_toml().substr(0, 300);
  EXPECT_EQ(back.str("description"), "line one\nline two");
}

TEST(CaseHash, IgnoresPrefixesAndDetectsChanges) {
  const Case a = parse_case_text("", "a");
  const Case b = parse_case_text("[run]\nt_end = 99\noutput_interval = 1\n", "b");
  const Case t = parse_case_text("title = \"other\"\n", "t");
  const Case g = parse_case_text("[geometry]\ntheta_deg = 24\n", "g");
  EXPECT_EQ(a.hash().size(), 16u);
  EXPECT_EQ(a.hash().find_first_not_of("0123456789abcdef"), std::string::npos);
  EXPECT_EQ(a.hash(), parse_case_text("", "a2").hash());  // stable
  EXPECT_NE(a.hash(), b.hash());
  EXPECT_EQ(a.hash({"run."}), b.hash({"run."}));
  EXPECT_NE(a.hash(), t.hash());
  EXPECT_EQ(a.hash({"title"}), t.hash({"title"}));
  EXPECT_NE(a.hash({"run.", "title"}), g.hash({"run.", "title"}));
  // The name and source path are not part of the physical case.
  Case n = a;
  n.name = "renamed";
  n.source_path = "elsewhere.toml";
  EXPECT_EQ(n.hash(), a.hash());
}

TEST(CaseDiff, DifferingKeys) {
  const Case a = parse_case_text("", "a");
  const Case b = parse_case_text("[geometry]\ntheta_deg = 24\n[run]\nt_end = 30\n", "b");
  EXPECT_EQ(a.differing_keys(b), (std::vector<std::string>{"geometry.theta_deg", "run.t_end"}));
  EXPECT_EQ(b.differing_keys(a), (std::vector<std::string>{"geometry.theta_deg", "run.t_end"}));
  EXPECT_TRUE(a.differing_keys(a).empty());
  // A set optional key against an unset one counts; so does a changed derived default.
  const Case c = parse_case_text("[continuum.model]\ndiffusivity_value = 1e-6\n[initial]\nlarge_fraction = 0.4\n", "c");
  EXPECT_EQ(a.differing_keys(c), (std::vector<std::string>{"continuum.model.diffusivity_value",
                                                           "initial.interface_height", "initial.large_fraction"}));
}

TEST(CaseSchema, MarkdownListsEveryKeyAndNearestIsExactForKnownKeys) {
  const auto& s = granrt::Schema::granrt();
  const std::string md = s.markdown();
  for (const auto& k : s.keys()) {
    const auto dot = k.name.rfind('.');
    const std::string leaf = dot == std::string::npos ? k.name : k.name.substr(dot + 1);
    EXPECT_NE(md.find("| `" + leaf + "` |"), std::string::npos) << k.name;
    EXPECT_EQ(s.nearest(k.name), k.name);
    EXPECT_FALSE(k.doc.empty()) << k.name;
    EXPECT_FALSE(k.unit.empty()) << k.name;
  }
  EXPECT_NE(md.find("derived: 1 - large_fraction"), std::string::npos);
}
