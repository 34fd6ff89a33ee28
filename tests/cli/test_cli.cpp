// The granrt command line, run as a real process: help/version, the exit-status
// contract for bad input (exit 2, one "granrt: error:" line naming the problem,
// never a crash), `keys --markdown` against docs/case-format.md, and
// `analyze` / `compare` on synthetic run directories.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "../common/test_support.hpp"
#include "granrt/version.hpp"

namespace fs = std::filesystem;
using testsupport::entries;
using testsupport::MiniJson;
using testsupport::slurp;
using testsupport::spit;
using testsupport::SyntheticRun;
using testsupport::TempDir;

namespace {

struct Result {
  int status = -1;        ///< exit status (-1 if killed by a signal)
  int signal = 0;         ///< terminating signal, if any
  std::string out, err;
  std::vector<std::string> err_lines() const {
    std::vector<std::string> lines;
    std::istringstream is(err);
    std::string l;
    while (std::getline(is, l)) lines.push_back(l);
    return lines;
  }
  std::string first_err_line() const {
    const auto l = err_lines();
    return l.empty() ? "" : l.front();
  }
};

std::string quote(const std::string& s) {
  std::string q = "'";
  for (char c : s) {
    if (c == '\'') q += "'\\''";
    else q += c;
  }
  return q + "'";
}

// Run `granrt ARGS...` in directory `cwd`; stdout/stderr captured to files there.
Result run(const std::string& cwd, const std::vector<std::string>& args, const std::string& env = "") {
  const std::string out = (fs::path(cwd) / ".stdout").string(), err = (fs::path(cwd) / ".stderr").string();
  std::string cmd = "cd " + quote(cwd) + " && " + env + " GRANRT_PLOT_SCRIPT=/nonexistent/plot_run.py " + quote(GRANRT_BINARY);
  for (const auto& a : args) cmd += " " + quote(a);
  cmd += " > " + quote(out) + " 2> " + quote(err) + " < /dev/null";
  const int st = std::system(cmd.c_str());
  Result r;
  if (WIFEXITED(st)) r.status = WEXITSTATUS(st);
  if (WIFSIGNALED(st)) r.signal = WTERMSIG(st);
  r.out = slurp(out);
  r.err = slurp(err);
  fs::remove(out);
  fs::remove(err);
  return r;
}

bool contains(const std::string& hay, const std::string& needle) { return hay.find(needle) != std::string::npos; }

// The bad-input contract: exit 2, one line "granrt: error: ..." containing every `needle`.
void expect_bad_input(const Result& r, const std::vector<std::string>& needles, bool one_line = true) {
  EXPECT_EQ(r.signal, 0) << "killed by signal " << r.signal << "\n" << r.err;
  EXPECT_EQ(r.status, 2) << "stderr:\n" << r.err;
  EXPECT_EQ(r.first_err_line().rfind("granrt: error: ", 0), 0u) << "stderr:\n" << r.err;
  if (one_line) {
    EXPECT_EQ(r.err_lines().size(), 1u) << "stderr is not one line:\n" << r.err;
  }
  for (const auto& n : needles) {
    EXPECT_TRUE(contains(r.first_err_line(), n)) << "missing '" << n << "' in: " << r.err;
  }
  for (const char* crash : {"terminate called", "Aborted", "Segmentation", "core dumped", "internal error"})
    EXPECT_FALSE(contains(r.err, crash)) << r.err;
}

class Cli : public ::testing::Test {
 protected:
  void SetUp() override {
    ASSERT_TRUE(fs::exists(GRANRT_BINARY)) << GRANRT_BINARY;
    spit(tmp / "ok.toml", "title = \"ok\"\n[geometry]\nH = 20\ntheta_deg = 23\n[run]\nt_end = 1\noutput_interval = 0.5\n");
  }
  Result granrt(const std::vector<std::string>& args) { return run(tmp.path(), args); }
  TempDir tmp;
};

const std::vector<std::string> kSubcommands = {"continuum", "channel", "dem",     "stability", "map",
                                               "calibrate", "compare", "analyze", "keys"};

}  // namespace

// ---- help and version --------------------------------------------------------------

TEST_F(Cli, HelpListsEverySubcommand) {
  for (const char* h : {"--help", "-h"}) {
    const Result r = granrt({h});
    EXPECT_EQ(r.status, 0) << r.err;
    EXPECT_TRUE(contains(r.out, "usage: granrt")) << r.out;
    for (const auto& s : kSubcommands) EXPECT_TRUE(contains(r.out, "  " + s + " ")) << s;
    EXPECT_TRUE(r.err.empty()) << r.err;
  }
}

TEST_F(Cli, Version) {
  const Result r = granrt({"--version"});
  EXPECT_EQ(r.status, 0);
  EXPECT_EQ(r.out, "granrt " + std::string(granrt::kVersionString) + "\n");
  EXPECT_TRUE(contains(r.out, granrt::kVersion));
}

TEST_F(Cli, SubcommandHelp) {
  for (const auto& s : kSubcommands) {
    const Result r = granrt({s, "--help"});
    EXPECT_EQ(r.status, 0) << s << ": " << r.err;
    EXPECT_EQ(r.out.rfind("usage: granrt " + s, 0), 0u) << s << ":\n" << r.out;
    EXPECT_TRUE(contains(r.out, "--help")) << s;
    // --help ends parsing: what follows is not looked at
    const Result r2 = granrt({s, "--help", "--frobnicate"});
    EXPECT_EQ(r2.status, 0) << s << ": " << r2.err;
  }
  EXPECT_TRUE(contains(granrt({"continuum", "--help"}).out, "--set KEY=VALUE"));
  EXPECT_TRUE(contains(granrt({"map", "--help"}).out, "--vary"));
  EXPECT_TRUE(contains(granrt({"dem", "--help"}).out, "--restart"));
}

// ---- bad command lines -----------------------------------------------------------------

TEST_F(Cli, NoSubcommand) {
  const Result r = granrt({});
  expect_bad_input(r, {"no subcommand"}, /*one_line=*/false);  // followed by the main help
}

// Under an MPI launcher `map` and `continuum` use the ranks (tests/continuum/test_continuum_mpi.cpp);
// the others refuse instead of running the case once per rank into the same directory.
TEST_F(Cli, SingleProcessCommandsRefuseAnMpiLaunch) {
  const std::string two_ranks = "OMPI_COMM_WORLD_SIZE=2 OMPI_COMM_WORLD_RANK=";
  for (const char* cmd : {"dem", "stability"}) {
    const Result r0 = run(tmp.path(), {cmd, "ok.toml", "--out", "r"}, two_ranks + "0");
    expect_bad_input(r0, {std::string("granrt ") + cmd, "2 MPI ranks", "granrt map"});
    const Result r1 = run(tmp.path(), {cmd, "ok.toml", "--out", "r"}, two_ranks + "1");
    EXPECT_EQ(r1.status, 2);
    EXPECT_EQ(r1.err, "") << "rank 1 must stay silent: " << r1.err;
    EXPECT_FALSE(fs::exists(tmp / "r")) << cmd << ": nothing is written";
  }
  // MPICH / Slurm PMI variables too; a launch on one rank is an ordinary run.
  expect_bad_input(run(tmp.path(), {"stability", "ok.toml", "--out", "r"}, "PMI_SIZE=4 PMI_RANK=0"), {"4 MPI ranks"});
  EXPECT_EQ(run(tmp.path(), {"keys"}, "OMPI_COMM_WORLD_SIZE=1 OMPI_COMM_WORLD_RANK=0").status, 0);
}

TEST_F(Cli, UnknownSubcommand) { expect_bad_input(granrt({"continuun", "ok.toml"}), {"'continuun'", "continuum"}); }

TEST_F(Cli, UnknownOption) {
  expect_bad_input(granrt({"continuum", "ok.toml", "--frobnicate"}), {"'--frobnicate'"});
  expect_bad_input(granrt({"analyze", "somewhere", "--force"}), {"'--force'"});
  expect_bad_input(granrt({"continuum", "ok.toml", "-x"}), {"'-x'"});
}

TEST_F(Cli, MissingOptionValueAndExtraArguments) {
  expect_bad_input(granrt({"continuum", "ok.toml", "--out"}), {"--out"});
  expect_bad_input(granrt({"continuum", "ok.toml", "--set"}), {"--set"});
  expect_bad_input(granrt({"continuum", "ok.toml", "ok.toml"}), {"unexpected argument"});
  expect_bad_input(granrt({"continuum"}), {"missing argument"});
  expect_bad_input(granrt({"keys", "extra"}), {"unexpected argument"});
  expect_bad_input(granrt({"map", "ok.toml", "--vary", "geometry.theta_deg=20:25:3", "--method", "cubic"}), {"cubic"});
}

TEST_F(Cli, BadKeyViaSetNamesNearestKey) {
  for (const char* sub : {"continuum", "dem", "stability"})
    expect_bad_input(granrt({sub, "ok.toml", "--set", "geometry.thetadeg=24"}),
                     {"'geometry.thetadeg'", "'geometry.theta_deg'"});
  expect_bad_input(granrt({"continuum", "ok.toml", "--set=geometry.HH=3"}), {"'geometry.HH'", "'geometry.H'"});
  expect_bad_input(granrt({"continuum", "ok.toml", "--set", "theta_deg"}), {"KEY=VALUE"});
}

TEST_F(Cli, BadValueViaSet) {
  expect_bad_input(granrt({"continuum", "ok.toml", "--set", "geometry.theta_deg=steep"}),
                   {"geometry.theta_deg", "steep", "not a number"});
  expect_bad_input(granrt({"dem", "ok.toml", "--set", "continuum.model.segregation=perhaps"}),
                   {"continuum.model.segregation", "true or false"});
  expect_bad_input(granrt({"continuum", "ok.toml", "--set", "initial.kind=three_layer"}),
                   {"initial.kind", "two_layer"});
  expect_bad_input(granrt({"continuum", "ok.toml", "--set", "geometry.H=nan"}), {"geometry.H", "finite"});
}

TEST_F(Cli, OutOfRangeValueNamesKeyAndRange) {
  expect_bad_input(granrt({"continuum", "ok.toml", "--set", "geometry.theta_deg=95"}),
                   {"geometry.theta_deg", "95", "[0, 90)"});
  expect_bad_input(granrt({"stability", "ok.toml", "--set", "material.restitution=0"}),
                   {"material.restitution", "(0, 1]"});
}

// The DEM contact sub-models (dem.contact.*): an unknown law, a law without any tangential force,
// a reference speed out of range and a restitution the hertz (Tsuji) damping cannot reach.
TEST_F(Cli, BadContactLawNamesTheKey) {
  expect_bad_input(granrt({"dem", "ok.toml", "--set", "dem.contact.normal=hetz"}), {"dem.contact.normal", "hertz"});
  expect_bad_input(granrt({"dem", "ok.toml", "--set", "dem.contact.tangential=linear_nohistory"}),
                   {"dem.contact.tangential", "dem.tangential_damping"});
  expect_bad_input(granrt({"dem", "ok.toml", "--set", "dem.contact.reference_speed=0"}),
                   {"dem.contact.reference_speed", "(0, 1000]"});
  expect_bad_input(granrt({"dem", "ok.toml", "--set", "dem.contact.normal=hertz", "--set", "material.restitution=0.001"}),
                   {"material.restitution", "hertz"});
}

TEST_F(Cli, UnknownKeyInCaseFile) {
  spit(tmp / "unk.toml", "[geometry]\nthetadeg = 24\n");
  expect_bad_input(granrt({"continuum", "unk.toml"}), {"'geometry.thetadeg'", "'geometry.theta_deg'"});
  spit(tmp / "sec.toml", "[geometri]\nH = 20\n");
  expect_bad_input(granrt({"dem", "sec.toml"}), {"geometri"});
  spit(tmp / "range.toml", "[geometry]\ntheta_deg = 91\n");
  expect_bad_input(granrt({"continuum", "range.toml"}), {"geometry.theta_deg", "91", "[0, 90)"});
}

TEST_F(Cli, InvalidTomlIsExitTwoNamingTheFile) {
  spit(tmp / "bad.toml", "[geometry\nH = 20\n");
  expect_bad_input(granrt({"continuum", "bad.toml"}), {"invalid TOML", "bad.toml"}, /*one_line=*/false);
}

TEST_F(Cli, InvalidTomlMessageIsOneLine) {
  // The brief asks for a one-line message for every bad input; toml11's excerpt makes it multi-line.
  spit(tmp / "bad.toml", "[geometry\nH = 20\n");
  expect_bad_input(granrt({"continuum", "bad.toml"}), {"invalid TOML", "bad.toml"}, /*one_line=*/true);
}

TEST_F(Cli, CaseFileProblems) {
  expect_bad_input(granrt({"continuum", "missing.toml"}), {"missing.toml", "does not exist"});
  fs::create_directory(tmp / "adir.toml");
  expect_bad_input(granrt({"continuum", "adir.toml"}), {"adir.toml", "directory"});
  spit(tmp / "empty.toml", "");
  expect_bad_input(granrt({"dem", "empty.toml"}), {"empty.toml", "empty"});
}

TEST_F(Cli, MapNeedsValidVary) {
  expect_bad_input(granrt({"map", "ok.toml"}), {"--vary"});
  expect_bad_input(granrt({"map", "ok.toml", "--vary", "initial.kind=0:1:3"}), {"initial.kind", "not numeric"});
  expect_bad_input(granrt({"map", "ok.toml", "--vary", "geometry.theta_deg=20:25:0"}), {"geometry.theta_deg", "N"});
  expect_bad_input(granrt({"map", "ok.toml", "--vary", "geometry.theta_deg=20:25:-3"}), {"geometry.theta_deg"});
  expect_bad_input(granrt({"map", "ok.toml", "--vary", "geometry.theta_deg=-5:25:3"}),
                   {"geometry.theta_deg", "-5", "allowed"});
  expect_bad_input(granrt({"map", "ok.toml", "--vary", "geometry.theta_deg=20:95:3"}), {"geometry.theta_deg", "95"});
  expect_bad_input(granrt({"map", "ok.toml", "--vary", "geometry.thetadeg=20:25:3"}), {"'geometry.theta_deg'"});
  expect_bad_input(granrt({"map", "ok.toml", "--vary", "geometry.theta_deg=20:25"}), {"KEY=START:STOP:N"});
  expect_bad_input(granrt({"map", "ok.toml", "--vary", "geometry.theta_deg=a:25:3"}), {"'a'"});
  expect_bad_input(granrt({"map", "ok.toml", "--vary", "geometry.theta_deg=20:25:3", "--vary",
                           "geometry.theta_deg=20:25:3"}),
                   {"twice"});
}

TEST_F(Cli, CalibrateNeedsOut) {
  fs::create_directory(tmp / "demrun");
  expect_bad_input(granrt({"calibrate", "demrun"}), {"--out"});
  expect_bad_input(granrt({"calibrate"}), {"calibrate"});
}

TEST_F(Cli, CompareNeedsTwoRuns) {
  fs::create_directory(tmp / "one");
  expect_bad_input(granrt({"compare", "one"}), {"missing argument"});
}

TEST_F(Cli, AnalyzeRejectsNonRunDirectory) {
  fs::create_directory(tmp / "notarun");
  expect_bad_input(granrt({"analyze", "notarun"}), {"notarun", "case.resolved.toml"});
  expect_bad_input(granrt({"analyze", "nowhere"}), {"nowhere"});
  spit(tmp / "afile", "x");
  expect_bad_input(granrt({"analyze", "afile"}), {"afile"});
}

TEST_F(Cli, AnalyzeRejectsDamagedTimeseriesAsBadInput) {
  // A damaged timeseries.csv is bad input for analyze (load_run: InputError naming the file), not a failed run.
  const std::string d = tmp / "run";
  testsupport::write_synthetic_run(d);
  std::string csv = slurp(d + "/timeseries.csv");
  const size_t second_row = csv.find('\n', csv.find('\n') + 1) + 1;
  csv.replace(second_row, csv.find(',', second_row) - second_row, "nan");
  spit(d + "/timeseries.csv", csv);
  expect_bad_input(granrt({"analyze", "run"}), {"timeseries.csv"});
}

TEST_F(Cli, CompareRefusesNonEmptyOutWithoutForce) {
  testsupport::write_synthetic_run(tmp / "runA", "caseA");
  testsupport::write_synthetic_run(tmp / "runB", "caseB");
  fs::create_directory(tmp / "out");
  spit(tmp / "out/keep.txt", "do not touch\n");
  expect_bad_input(granrt({"compare", "runA", "runB", "--out", "out"}), {"out", "--force"});
  EXPECT_EQ(slurp(tmp / "out/keep.txt"), "do not touch\n");
  EXPECT_EQ(entries(tmp / "out"), std::vector<std::string>{"keep.txt"});
}

// ---- docs ------------------------------------------------------------------------------------

TEST_F(Cli, KeysMarkdownMatchesDocs) {
  const std::string doc = std::string(GRANRT_SOURCE_DIR) + "/docs/case-format.md";
  if (!fs::exists(doc)) GTEST_SKIP() << doc << " does not exist yet";
  const Result r = granrt({"keys", "--markdown"});
  ASSERT_EQ(r.status, 0) << r.err;
  const std::string text = slurp(doc);
  const std::string begin = "<!-- BEGIN KEYS -->", end = "<!-- END KEYS -->";
  const size_t b = text.find(begin), e = text.find(end);
  ASSERT_NE(b, std::string::npos) << "no " << begin << " marker in " << doc;
  ASSERT_NE(e, std::string::npos) << "no " << end << " marker in " << doc;
  ASSERT_LT(b, e);
  auto trim = [](std::string s) {
    const auto f = s.find_first_not_of(" \n\r\t");
    if (f == std::string::npos) return std::string();
    return s.substr(f, s.find_last_not_of(" \n\r\t") - f + 1);
  };
  EXPECT_EQ(trim(text.substr(b + begin.size(), e - b - begin.size())), trim(r.out))
      << "docs/case-format.md is out of date: run scripts/update-case-docs.sh";
}

TEST_F(Cli, KeysListsEveryKey) {
  const Result r = granrt({"keys"});
  ASSERT_EQ(r.status, 0) << r.err;
  for (const char* k : {"geometry.theta_deg", "initial.interface_height", "continuum.model.segregation", "dem.k_n",
                        "diagnostics.onset_threshold", "run.t_end"})
    EXPECT_TRUE(contains(r.out, std::string(k) + " (")) << k;
}

// ---- analyze and compare on synthetic runs ------------------------------------------------------

TEST_F(Cli, AnalyzeRewritesSummary) {
  const std::string d = tmp / "run";
  testsupport::write_synthetic_run(d, "analyzed_case");
  spit(d + "/summary.json", "{\"stale\": true}\n");
  const std::string csv_before = slurp(d + "/timeseries.csv");
  const Result r = granrt({"analyze", "run"});
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_TRUE(contains(r.out, "summary.json rewritten")) << r.out;
  const MiniJson s = MiniJson::parse(slurp(d + "/summary.json"));
  ASSERT_TRUE(s.has("analyzed"));
  EXPECT_TRUE(s.at("analyzed").b);
  EXPECT_FALSE(s.has("stale"));
  EXPECT_EQ(s.at("solver").str, "continuum");
  EXPECT_EQ(s.at("case").str, "analyzed_case");
  EXPECT_TRUE(s.at("unstable").b);
  EXPECT_NEAR(s.at("onset_time_s").num, SyntheticRun::kOnset, 1e-8);
  EXPECT_NEAR(s.at("si.max").num, SyntheticRun::kSiMax, 1e-9);
  EXPECT_NEAR(s.at("si.final").num, SyntheticRun::kSiFinal, 1e-9);
  EXPECT_NEAR(s.at("wavelength_over_H").num, SyntheticRun::kWavelengthOnset, 1e-9);
  EXPECT_NEAR(s.at("final_wavelength_over_H").num, SyntheticRun::kWavelengthFinal, 1e-9);
  EXPECT_NEAR(s.at("mean_downslope_speed_m_s").num, SyntheticRun::kVFinal, 1e-9);
  EXPECT_NEAR(s.at("max_transverse_speed_over_mean_downslope").num, SyntheticRun::kRatioFinal, 1e-9);
  EXPECT_NEAR(s.at("wall_time_s").num, SyntheticRun::kWall, 1e-12);
  // The bands from the onset (t = 22/3 s: four bands, the mode-4 rows) to the end (two bands, the
  // mode-2 rows from t = 8 s): the two bands between the surviving ones die, none merge.
  EXPECT_EQ(s.at("bands.counted_from").str, "rows");
  EXPECT_EQ(s.at("bands.final_count").num, 2);
  EXPECT_EQ(s.at("bands.merge_count").num, 0);
  EXPECT_EQ(s.at("bands.deaths").num, 2);
  EXPECT_EQ(s.at("bands.births").num, 0);
  // The tracks behind them: two lines per tracked time once the mode-2 rows set in.
  const std::string bands = slurp(d + "/bands.csv");
  EXPECT_EQ(bands.rfind("t_s,id,centre_m,width_m,amplitude,merged\n", 0), 0u) << bands;
  EXPECT_TRUE(contains(bands, "\n10,")) << bands;  // the last output, t = 10 s
  EXPECT_EQ(slurp(d + "/timeseries.csv"), csv_before);
  EXPECT_TRUE(testsupport::temp_files(d).empty());
  EXPECT_TRUE(contains(r.err, "figures skipped")) << r.err;  // GRANRT_PLOT_SCRIPT points nowhere
}

TEST_F(Cli, CompareWritesTable) {
  testsupport::write_synthetic_run(tmp / "runA", "same");
  testsupport::write_synthetic_run(tmp / "runB", "same");
  const Result r = granrt({"compare", "runA", "runB", "--out", "cmp"});
  ASSERT_EQ(r.status, 0) << r.err;
  const std::string csv = slurp(tmp / "cmp/compare.csv");
  std::vector<std::string> lines;
  {
    std::istringstream is(csv);
    std::string l;
    while (std::getline(is, l)) lines.push_back(l);
  }
  ASSERT_EQ(lines.size(), 3u) << csv;
  EXPECT_EQ(lines[0].rfind("run,solver,case,complete,t_last_s,t_end_s,si_initial,si_max,si_t_max_s,si_final,unstable,onset_time_s", 0), 0u);
  EXPECT_EQ(lines[1].rfind("runA,continuum,same,true,10,", 0), 0u) << lines[1];
  EXPECT_EQ(lines[2].rfind("runB,continuum,same,true,10,", 0), 0u) << lines[2];
  EXPECT_TRUE(contains(lines[1], ",true,")) << lines[1];  // unstable
  // same number of fields in every line
  auto fields = [](const std::string& l) { return std::count(l.begin(), l.end(), ',') + 1; };
  EXPECT_EQ(fields(lines[1]), fields(lines[0]));
  EXPECT_EQ(fields(lines[2]), fields(lines[0]));
  const MiniJson j = MiniJson::parse(slurp(tmp / "cmp/compare.json"));
  ASSERT_EQ(j.at("runs").arr.size(), 2u);
  EXPECT_NEAR(j.at("runs").arr[0].at("onset_time_s").num, SyntheticRun::kOnset, 1e-8);
  EXPECT_FALSE(contains(r.err, "not the same physical case")) << r.err;
  // --force lets it write into the now non-empty directory
  const Result again = granrt({"compare", "runA", "runB", "--out", "cmp", "--force"});
  EXPECT_EQ(again.status, 0) << again.err;
}

TEST_F(Cli, CompareRefusesDifferentCasesUnlessAllowed) {
  testsupport::write_synthetic_run(tmp / "runA", "a");
  testsupport::write_synthetic_run(tmp / "runB", "b", {"geometry.theta_deg=25"});
  const Result r = granrt({"compare", "runA", "runB", "--out", "cmp"});
  expect_bad_input(r, {"not the same physical case", "geometry.theta_deg", "--allow-different"});
  EXPECT_FALSE(fs::exists(tmp / "cmp/compare.csv"));
  const Result ok = granrt({"compare", "runA", "runB", "--allow-different", "--out", "cmp2"});
  ASSERT_EQ(ok.status, 0) << ok.err;
  EXPECT_TRUE(contains(ok.err, "not the same physical case")) << ok.err;
  EXPECT_TRUE(contains(ok.err, "geometry.theta_deg")) << ok.err;
  // Solver settings, run length and seed do not make another physical case.
  testsupport::write_synthetic_run(tmp / "runC", "c", {"continuum.nx=64", "initial.seed=7", "dem.contact_time=3e-4"});
  const Result same = granrt({"compare", "runA", "runC", "--out", "cmp3"});
  ASSERT_EQ(same.status, 0) << same.err;
  EXPECT_FALSE(contains(same.err, "not the same physical case")) << same.err;
}

// Run B is run A with its clock stretched by 1.5: every time scales by 1.5, every value is
// unchanged. The table must say exactly that.
TEST_F(Cli, CompareReportsKnownDifferencesExactly) {
  testsupport::write_synthetic_run(tmp / "runA", "same");
  testsupport::write_synthetic_run(tmp / "runB", "same", {"run.t_end=15"}, 1.5);
  const Result r = granrt({"compare", "runA", "runB", "--out", "cmp"});
  ASSERT_EQ(r.status, 0) << r.err;
  const MiniJson j = MiniJson::parse(slurp(tmp / "cmp/compare.json"));
  EXPECT_EQ(j.at("reference").str, "runA");
  std::map<std::string, const MiniJson*> d;
  for (const auto& e : j.at("differences").arr) d[e.at("quantity").str] = &e;
  ASSERT_TRUE(d.count("onset_time_s"));
  EXPECT_NEAR(d["onset_time_s"]->at("reference_value").num, SyntheticRun::kOnset, 1e-8);
  EXPECT_NEAR(d["onset_time_s"]->at("value").num, 1.5 * SyntheticRun::kOnset, 1e-8);
  EXPECT_NEAR(d["onset_time_s"]->at("difference").num, 0.5 * SyntheticRun::kOnset, 1e-8);
  EXPECT_NEAR(d["onset_time_s"]->at("relative_difference").num, 0.5, 1e-9);
  EXPECT_NEAR(d["si.t_max_s"]->at("difference").num, 0.5 * SyntheticRun::kSiTMax, 1e-9);
  for (const char* k : {"si.max", "si.final", "wavelength_over_H", "final_wavelength_over_H", "mean_downslope_speed_m_s",
                        "max_transverse_speed_over_mean_downslope"}) {
    ASSERT_TRUE(d.count(k)) << k;
    EXPECT_NEAR(d[k]->at("difference").num, 0.0, 1e-9) << k;
    EXPECT_NEAR(d[k]->at("relative_difference").num, 0.0, 1e-9) << k;
  }
  const std::string md = slurp(tmp / "cmp/compare.md");
  EXPECT_TRUE(contains(md, "| onset time (s) | 7.333 | 11 | 3.667 | 50 % |")) << md;
  EXPECT_TRUE(contains(r.out, "onset time (s)")) << r.out;
  for (const char* f : {"compare.csv", "compare.md", "compare.json", "runs.txt", "modes.csv"})
    EXPECT_TRUE(fs::exists(tmp / (std::string("cmp/") + f))) << f;
  // Lateral modes: the synthetic c_bar ends in mode 2 at amplitude 0.3 in both runs (a time
  // stretch changes neither the mode nor its amplitude), which jumps past the onset threshold,
  // so neither run has an exponential-growth window.
  ASSERT_EQ(j.at("mode_growth").arr.size(), 2u);
  for (const auto& e : j.at("mode_growth").arr) {
    EXPECT_EQ(e.at("dominant_mode").num, 2);
    EXPECT_NEAR(e.at("amplitude_last").num, 0.3, 1e-9);
    EXPECT_EQ(e.at("growth_rate_per_s").kind, MiniJson::Null);
    // The seed: c_bar is uniform at t = 0 (A = 0 until 4 s), so every mode starts at zero.
    EXPECT_NEAR(e.at("amplitude_first").num, 0.0, 1e-12);
    EXPECT_NEAR(e.at("seed_mean_amplitude_first").num, 0.0, 1e-12);
  }
  EXPECT_TRUE(contains(md, "## Lateral modes of c_bar(x, t)")) << md;
  EXPECT_TRUE(contains(md, "seed: mean A_m at the first output")) << md;
  // Windowed growth of the reference's dominant mode (m = 2) in 5 s windows centred every 2.5 s
  // within the reference's 10 s: at 2.5, 5 and 7.5 s, for both runs (the values are tested in
  // test_mode_growth.cpp).
  ASSERT_EQ(j.at("windowed_growth").arr.size(), 2u);
  for (const auto& e : j.at("windowed_growth").arr) {
    EXPECT_EQ(e.at("m").num, 2);
    const auto& w = e.at("windows").arr;
    ASSERT_EQ(w.size(), 3u);
    for (size_t k = 0; k < 3; ++k) EXPECT_NEAR(w[k].at("t_centre_s").num, 2.5 * (k + 1), 1e-12);
  }
  EXPECT_TRUE(fs::exists(tmp / "cmp/growth_rates.csv"));
  const std::string modes = slurp(tmp / "cmp/modes.csv");
  EXPECT_EQ(modes.rfind("run,m,lambda_over_H,t_s,amplitude\n", 0), 0u);
}

// Run A carries four contra-rotating rolls of strength 6e-4 m^2/s under grain-like noise of
// 0.01 m/s per cell and snapshot, run B the same noise without rolls. The 5 s windows at the
// matched times (onset 7.33 s, SI peak 5 s, end 10 s) hold 20-21 snapshots: the noise of psi is
// ~7e-5 m^2/s at mid-depth, so A shows its four rolls at strength A, B none.
TEST_F(Cli, CompareReportsWindowedRollsOfKnownFlows) {
  const double A = 6e-4, sigma = 0.01;
  const testsupport::SyntheticFlow rolls{A, 2, sigma, 1}, noise{0.0, 2, sigma, 2};
  testsupport::write_synthetic_run(tmp / "runA", "same", {}, 1.0, &rolls);
  testsupport::write_synthetic_run(tmp / "runB", "same", {}, 1.0, &noise);
  const Result r = granrt({"compare", "runA", "runB", "--out", "cmp"});
  ASSERT_EQ(r.status, 0) << r.err;
  const MiniJson j = MiniJson::parse(slurp(tmp / "cmp/compare.json"));
  const auto& conv = j.at("convection").arr;
  ASSERT_EQ(conv.size(), 2u);
  EXPECT_EQ(conv[0].at("run").str, "runA");
  EXPECT_NEAR(conv[0].at("window_width_s").num, 5.0, 1e-12);
  EXPECT_NEAR(conv[0].at("noise_factor").num, 5.0, 1e-12);
  ASSERT_EQ(conv[0].at("at").arr.size(), 3u);
  const std::vector<std::string> labels = {"onset", "SI peak", "end"};
  const std::vector<double> times = {SyntheticRun::kOnset, SyntheticRun::kSiTMax, 10.0};
  const std::vector<int> in_window = {20, 21, 21};  // outputs 0.25 s apart in [t - 2.5, t + 2.5], the end's [5, 10]
  for (size_t t = 0; t < 3; ++t) {
    const MiniJson& a = conv[0].at("at").arr[t];
    const MiniJson& b = conv[1].at("at").arr[t];
    EXPECT_EQ(a.at("label").str, labels[t]);
    EXPECT_NEAR(a.at("t_s").num, times[t], 1e-8);
    const MiniJson& ra = a.at("rolls");
    EXPECT_EQ(ra.at("snapshots").num, in_window[t]) << labels[t];
    ASSERT_EQ(ra.at("count").num, 4) << labels[t];
    EXPECT_TRUE(ra.at("alternating").b);
    const double noise_at = ra.at("max_strength_noise_m2_s").num;
    EXPECT_GT(noise_at, 2e-5);
    EXPECT_LT(noise_at, 1.5e-4);
    EXPECT_NEAR(ra.at("max_strength_m2_s").num, A, 4 * noise_at + 0.05 * A) << labels[t];
    for (const auto& roll : ra.at("rolls").arr) {
      EXPECT_NEAR(std::fabs(roll.at("strength_m2_s").num), A, 5 * roll.at("noise_m2_s").num + 0.05 * A);
      EXPECT_NEAR(roll.at("z_centre_m").num, 0.06, 0.015);  // mid-depth of H = 0.12 m
    }
    const MiniJson& rb = b.at("rolls");
    EXPECT_EQ(rb.at("count").num, 0) << labels[t];
    EXPECT_GT(rb.at("candidates").num, 0);  // noise has regions, none above 5 noise levels
    EXPECT_LT(std::fabs(rb.at("strongest_candidate_m2_s").num), 5 * rb.at("strongest_candidate_noise_m2_s").num);
  }
  // The window mean's transverse flow: of pure noise, the noise of the mean itself (its rms over
  // cells is sqrt(2) sigma / sqrt(n), as is the standard error); of the rolls, far above it.
  std::map<std::string, const MiniJson*> rows;
  for (const auto& e : j.at("differences").arr) rows[e.at("quantity").str] = &e;
  for (const char* when : {"onset", "si_peak", "end"}) {
    const std::string k = std::string("convection.") + when + ".";
    ASSERT_TRUE(rows.count(k + "flow_rms_m_s") && rows.count(k + "flow_standard_error_m_s")) << k;
    const double rms_noise = rows[k + "flow_rms_m_s"]->at("value").num;
    const double se_noise = rows[k + "flow_standard_error_m_s"]->at("value").num;
    EXPECT_NEAR(rms_noise / se_noise, 1.0, 0.1) << when;
    EXPECT_NEAR(se_noise, std::sqrt(2.0 / 21.0) * sigma, 0.2 * std::sqrt(2.0 / 21.0) * sigma) << when;
    EXPECT_GT(rows[k + "flow_rms_m_s"]->at("reference_value").num, 3 * rows[k + "flow_standard_error_m_s"]->at("reference_value").num) << when;
  }
  // Bands of the (noise-free) synthetic c_bar at the end: its two large-rich bands.
  EXPECT_EQ(conv[0].at("at").arr[2].at("bands").at("count").num, 2);
  // The quantity table: rows with the difference to the reference.
  std::map<std::string, const MiniJson*> d;
  for (const auto& e : j.at("differences").arr) d[e.at("quantity").str] = &e;
  ASSERT_TRUE(d.count("convection.end.count"));
  EXPECT_EQ(d["convection.end.count"]->at("reference_value").num, 4);
  EXPECT_EQ(d["convection.end.count"]->at("value").num, 0);
  EXPECT_EQ(d["convection.end.count"]->at("difference").num, -4);
  EXPECT_TRUE(d["convection.end.alternating"]->at("reference_value").b);
  EXPECT_FALSE(d["convection.end.alternating"]->at("value").b);
  EXPECT_NEAR(d["convection.end.max_strength_m2_s"]->at("value").num, 0.0, 1e-30);
  const std::string md = slurp(tmp / "cmp/compare.md");
  EXPECT_TRUE(contains(md, "| rolls above 5× noise, end (t = 10 s, window 5 s) | 4 | 0 | -4 | -100 % |")) << md;
  EXPECT_TRUE(contains(md, "| rolls alternate, end (t = 10 s, window 5 s) | yes | no | — | — |")) << md;
  EXPECT_TRUE(contains(md, "| flow snapshots in the window, end (t = 10 s, window 5 s) | 21 (5–10 s) |")) << md;
  // rolls.csv: windows every 2.5 s along each run, run A above its noise in every one.
  const std::string csv = slurp(tmp / "cmp/rolls.csv");
  EXPECT_EQ(csv.rfind("run,t_s,snapshots,roll_count,max_strength_m2_s,", 0), 0u) << csv;
  EXPECT_TRUE(contains(csv, "\nrunA,5,21,4,")) << csv;
  EXPECT_TRUE(contains(csv, "\nrunB,5,21,0,")) << csv;
  // A longer window halves the noise of a run four times as long; here: --window 10 averages
  // all 41 snapshots and the noise falls by sqrt(41/21).
  const Result wide = granrt({"compare", "runA", "runB", "--window", "10", "--out", "cmp10"});
  ASSERT_EQ(wide.status, 0) << wide.err;
  const MiniJson j10 = MiniJson::parse(slurp(tmp / "cmp10/compare.json"));
  const MiniJson& end10 = j10.at("convection").arr[0].at("at").arr[2].at("rolls");
  EXPECT_EQ(end10.at("snapshots").num, 41);
  EXPECT_NEAR(end10.at("max_strength_noise_m2_s").num,
              conv[0].at("at").arr[2].at("rolls").at("max_strength_noise_m2_s").num * std::sqrt(21.0 / 41.0),
              0.15 * end10.at("max_strength_noise_m2_s").num);
  expect_bad_input(granrt({"compare", "runA", "runB", "--window", "0", "--out", "cmpx"}), {"--window", "> 0"});
}

// The free surface over the bands: run A's surface dips over its large-rich bands
// (h = H - s (c_bar - 1/2)), run B's bulges (slope -s). From t = 8 s c_bar = 0.5 + 0.3 cos(4 pi x / W)
// on 32 cells, 8 cell centres per half period, where the mean of |cos| is 1 / (8 sin(pi / 16)):
// the band dip of A is -2 s 0.3 / (8 sin(pi / 16)), B's its opposite; the 2 s window at the end
// holds the 9 snapshots 8-10 s, identical, so the standard error is 0.
TEST_F(Cli, CompareReportsTheSurfaceOverBands) {
  const double s = 0.004;
  testsupport::SyntheticFlow a{0.0, 2, 0.0, 1, s}, b{0.0, 2, 0.0, 2, -s};
  testsupport::write_synthetic_run(tmp / "runA", "same", {}, 1.0, &a);
  testsupport::write_synthetic_run(tmp / "runB", "same", {}, 1.0, &b);
  const Result r = granrt({"compare", "runA", "runB", "--window", "2", "--out", "cmp"});
  ASSERT_EQ(r.status, 0) << r.err;
  const MiniJson j = MiniJson::parse(slurp(tmp / "cmp/compare.json"));
  const double dip = -2 * s * 0.3 / (8 * std::sin(std::numbers::pi / 16));
  const MiniJson& end_a = j.at("convection").arr[0].at("at").arr[2].at("surface");
  const MiniJson& end_b = j.at("convection").arr[1].at("at").arr[2].at("surface");
  EXPECT_EQ(end_a.at("snapshots").num, 9);
  EXPECT_NEAR(end_a.at("band_dip_m").num, dip, 1e-12);
  EXPECT_NEAR(end_a.at("band_dip_standard_error_m").num, 0.0, 1e-15);
  EXPECT_NEAR(end_a.at("correlation_with_c_bar").num, -1.0, 1e-12);
  EXPECT_NEAR(end_b.at("band_dip_m").num, -dip, 1e-12);
  EXPECT_NEAR(end_b.at("correlation_with_c_bar").num, 1.0, 1e-12);
  std::map<std::string, const MiniJson*> d;
  for (const auto& e : j.at("differences").arr) d[e.at("quantity").str] = &e;
  ASSERT_TRUE(d.count("convection.end.surface_band_dip_m"));
  EXPECT_NEAR(d["convection.end.surface_band_dip_m"]->at("difference").num, -2 * dip, 1e-12);
  EXPECT_NEAR(d["convection.end.surface_band_dip_m"]->at("relative_difference").num, 2.0, 1e-9);  // -2 dip / abs(dip)
  const std::string csv = slurp(tmp / "cmp/rolls.csv");
  EXPECT_TRUE(contains(csv, "surface_band_dip_m,surface_band_dip_standard_error_m,surface_correlation,"
                            "convective_flux_m2_s,convective_flux_standard_error_m2_s\n")) << csv;
  // Runs without a surface (no phi, no /surface_height) report none.
  testsupport::SyntheticFlow none{0.0, 2, 0.0, 3};
  testsupport::write_synthetic_run(tmp / "runC", "same", {}, 1.0, &none);
  const Result rc = granrt({"compare", "runA", "runC", "--out", "cmpc"});
  ASSERT_EQ(rc.status, 0) << rc.err;
  const MiniJson jc = MiniJson::parse(slurp(tmp / "cmpc/compare.json"));
  EXPECT_EQ(jc.at("convection").arr[1].at("at").arr[2].at("surface").at("snapshots").num, 0);
  EXPECT_TRUE(jc.at("convection").arr[1].at("at").arr[2].at("surface").at("band_dip_m").is_null());
}

TEST_F(Cli, CompareMarksAnUnfinishedRun) {
  testsupport::write_synthetic_run(tmp / "runA", "same");
  testsupport::write_synthetic_run(tmp / "runB", "same", {"run.t_end=20"});  // outputs end at 10 s
  const Result r = granrt({"compare", "runA", "runB", "--out", "cmp"});
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_TRUE(contains(r.err, "runB is unfinished")) << r.err;
  const MiniJson j = MiniJson::parse(slurp(tmp / "cmp/compare.json"));
  EXPECT_TRUE(j.at("runs").arr[0].at("complete").b);
  EXPECT_FALSE(j.at("runs").arr[1].at("complete").b);
  EXPECT_NEAR(j.at("runs").arr[1].at("t_last_s").num, 10.0, 1e-12);
  EXPECT_TRUE(contains(slurp(tmp / "cmp/compare.md"), "incomplete"));
  EXPECT_TRUE(contains(slurp(tmp / "cmp/compare.csv"), "runB,continuum,same,false,10,"));
}

// Run B stops at 5 s of its 10 s: run A is compared over 0-5 s too, so that its "final" values
// and its onset mean the same times as B's (A's onset, at 22/3 s, is past the common span).
TEST_F(Cli, CompareTakesEveryRunOverTheCommonSpanOfAnUnfinishedRun) {
  testsupport::write_synthetic_run(tmp / "runA", "same");
  testsupport::write_synthetic_run(tmp / "runB", "same", {"run.t_end=10"}, 0.5);  // outputs end at 5 s
  const Result r = granrt({"compare", "runA", "runB", "--out", "cmp"});
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_TRUE(contains(r.err, "runB is unfinished")) << r.err;
  EXPECT_TRUE(contains(r.err, "runA is compared up to t = 5 s")) << r.err;
  const MiniJson j = MiniJson::parse(slurp(tmp / "cmp/compare.json"));
  const MiniJson& a = j.at("runs").arr[0];
  EXPECT_TRUE(a.at("complete").b);
  EXPECT_NEAR(a.at("t_last_s").num, 10.0, 1e-12);
  EXPECT_NEAR(a.at("compared_up_to_s").num, 5.0, 1e-12);
  EXPECT_NEAR(a.at("t_end_s").num, 5.0, 1e-12);
  EXPECT_TRUE(a.at("onset_time_s").is_null());
  EXPECT_NEAR(a.at("si.max").num, SyntheticRun::kSiMax, 1e-9);  // SI(t) peaks at 5 s
  // B's clock runs twice as fast: its onset at 11/3 s is inside the span.
  EXPECT_NEAR(j.at("runs").arr[1].at("onset_time_s").num, 0.5 * SyntheticRun::kOnset, 1e-8);
  EXPECT_TRUE(contains(slurp(tmp / "cmp/compare.md"), "common time span 0–5 s"));
  // Both complete: no span is imposed (CompareReportsKnownDifferencesExactly compares 10 s with 15 s).
  testsupport::write_synthetic_run(tmp / "runC", "same", {}, 1.5);
  const Result full = granrt({"compare", "runA", "runC", "--out", "cmp2"});
  ASSERT_EQ(full.status, 0) << full.err;
  EXPECT_FALSE(contains(full.err, "compared up to")) << full.err;
}

TEST_F(Cli, CompareRefusesADamagedRunDirectory) {
  testsupport::write_synthetic_run(tmp / "runA", "same");
  testsupport::write_synthetic_run(tmp / "runB", "same");
  fs::remove(tmp / "runB/timeseries.csv");
  expect_bad_input(granrt({"compare", "runA", "runB", "--out", "cmp"}), {"runB", "timeseries.csv"});
  expect_bad_input(granrt({"compare", "runA", "nowhere", "--out", "cmp"}), {"nowhere", "does not exist"});
  expect_bad_input(granrt({"compare", "runA", "runA", "--time", "days", "--out", "cmp"}), {"--time", "t | strain"});
}

TEST_F(Cli, CalibrateFitAndBaseOptionsAreChecked) {
  expect_bad_input(granrt({"calibrate", "runA", "--out", "x.toml", "--base", "default"}), {"--base needs --fit"});
  expect_bad_input(granrt({"calibrate", "runA", "--out", "x.toml", "--fit", "segregation,viscosity", "--base", "default"}),
                   {"--fit", "viscosity", "rheology, packing, diffusion, segregation"});
  expect_bad_input(granrt({"calibrate", "runA", "--out", "x.toml", "--fit", "segregation", "--base", "nowhere.toml"}),
                   {"nowhere.toml"});
  expect_bad_input(granrt({"calibrate", "--suite", "s.toml", "--out", "x.toml", "--fit", "segregation"}), {"--suite"});
  expect_bad_input(granrt({"calibrate", "runA", "--out", "x.toml", "--law", "gray/d_bar"}),
                   {"--law", "gray/d_bar", "fan/d_small", "asymmetric/d_bar/pressure/inertial"});
  expect_bad_input(granrt({"calibrate", "runA", "--out", "x.toml", "--fit", "diffusion", "--base", "default", "--law", "fan/d_bar"}),
                   {"--law needs segregation"});
  expect_bad_input(granrt({"calibrate", "runA", "--out", "x.toml", "--until", "0"}), {"--until", "> 0"});
  expect_bad_input(granrt({"calibrate", "runA", "--out", "x.toml", "--until", "soon"}), {"--until"});
  expect_bad_input(granrt({"calibrate", "--suite", "s.toml", "--out", "x.toml", "--until", "10"}), {"--until", "--suite"});
  EXPECT_FALSE(fs::exists(tmp / "x.toml"));
}

// --wall (the basal wall term of the layer segregation fit) is refused in the same combinations
// as --column-si: the per-cell drift and the suite carry no layer heights; its "/wall" labels are
// known to --law.
TEST_F(Cli, CalibrateWallNeedsTheLayerSegregationFit) {
  expect_bad_input(granrt({"calibrate", "runA", "--out", "x.toml", "--cells", "--wall"}), {"--wall", "--cells"});
  expect_bad_input(granrt({"calibrate", "--suite", "s.toml", "--out", "x.toml", "--wall"}), {"--wall"});
  expect_bad_input(granrt({"calibrate", "runA", "--out", "x.toml", "--fit", "diffusion", "--base", "default", "--wall"}),
                   {"--wall", "segregation among --fit"});
  for (const std::vector<std::string>& extra : {std::vector<std::string>{"--wall"},
                                                std::vector<std::string>{"--wall", "--column-si"},
                                                std::vector<std::string>{"--law", "fan/d_small/wall"},
                                                std::vector<std::string>{"--law", "asymmetric/d_small/pressure/inertial/column_si/wall"}}) {
    std::vector<std::string> args = {"calibrate", "runA", "--out", "x.toml"};
    args.insert(args.end(), extra.begin(), extra.end());
    const Result r = granrt(args);
    expect_bad_input(r, {"runA", "does not exist"});
    EXPECT_FALSE(contains(r.err, "--law")) << r.err;
  }
  const Result help = granrt({"calibrate", "--help"});
  EXPECT_TRUE(contains(help.out, "--wall")) << help.out;
  EXPECT_TRUE(contains(help.out, "segregation.C_wall")) << help.out;
  EXPECT_FALSE(fs::exists(tmp / "x.toml"));
}

// --column-si (the column term of the layer segregation fit): the per-cell drift carries no column
// SI and the suite and a --fit list without segregation fit no layer law, so each combination is
// refused before any run is read (exit 2, one line naming --column-si); its "/column_si" labels are
// known to --law, in the order the candidates name them.
TEST_F(Cli, CalibrateColumnSiNeedsTheLayerSegregationFit) {
  expect_bad_input(granrt({"calibrate", "runA", "--out", "x.toml", "--cells", "--column-si"}), {"--column-si", "--cells"});
  expect_bad_input(granrt({"calibrate", "--suite", "s.toml", "--out", "x.toml", "--column-si"}), {"--column-si"});
  expect_bad_input(granrt({"calibrate", "runA", "--out", "x.toml", "--fit", "diffusion", "--base", "default", "--column-si"}),
                   {"--column-si", "segregation among --fit"});
  // Accepted options: the refusal is then the missing run directory, not the option or the label.
  for (const std::vector<std::string>& extra : {std::vector<std::string>{"--column-si"},
                                                std::vector<std::string>{"--column-si", "--collective"},
                                                std::vector<std::string>{"--fit", "segregation", "--base", "default", "--column-si"},
                                                std::vector<std::string>{"--law", "fan/d_small/column_si"},
                                                std::vector<std::string>{"--law", "duan/d_bar/column_si/collective"}}) {
    std::vector<std::string> args = {"calibrate", "runA", "--out", "x.toml"};
    args.insert(args.end(), extra.begin(), extra.end());
    const Result r = granrt(args);
    expect_bad_input(r, {"runA", "does not exist"});
    EXPECT_FALSE(contains(r.err, "--column-si")) << r.err;
    EXPECT_FALSE(contains(r.err, "--law")) << r.err;
  }
  expect_bad_input(granrt({"calibrate", "runA", "--out", "x.toml", "--law", "fan/d_small/collective/column_si"}),
                   {"--law", "fan/d_small/collective/column_si", "fan/d_small/column_si/collective"});
  const Result help = granrt({"calibrate", "--help"});
  EXPECT_EQ(help.status, 0) << help.err;
  EXPECT_TRUE(contains(help.out, "--column-si")) << help.out;
  EXPECT_TRUE(contains(help.out, "segregation.C_SI")) << help.out;
  EXPECT_FALSE(fs::exists(tmp / "x.toml"));
}
