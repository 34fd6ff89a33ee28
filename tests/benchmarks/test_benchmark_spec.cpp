// The benchmark folder's declaration, benchmarks/<name>/tolerances.toml (driver/benchmark_spec.hpp):
//   1. a well-formed file is read as written: command, args, known_failing, and per quantity the
//      measure, its input, the reference of each kind and the tolerance with its justification;
//   2. a malformed one is refused with a message naming the file, the quantity and the key (an
//      unknown key, a missing reference, a tolerance that is zero, negative or not a number, one
//      without its 'why', a reference of no or of two kinds, invalid TOML, no quantity at all);
//   3. the verdict: |value - reference| <= absolute + relative |reference| passes, including the
//      edge itself, anything beyond it fails, and so does a value that is not finite.
// Synthetic folders in a temporary directory; nothing is run.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>

#include "../common/test_support.hpp"
#include "driver/benchmark_spec.hpp"
#include "granrt/errors.hpp"

namespace {

using granrt::benchmarks::BenchmarkSpec;
using granrt::benchmarks::QuantitySpec;
using granrt::benchmarks::ReferenceSpec;
using testsupport::TempDir;

// A benchmark folder holding only `tolerances` as its tolerances.toml.
std::string folder(const TempDir& tmp, const std::string& tolerances) {
  const std::string dir = tmp / "my_case";
  testsupport::fs::create_directories(dir);
  testsupport::spit(dir + "/tolerances.toml", tolerances);
  return dir;
}

// The message of the InputError that reading `tolerances` throws ("" if it throws none).
std::string refusal(const std::string& tolerances) {
  TempDir tmp;
  try {
    granrt::benchmarks::read_benchmark_spec(folder(tmp, tolerances));
  } catch (const granrt::InputError& e) {
    return e.what();
  }
  return "";
}

bool contains(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

const char* kOneQuantity = R"(
[[quantity]]
name = "t_peak"
measure = "vrms_first_peak_time"
reference = { value = 2.5, source = "exact" }
relative = 0.02
why = "the measured discretisation error"
)";

TEST(BenchmarkSpec, ReadsEveryEntryAsWritten) {
  TempDir tmp;
  const std::string dir = folder(tmp, R"(
command = "stability"
args = ["--mode", "2"]
known_failing = "the model does not meet it yet"

[[quantity]]
name = "v_peak"
measure = "vrms_first_peak_value"
reference = { value = 3, source = "Table 2" }
absolute = 1e-4
relative = 0.01
why = "measured +0.39% at 58 x 32"

[[quantity]]
name = "t_peak"
measure = "vrms_first_peak_time"
reference = { csv = "reference.csv" }
relative = 0.02
why = "measured +0.98%"

[[quantity]]
name = "SI plateau"
measure = "si_plateau"
reference = { series = "dem_si.csv" }
absolute = 1
why = "seed spread"

[[quantity]]
name = "core rms"
measure = "core_profile_rms"
input = "dem_profile.csv"
reference = { analytic = "rt_linear_growth_rate" }
absolute = 0.1
why = "criterion 3"
)");
  const BenchmarkSpec b = granrt::benchmarks::read_benchmark_spec(dir);
  EXPECT_EQ(b.name, "my_case");
  EXPECT_EQ(b.command, "stability");
  EXPECT_EQ(b.args, (std::vector<std::string>{"--mode", "2"}));
  EXPECT_EQ(b.known_failing, "the model does not meet it yet");
  ASSERT_EQ(b.quantities.size(), 4u);

  const QuantitySpec& v = b.quantities[0];
  EXPECT_EQ(v.name, "v_peak");
  EXPECT_EQ(v.measure, "vrms_first_peak_value");
  EXPECT_EQ(v.input, "");
  EXPECT_EQ(v.reference.kind, ReferenceSpec::Kind::value);
  EXPECT_EQ(v.reference.value, 3.0);  // an integer is a number too
  EXPECT_EQ(v.reference.source, "Table 2");
  EXPECT_EQ(v.absolute, 1e-4);
  EXPECT_EQ(v.relative, 0.01);
  EXPECT_EQ(v.why, "measured +0.39% at 58 x 32");

  EXPECT_EQ(b.quantities[1].reference.kind, ReferenceSpec::Kind::csv);
  EXPECT_EQ(b.quantities[1].reference.name, "reference.csv");
  EXPECT_EQ(b.quantities[1].absolute, 0.0);
  EXPECT_EQ(b.quantities[2].reference.kind, ReferenceSpec::Kind::series);
  EXPECT_EQ(b.quantities[2].reference.name, "dem_si.csv");
  EXPECT_EQ(b.quantities[2].absolute, 1.0);
  EXPECT_EQ(b.quantities[3].reference.kind, ReferenceSpec::Kind::analytic);
  EXPECT_EQ(b.quantities[3].reference.name, "rt_linear_growth_rate");
  EXPECT_EQ(b.quantities[3].input, "dem_profile.csv");
}

TEST(BenchmarkSpec, DefaultsToTheContinuumCommandExpectedToPass) {
  TempDir tmp;
  const BenchmarkSpec b = granrt::benchmarks::read_benchmark_spec(folder(tmp, kOneQuantity));
  EXPECT_EQ(b.command, "continuum");
  EXPECT_TRUE(b.args.empty());
  EXPECT_EQ(b.known_failing, "");
}

TEST(BenchmarkSpec, EveryBenchmarkFolderOfTheRepositoryIsRead) {
  int folders = 0;
  for (const auto& e : testsupport::fs::directory_iterator(std::string(GRANRT_SOURCE_DIR) + "/benchmarks")) {
    if (!testsupport::fs::exists(e.path() / "tolerances.toml")) continue;
    ++folders;
    const BenchmarkSpec b = granrt::benchmarks::read_benchmark_spec(e.path());
    EXPECT_FALSE(b.quantities.empty()) << e.path();
  }
  EXPECT_GT(folders, 0);
}

TEST(BenchmarkSpec, RefusesAnUnknownKeyNamingItAndItsPlace) {
  // A misspelt tolerance in a quantity: named with the file and the quantity.
  std::string m = refusal(R"(
[[quantity]]
name = "t_peak"
measure = "vrms_first_peak_time"
reference = { value = 2.5 }
relative = 0.02
relativ = 0.5
why = "w"
)");
  EXPECT_TRUE(contains(m, "my_case/tolerances.toml")) << m;
  EXPECT_TRUE(contains(m, "quantity 't_peak'")) << m;
  EXPECT_TRUE(contains(m, "unknown key 'relativ'")) << m;

  // At the top level (a misspelt known_failing would silently expect a pass).
  m = refusal(std::string("known_faling = \"why\"\n") + kOneQuantity);
  EXPECT_TRUE(contains(m, "tolerances.toml")) << m;
  EXPECT_TRUE(contains(m, "unknown key 'known_faling'")) << m;

  // In a reference.
  m = refusal(R"(
[[quantity]]
name = "t_peak"
measure = "vrms_first_peak_time"
reference = { value = 2.5, sorce = "exact" }
relative = 0.02
why = "w"
)");
  EXPECT_TRUE(contains(m, "quantity 't_peak'.reference")) << m;
  EXPECT_TRUE(contains(m, "unknown key 'sorce'")) << m;
}

TEST(BenchmarkSpec, RefusesAQuantityWithoutReference) {
  const std::string m = refusal(R"(
[[quantity]]
name = "t_peak"
measure = "vrms_first_peak_time"
relative = 0.02
why = "w"
)");
  EXPECT_TRUE(contains(m, "my_case/tolerances.toml quantity 't_peak'")) << m;
  EXPECT_TRUE(contains(m, "no 'reference'")) << m;
}

TEST(BenchmarkSpec, RefusesAReferenceOfNoOrOfTwoKinds) {
  const std::string base = R"(
[[quantity]]
name = "t_peak"
measure = "vrms_first_peak_time"
relative = 0.02
why = "w"
)";
  for (const std::string reference : {"reference = { source = \"exact\" }", "reference = { value = 1.0, csv = \"r.csv\" }"}) {
    const std::string m = refusal(base + reference + "\n");
    EXPECT_TRUE(contains(m, "quantity 't_peak'.reference")) << reference << ": " << m;
    EXPECT_TRUE(contains(m, "exactly one of value, csv, series, analytic")) << reference << ": " << m;
  }
}

TEST(BenchmarkSpec, RefusesABadTolerance) {
  const std::string base = R"(
[[quantity]]
name = "t_peak"
measure = "vrms_first_peak_time"
reference = { value = 2.5 }
why = "w"
)";
  // None, zero, negative: no tolerance the driver could judge by.
  for (const std::string tol : {"", "absolute = 0.0", "relative = -0.01", "absolute = 0.1\nrelative = -0.01"}) {
    const std::string m = refusal(base + tol + "\n");
    EXPECT_TRUE(contains(m, "my_case/tolerances.toml quantity 't_peak'")) << tol << ": " << m;
    EXPECT_TRUE(contains(m, "needs a positive 'absolute' or 'relative' tolerance")) << tol << ": " << m;
  }
  // Not a number: the key is named.
  const std::string m = refusal(base + "relative = \"2%\"\n");
  EXPECT_TRUE(contains(m, "quantity 't_peak'")) << m;
  EXPECT_TRUE(contains(m, "'relative' must be a number")) << m;
}

TEST(BenchmarkSpec, RefusesAToleranceWithoutJustification) {
  for (const std::string why : {"", "why = \"\"\n"}) {
    const std::string m = refusal(R"(
[[quantity]]
name = "t_peak"
measure = "vrms_first_peak_time"
reference = { value = 2.5 }
relative = 0.02
)" + why);
    EXPECT_TRUE(contains(m, "quantity 't_peak'")) << m;
    EXPECT_TRUE(contains(m, "justification ('why')")) << m;
  }
}

TEST(BenchmarkSpec, RefusesAQuantityWithoutNameOrMeasure) {
  std::string m = refusal("[[quantity]]\nmeasure = \"si_plateau\"\nreference = { value = 0.5 }\nabsolute = 0.1\nwhy = \"w\"\n");
  EXPECT_TRUE(contains(m, "tolerances.toml [[quantity]]: no 'name'")) << m;
  m = refusal("[[quantity]]\nname = \"SI\"\nreference = { value = 0.5 }\nabsolute = 0.1\nwhy = \"w\"\n");
  EXPECT_TRUE(contains(m, "quantity 'SI': no 'measure'")) << m;
}

TEST(BenchmarkSpec, RefusesAFolderWithoutQuantitiesOrWithoutFile) {
  std::string m = refusal("command = \"continuum\"\n");
  EXPECT_TRUE(contains(m, "my_case/tolerances.toml: no [[quantity]]")) << m;

  m = refusal("[[quantity]\nname = \"x\"\n");
  EXPECT_TRUE(contains(m, "invalid TOML in")) << m;
  EXPECT_TRUE(contains(m, "my_case/tolerances.toml")) << m;
  EXPECT_EQ(m.find('\n'), std::string::npos) << m;  // one line, not toml11's excerpt

  TempDir tmp;
  try {
    granrt::benchmarks::read_benchmark_spec(tmp / "no_such_benchmark");
    FAIL() << "a folder without tolerances.toml was read";
  } catch (const granrt::InputError& e) {
    EXPECT_TRUE(contains(e.what(), "no_such_benchmark/tolerances.toml: no such file")) << e.what();
  }
}

// ---- the verdict ------------------------------------------------------------------------------

QuantitySpec tolerance(double absolute, double relative) {
  QuantitySpec q;
  q.absolute = absolute;
  q.relative = relative;
  return q;
}

// Dyadic numbers, so that value - reference and the tolerance are exact and the edge is the edge.
TEST(BenchmarkVerdict, AbsoluteTolerancePassesAtTheEdgeAndFailsBeyond) {
  const QuantitySpec q = tolerance(0.25, 0.0);
  EXPECT_EQ(q.tolerance(1.0), 0.25);
  EXPECT_TRUE(q.passes(1.25, 1.0));
  EXPECT_TRUE(q.passes(0.75, 1.0));
  EXPECT_FALSE(q.passes(std::nextafter(1.25, 2.0), 1.0));
  EXPECT_FALSE(q.passes(std::nextafter(0.75, 0.0), 1.0));
  // An exact reference of 0 (a symmetry): the absolute tolerance alone.
  EXPECT_TRUE(q.passes(-0.25, 0.0));
  EXPECT_FALSE(q.passes(-0.5, 0.0));
}

TEST(BenchmarkVerdict, RelativeToleranceScalesWithTheReferenceMagnitude) {
  const QuantitySpec q = tolerance(0.0, 0.125);
  EXPECT_EQ(q.tolerance(4.0), 0.5);
  EXPECT_EQ(q.tolerance(-4.0), 0.5);  // |reference|: a negative growth rate is judged alike
  EXPECT_TRUE(q.passes(4.5, 4.0));
  EXPECT_TRUE(q.passes(-3.5, -4.0));
  EXPECT_FALSE(q.passes(std::nextafter(4.5, 5.0), 4.0));
  EXPECT_FALSE(q.passes(std::nextafter(-4.5, -5.0), -4.0));
  // With a reference of 0 a relative tolerance admits only the exact value.
  EXPECT_TRUE(q.passes(0.0, 0.0));
  EXPECT_FALSE(q.passes(1e-300, 0.0));
}

TEST(BenchmarkVerdict, AbsoluteAndRelativeToleranceAdd) {
  const QuantitySpec q = tolerance(0.25, 0.125);
  EXPECT_EQ(q.tolerance(2.0), 0.5);
  EXPECT_TRUE(q.passes(2.5, 2.0));
  EXPECT_FALSE(q.passes(std::nextafter(2.5, 3.0), 2.0));
}

TEST(BenchmarkVerdict, AValueThatIsNotFiniteFails) {
  const QuantitySpec q = tolerance(1e300, 1.0);
  EXPECT_FALSE(q.passes(std::nan(""), 1.0));  // e.g. no v_rms peak before the end of the run
  EXPECT_FALSE(q.passes(std::numeric_limits<double>::infinity(), 1.0));
}

}  // namespace
