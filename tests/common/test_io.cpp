// Crash-safe files, HDF5, run directories, time series, JSON and the run-directory
// contract written by RunOutput and read back by load_run.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/resource.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <limits>
#include <string>
#include <vector>

#include "granrt/atomic_file.hpp"
#include "granrt/checkpoint.hpp"
#include "granrt/case.hpp"
#include "granrt/errors.hpp"
#include "granrt/h5_file.hpp"
#include "granrt/json.hpp"
#include "granrt/run_directory.hpp"
#include "granrt/run_output.hpp"
#include "granrt/run_record.hpp"
#include "granrt/timeseries.hpp"
#include "test_support.hpp"

namespace fs = std::filesystem;
using granrt::H5File;
using granrt::InputError;
using granrt::RunError;
using testsupport::entries;
using testsupport::MiniJson;
using testsupport::slurp;
using testsupport::spit;
using testsupport::SyntheticRun;
using testsupport::TempDir;
using testsupport::temp_files;

namespace {
bool contains(const std::string& hay, const std::string& needle) { return hay.find(needle) != std::string::npos; }

// Minimal XML well-formedness check: balanced, properly nested tags.
// Returns "" if fine, else a description of the first problem.
std::string xml_problem(const std::string& x) {
  std::vector<std::string> stack;
  size_t p = 0;
  while ((p = x.find('<', p)) != std::string::npos) {
    const size_t e = x.find('>', p);
    if (e == std::string::npos) return "unterminated tag at " + std::to_string(p);
    const std::string tag = x.substr(p + 1, e - p - 1);
    p = e + 1;
    if (tag.empty()) return "empty tag";
    if (tag[0] == '?' || tag[0] == '!') continue;
    if (tag[0] == '/') {
      const std::string name = tag.substr(1);
      if (stack.empty() || stack.back() != name) return "unexpected </" + name + ">";
      stack.pop_back();
      continue;
    }
    if (tag.back() == '/') continue;
    stack.push_back(tag.substr(0, tag.find_first_of(" \t\n")));
  }
  if (!stack.empty()) return "unclosed <" + stack.back() + ">";
  return "";
}

size_t count(const std::string& hay, const std::string& needle) {
  size_t n = 0;
  for (size_t p = hay.find(needle); p != std::string::npos; p = hay.find(needle, p + 1)) ++n;
  return n;
}
}  // namespace

// ---- atomic files -------------------------------------------------------------------

TEST(AtomicFile, CreatesAndReplacesWithoutLeftovers) {
  TempDir tmp;
  const std::string f = tmp / "out.txt";
  granrt::write_file_atomic(f, "first\n");
  EXPECT_EQ(slurp(f), "first\n");
  granrt::write_file_atomic(f, std::string(100000, 'x'));
  EXPECT_EQ(slurp(f), std::string(100000, 'x'));
  granrt::write_file_atomic(f, "");
  EXPECT_EQ(slurp(f), "");
  EXPECT_EQ(entries(tmp.path()), std::vector<std::string>{"out.txt"});
  // temp names are hidden siblings, unique per call
  const std::string t1 = granrt::temp_path_for(f), t2 = granrt::temp_path_for(f);
  EXPECT_NE(t1, t2);
  EXPECT_EQ(fs::path(t1).parent_path(), fs::path(f).parent_path());
  EXPECT_EQ(fs::path(t1).filename().string().rfind(".out.txt.tmp-", 0), 0u) << t1;
}

TEST(AtomicFile, NonexistentDirectoryThrowsRunError) {
  TempDir tmp;
  const std::string f = tmp / "no/such/dir/out.txt";
  EXPECT_THROW(granrt::write_file_atomic(f, "x"), RunError);
  EXPECT_FALSE(fs::exists(f));
  EXPECT_TRUE(entries(tmp.path()).empty());
}

TEST(AtomicFile, NonWritableDirectoryLeavesExistingFileUntouched) {
  if (::geteuid() == 0) GTEST_SKIP() << "running as root: directory permissions do not stop writes";
  TempDir tmp;
  const std::string d = tmp / "ro";
  fs::create_directory(d);
  spit(d + "/keep.txt", "precious\n");
  fs::permissions(d, fs::perms::owner_read | fs::perms::owner_exec);
  EXPECT_THROW(granrt::write_file_atomic(d + "/keep.txt", "new"), RunError);
  fs::permissions(d, fs::perms::owner_all);
  EXPECT_EQ(slurp(d + "/keep.txt"), "precious\n");
  EXPECT_EQ(entries(d), std::vector<std::string>{"keep.txt"});
}

TEST(AtomicFile, WriteFailureMidwayLeavesExistingFileUntouched) {
  // Simulate a full disk (works as root too): cap the file size so write() fails with EFBIG.
  TempDir tmp;
  const std::string f = tmp / "keep.txt";
  spit(f, "precious\n");
  struct rlimit old {};
  ASSERT_EQ(::getrlimit(RLIMIT_FSIZE, &old), 0);
  auto old_handler = ::signal(SIGXFSZ, SIG_IGN);
  struct rlimit lim = old;
  lim.rlim_cur = 4096;
  ASSERT_EQ(::setrlimit(RLIMIT_FSIZE, &lim), 0);
  bool threw = false;
  try {
    granrt::write_file_atomic(f, std::string(1 << 16, 'y'));
  } catch (const RunError& e) {
    threw = true;
    EXPECT_TRUE(contains(e.what(), f)) << e.what();
  }
  ::setrlimit(RLIMIT_FSIZE, &old);
  ::signal(SIGXFSZ, old_handler);
  EXPECT_TRUE(threw);
  EXPECT_EQ(slurp(f), "precious\n");
  EXPECT_EQ(entries(tmp.path()), std::vector<std::string>{"keep.txt"});
}

TEST(AtomicFile, RenameFailureRemovesTheTemporary) {
  // The final name is a non-empty directory: rename fails, nothing changes.
  TempDir tmp;
  const std::string d = tmp / "target";
  fs::create_directory(d);
  spit(d + "/inside.txt", "x");
  EXPECT_THROW(granrt::write_file_atomic(d, "content"), RunError);
  EXPECT_TRUE(fs::is_directory(d));
  EXPECT_EQ(slurp(d + "/inside.txt"), "x");
  EXPECT_EQ(entries(tmp.path()), std::vector<std::string>{"target"});
}

TEST(AtomicFile, ReadFileErrorsAreInputErrors) {
  TempDir tmp;
  EXPECT_THROW(granrt::read_file(tmp / "missing"), InputError);
  EXPECT_THROW(granrt::read_file(tmp.path()), InputError);
  spit(tmp / "a.txt", std::string("bin\0ary", 7));
  EXPECT_EQ(granrt::read_file(tmp / "a.txt"), std::string("bin\0ary", 7));
}

// ---- HDF5 -----------------------------------------------------------------------------

TEST(H5, RoundTripOfDatasetsAndAttributes) {
  TempDir tmp;
  const std::string f = tmp / "t.h5";
  const std::vector<double> d = {0.1, -2.5, 1e-300, 3.0, std::nextafter(1.0, 2.0), 6.0};
  const std::vector<int32_t> n = {1, -2, 2147483647, -2147483647 - 1};
  {
    H5File h(f);
    h.write("/a/b/data", d, {2, 3});
    h.write("/ints", n, {4});
    h.write("/empty", std::vector<double>{}, {0});
    h.write_attribute("/", "name", std::string("granrt \"test\" with\nnewline"));
    h.write_attribute("/", "pi", 3.141592653589793);
    h.write_attribute("/grid", "W", 0.48);  // group created on demand
    h.write_attribute("/a/b/data", "unit", std::string("m"));
    EXPECT_THROW(h.write("/bad", d, {4, 2}), std::logic_error);  // dims do not match
    EXPECT_FALSE(fs::exists(f));  // not under the final name before close()
    h.close();
  }
  ASSERT_TRUE(fs::exists(f));
  EXPECT_TRUE(temp_files(tmp.path()).empty());
  H5File r(f, H5File::Mode::Read);
  std::vector<size_t> dims;
  EXPECT_EQ(r.read("/a/b/data", &dims), d);
  EXPECT_EQ(dims, (std::vector<size_t>{2, 3}));
  EXPECT_EQ(r.read_int("/ints", &dims), n);
  EXPECT_EQ(dims, (std::vector<size_t>{4}));
  EXPECT_TRUE(r.read("/empty").empty());
  EXPECT_EQ(r.read_string_attribute("/", "name"), "granrt \"test\" with\nnewline");
  EXPECT_EQ(r.read_double_attribute("/", "pi"), 3.141592653589793);
  EXPECT_EQ(r.read_double_attribute("/grid", "W"), 0.48);
  EXPECT_EQ(r.read_string_attribute("/a/b/data", "unit"), "m");
  EXPECT_TRUE(r.exists("/a/b/data"));
  EXPECT_TRUE(r.exists("/a"));
  EXPECT_FALSE(r.exists("/a/c/data"));
  EXPECT_FALSE(r.exists("/nope/deeper"));
  EXPECT_THROW(r.read("/nope"), InputError);
  EXPECT_THROW(r.read_double_attribute("/", "missing"), InputError);
  EXPECT_THROW(r.read_string_attribute("/", "missing"), InputError);
}

// A block of columns of a cell field (rows x nx, x fastest) read back as a hyperslab, from a 2D
// (rows, nx) dataset and from the one-dimensional layout of a checkpoint's state: the values of
// exactly those columns, row by row; a block that does not fit the dataset is refused.
TEST(H5, ColumnBlocksOfAFieldReadBackAsHyperslabs) {
  TempDir tmp;
  const std::string f = tmp / "cols.h5";
  const int rows = 3, nx = 5;
  std::vector<double> whole(static_cast<size_t>(rows * nx));
  for (int k = 0; k < rows; ++k)
    for (int i = 0; i < nx; ++i) whole[static_cast<size_t>(i + nx * k)] = 10.0 * k + i;
  {
    H5File h(f);
    const auto all = granrt::ColumnBlock::whole(rows, nx);
    h.write_columns("/field", whole, all, {static_cast<size_t>(rows), static_cast<size_t>(nx)});
    h.write_columns("/state/c", whole, all, {whole.size()});
    EXPECT_THROW(h.write_columns("/bad", whole, all, {4, 4}), std::logic_error);
    h.close();
  }
  H5File r(f, H5File::Mode::Read);
  EXPECT_EQ(r.read("/field"), whole);  // the whole block is the plain dataset
  EXPECT_EQ(r.dims("/state/c"), (std::vector<size_t>{whole.size()}));
  const granrt::ColumnBlock slab{rows, nx, 2, 2};  // columns 2 and 3
  const std::vector<double> expected = {2, 3, 12, 13, 22, 23};
  EXPECT_EQ(r.read_columns("/field", slab), expected);
  EXPECT_EQ(r.read_columns("/state/c", slab), expected);
  EXPECT_TRUE(r.read_columns("/field", granrt::ColumnBlock{rows, nx, 5, 0}).empty());
  EXPECT_THROW(r.read_columns("/field", granrt::ColumnBlock{rows, 4, 0, 2}), InputError);  // another grid
}

TEST(H5, DestroyedWithoutCloseLeavesNothing) {
  TempDir tmp;
  const std::string f = tmp / "half.h5";
  {
    H5File h(f);
    h.write("/x", std::vector<double>(1000, 1.0), {1000});
  }
  EXPECT_FALSE(fs::exists(f));
  EXPECT_TRUE(entries(tmp.path()).empty());
  // An existing file under the final name survives an abandoned rewrite.
  {
    H5File h(f);
    h.write("/x", std::vector<double>{1, 2}, {2});
    h.close();
  }
  {
    H5File h(f);
    h.write("/y", std::vector<double>{3}, {1});
  }
  H5File r(f, H5File::Mode::Read);
  EXPECT_EQ(r.read("/x"), (std::vector<double>{1, 2}));
  EXPECT_FALSE(r.exists("/y"));
  EXPECT_EQ(entries(tmp.path()), std::vector<std::string>{"half.h5"});
}

TEST(H5, FullReadCheckCountsDatasets) {
  TempDir tmp;
  const std::string f = tmp / "c.h5";
  {
    H5File h(f);
    h.write("/a", std::vector<double>{1, 2, 3}, {3});
    h.write("/g/b", std::vector<int32_t>{1}, {1});
    h.write("/g/h/c", std::vector<double>(12, 0.5), {3, 4});
    h.write_attribute("/", "not_a_dataset", 1.0);
    h.close();
  }
  EXPECT_EQ(granrt::h5_full_read_check(f), 3u);
  spit(tmp / "junk.h5", "this is not HDF5");
  EXPECT_THROW(granrt::h5_full_read_check(tmp / "junk.h5"), RunError);
  EXPECT_THROW(H5File(tmp / "junk.h5", H5File::Mode::Read), InputError);
  EXPECT_THROW(H5File(tmp / "missing.h5", H5File::Mode::Read), InputError);
}

TEST(H5, CreateInMissingDirectoryIsRunError) {
  TempDir tmp;
  EXPECT_THROW(H5File(tmp / "no/dir/x.h5"), RunError);
}

// ---- run directory -------------------------------------------------------------------

TEST(RunDirectory, CreatesNewAndAcceptsEmptyExisting) {
  TempDir tmp;
  const std::string d = tmp / "runs/new/run";
  {
    granrt::RunDirectory rd(d, false);
    EXPECT_TRUE(fs::is_directory(d));
    EXPECT_TRUE(fs::is_directory(rd.figures_dir()));
    EXPECT_EQ(rd.file("summary.json"), d + "/summary.json");
    rd.write_text("note.txt", "hello");
    rd.log("line one");
    rd.log("line two");
  }
  EXPECT_EQ(slurp(d + "/note.txt"), "hello");
  EXPECT_EQ(slurp(d + "/log.txt"), "line one\nline two\n");
  EXPECT_TRUE(temp_files(d).empty());
  fs::create_directory(tmp / "empty");
  EXPECT_NO_THROW(granrt::RunDirectory(tmp / "empty", false));
}

// The ranks of a distributed run other than rank 0 (launch.hpp) hold a RunDirectory that writes
// nothing: no directory, no log, no fields, series, summary or checkpoint, even for a path that
// rank 0 would refuse (it is rank 0's to check).
TEST(RunDirectory, ANonWritingRankWritesNothing) {
  TempDir tmp;
  const std::string d = tmp / "run";
  granrt::RunDirectory rd(d, false, /*writes=*/false);
  EXPECT_FALSE(rd.writes());
  rd.write_text("note.txt", "hello");
  rd.log("line");
  const granrt::Case c = granrt::parse_case_text("title = \"rank1\"\n", "x");
  granrt::diag::Grid g{4, 2, 1.0, 1.0};
  granrt::RunOutput out(rd, c, g, "continuum");
  granrt::diag::Field f(g, 0.5);
  out.write_fields(0.0, {{"c", &f}});
  granrt::TimeSeries ts({"t", "si"});
  ts.add_row({0.0, 0.1});
  out.update(ts, granrt::diag::SpaceTime(g.W));
  out.finish(granrt::Json::object(), false);
  granrt::Checkpointer ck(rd, c, "continuum");
  ck.write(1.0, 10, [](granrt::H5File& h) { h.write("/x", std::vector<double>{1.0}, {1}); });
  EXPECT_FALSE(fs::exists(d));
  fs::create_directory(d);
  spit(d + "/summary.json", "{}\n");
  EXPECT_NO_THROW(granrt::RunDirectory(d, false, false));  // a non-empty directory: rank 0 refuses it, not this rank
}

TEST(RunDirectory, RefusesNonEmptyWithoutForce) {
  TempDir tmp;
  const std::string d = tmp / "run";
  fs::create_directory(d);
  spit(d + "/summary.json", "{\"old\": true}\n");
  try {
    granrt::RunDirectory rd(d, false);
    FAIL() << "non-empty directory accepted without --force";
  } catch (const InputError& e) {
    EXPECT_TRUE(contains(e.what(), d)) << e.what();
    EXPECT_TRUE(contains(e.what(), "--force")) << e.what();
  }
  EXPECT_EQ(slurp(d + "/summary.json"), "{\"old\": true}\n");
  EXPECT_EQ(entries(d), std::vector<std::string>{"summary.json"});  // nothing added
  // with force: accepted, existing files kept until rewritten, log appended
  {
    granrt::RunDirectory rd(d, true);
    rd.log("first");
  }
  {
    granrt::RunDirectory rd(d, true);
    rd.log("second");
  }
  EXPECT_EQ(slurp(d + "/summary.json"), "{\"old\": true}\n");
  EXPECT_EQ(slurp(d + "/log.txt"), "first\nsecond\n");
}

TEST(RunDirectory, RefusesAFile) {
  TempDir tmp;
  spit(tmp / "afile", "data");
  EXPECT_THROW(granrt::RunDirectory(tmp / "afile", false), InputError);
  EXPECT_THROW(granrt::RunDirectory(tmp / "afile", true), InputError);
  EXPECT_EQ(slurp(tmp / "afile"), "data");
  // a path below a file cannot be created
  EXPECT_THROW(granrt::RunDirectory(tmp / "afile/sub", false), InputError);
}

TEST(RunDirectory, DefaultPathAndResolvedCase) {
  granrt::Case c = granrt::parse_case_text("title = \"my_case\"\n[geometry]\ntheta_deg = 24\n", "x");
  EXPECT_EQ(granrt::RunDirectory::default_path(c, "dem"), "runs/my_case-dem");
  TempDir tmp;
  granrt::RunDirectory rd(tmp / "r", false);
  rd.write_case(c);
  const granrt::Case back = granrt::load_case(tmp / "r/case.resolved.toml");
  EXPECT_EQ(back.values(), c.values());
}

// ---- time series ---------------------------------------------------------------------------

TEST(TimeSeries, CsvRoundTripIsExact) {
  granrt::TimeSeries ts({"t", "si", "x"});
  const double awkward[] = {0.1,
                            1.0 / 3.0,
                            -2.5e300,
                            4.9406564584124654e-324,
                            std::numeric_limits<double>::max(),
                            -0.0,
                            3.141592653589793,
                            std::nextafter(1.0, 0.0),
                            123456789.123456789};
  for (size_t j = 0; j + 2 < std::size(awkward); ++j) ts.add_row({awkward[j], awkward[j + 1], awkward[j + 2]});
  const std::string csv = ts.csv();
  EXPECT_EQ(csv.substr(0, csv.find('\n')), "t,si,x");
  const auto back = granrt::TimeSeries::from_csv(csv);
  EXPECT_EQ(back.columns(), ts.columns());
  ASSERT_EQ(back.rows(), ts.rows());
  for (size_t r = 0; r < ts.rows(); ++r)
    for (size_t c = 0; c < 3; ++c) EXPECT_EQ(back.row(r)[c], ts.row(r)[c]) << r << "," << c;
  EXPECT_EQ(back.column("si"), ts.column("si"));
  EXPECT_TRUE(back.has("x"));
  EXPECT_FALSE(back.has("y"));
  EXPECT_THROW(back.column("y"), std::out_of_range);
  // header only
  const auto empty = granrt::TimeSeries::from_csv("t,si\n");
  EXPECT_EQ(empty.rows(), 0u);
  EXPECT_EQ(empty.columns().size(), 2u);
}

TEST(TimeSeries, RejectsNonFiniteAndMalformedRows) {
  granrt::TimeSeries ts({"t", "si"});
  try {
    ts.add_row({1.5, std::nan("")});
    FAIL() << "NaN accepted";
  } catch (const RunError& e) {
    EXPECT_TRUE(contains(e.what(), "si")) << e.what();
  }
  EXPECT_THROW(ts.add_row({std::numeric_limits<double>::infinity(), 0.0}), RunError);
  EXPECT_EQ(ts.rows(), 0u);
  EXPECT_THROW(ts.add_row({1.0}), std::logic_error);
  EXPECT_THROW(granrt::TimeSeries::from_csv(""), InputError);
  EXPECT_THROW(granrt::TimeSeries::from_csv("t,si\n1,2\n3\n"), InputError);
  EXPECT_THROW(granrt::TimeSeries::from_csv("t,si\n1,abc\n"), InputError);
}

TEST(TimeSeries, FromCsvRejectsDamagedNumbersAsInputError) {
  // load_run() promises an InputError naming a damaged file; from_csv is where numbers are read.
  for (const char* text : {"t,si\n1,2abc\n", "t,si\n1,nan\n", "t,si\n1,inf\n", "t,si\n1,\n"}) {
    try {
      const auto ts = granrt::TimeSeries::from_csv(text);
      ADD_FAILURE() << "accepted damaged csv: " << text << " (read si = " << ts.row(0)[1] << ")";
    } catch (const InputError& e) {
      EXPECT_TRUE(contains(e.what(), "timeseries.csv")) << e.what();
    } catch (const std::exception& e) {
      ADD_FAILURE() << "damaged csv " << text << " gave a non-InputError: " << e.what();
    }
  }
}

// ---- JSON ------------------------------------------------------------------------------------

TEST(Json, OutputKeepsOrderNullsAndEscapes) {
  granrt::Json j = granrt::Json::object();
  j["solver"] = "dem";
  j["si"]["initial"] = 0.25;
  j["si"]["max"] = 1;
  j["si"]["t_max_s"] = 12.5;
  j["unstable"] = true;
  j["onset_time_s"] = std::optional<double>();  // not measured: null
  j["wavelength_over_H"] = std::optional<double>(1.7);
  j["a"]["b"]["c"] = std::string("deep \"quoted\"\n\ttext\\");
  j["count"] = 3LL;
  j["tiny"] = 1.25e-7;
  granrt::Json arr = granrt::Json::array();
  arr.push_back(1);
  arr.push_back("two");
  granrt::Json inner = granrt::Json::object();
  inner["k"] = false;
  arr.push_back(inner);
  j["list"] = arr;
  j["empty"] = granrt::Json::object();
  const std::string text = granrt::json_text(j);
  ASSERT_EQ(text.back(), '\n');
  const MiniJson m = MiniJson::parse(text);
  EXPECT_EQ(m.at("solver").str, "dem");
  EXPECT_EQ(m.at("si.initial").num, 0.25);
  EXPECT_EQ(m.at("si.max").num, 1);
  EXPECT_EQ(m.at("si.t_max_s").num, 12.5);
  EXPECT_TRUE(m.at("unstable").b);
  EXPECT_TRUE(m.at("onset_time_s").is_null());
  EXPECT_EQ(m.at("wavelength_over_H").num, 1.7);
  EXPECT_EQ(m.at("a").at("b").at("c").str, "deep \"quoted\"\n\ttext\\");
  EXPECT_EQ(m.at("count").num, 3);
  EXPECT_NEAR(m.at("tiny").num, 1.25e-7, 1e-20);
  ASSERT_EQ(m.at("list").arr.size(), 3u);
  EXPECT_EQ(m.at("list").arr[1].str, "two");
  EXPECT_FALSE(m.at("list").arr[2].at("k").b);
  EXPECT_EQ(m.at("empty").kind, MiniJson::Object);
  // members in insertion order, as the writers give them
  ASSERT_EQ(m.at("si").obj.size(), 3u);
  EXPECT_EQ(m.at("si").obj[0].first, "initial");
  EXPECT_EQ(m.at("si").obj[2].first, "t_max_s");
  EXPECT_EQ(m.obj[0].first, "solver");
  EXPECT_NO_THROW(granrt::check_finite(j));
  // Dotted reads, as compare and analyze read the summaries: booleans as 0/1, null and absent alike.
  EXPECT_EQ(granrt::json_number(j, "si.t_max_s"), 12.5);
  EXPECT_EQ(granrt::json_number(j, "count"), 3.0);
  EXPECT_EQ(granrt::json_number(j, "unstable"), 1.0);
  EXPECT_FALSE(granrt::json_number(j, "onset_time_s"));
  EXPECT_FALSE(granrt::json_number(j, "si.nothing"));
  EXPECT_FALSE(granrt::json_number(j, "solver"));
  EXPECT_FALSE(granrt::json_number(j, "solver.deeper"));
}

TEST(Json, CheckFiniteNamesThePath) {
  granrt::Json j = granrt::Json::object();
  j["ok"] = 1.0;
  j["si"]["final"] = std::nan("");
  try {
    granrt::check_finite(j);
    FAIL() << "NaN not detected";
  } catch (const std::logic_error& e) {
    EXPECT_TRUE(contains(e.what(), "si.final")) << e.what();
  }
  granrt::Json k = granrt::Json::object();
  granrt::Json a = granrt::Json::array();
  a.push_back(1.0);
  a.push_back(std::numeric_limits<double>::infinity());
  k["vals"] = a;
  try {
    granrt::check_finite(k);
    FAIL() << "Inf not detected";
  } catch (const std::logic_error& e) {
    EXPECT_TRUE(contains(e.what(), "vals[1]")) << e.what();
  }
}

// ---- RunOutput + load_run --------------------------------------------------------------------

TEST(RunOutput, WritesTheRunDirectoryContract) {
  TempDir tmp;
  const std::string d = tmp / "run";
  const granrt::Case c = testsupport::write_synthetic_run(d);
  const auto g = SyntheticRun::grid(c);
  const auto series = SyntheticRun::series();
  const auto st = SyntheticRun::spacetime(g);

  for (const char* f : {"case.resolved.toml", "timeseries.csv", "data.h5", "data.xdmf", "summary.json", "log.txt",
                        "fields/000000.h5", "fields/000001.h5", "fields/000002.h5"})
    EXPECT_TRUE(fs::is_regular_file(d + "/" + f)) << f;
  EXPECT_TRUE(fs::is_directory(d + "/figures"));
  EXPECT_TRUE(temp_files(d).empty());

  // timeseries.csv: header of column names, one row per output
  const std::string csv = slurp(d + "/timeseries.csv");
  EXPECT_EQ(csv.substr(0, csv.find('\n')), "t,si,lateral_rms,vrms,max_transverse_speed,mean_downslope_speed,wall_s");
  EXPECT_EQ(count(csv, "\n"), static_cast<size_t>(SyntheticRun::kRows + 1));

  // data.h5
  {
    H5File h(d + "/data.h5", H5File::Mode::Read);
    for (const auto& col : series.columns()) EXPECT_EQ(h.read("/timeseries/" + col), series.column(col)) << col;
    std::vector<size_t> dims;
    EXPECT_EQ(h.read("/spacetime/c_bar", &dims), st.flat());
    EXPECT_EQ(dims, (std::vector<size_t>{static_cast<size_t>(SyntheticRun::kRows), static_cast<size_t>(g.nx)}));
    EXPECT_EQ(h.read("/spacetime/t"), st.times());
    const auto x = h.read("/grid/x", &dims);
    ASSERT_EQ(x.size(), static_cast<size_t>(g.nx));
    for (int i = 0; i < g.nx; ++i) EXPECT_DOUBLE_EQ(x[i], g.x(i));
    EXPECT_EQ(h.read("/grid/z").size(), static_cast<size_t>(g.nz));
    EXPECT_EQ(h.read("/snapshots/t"), (std::vector<double>{0.0, 5.0, 10.0}));
    EXPECT_EQ(h.read_string_attribute("/", "solver"), "continuum");
    EXPECT_EQ(h.read_string_attribute("/", "case_name"), "synthetic");
    EXPECT_EQ(h.read_string_attribute("/", "resolved_toml"), c.to_toml());
    EXPECT_EQ(h.read_string_attribute("/", "case_hash"), c.hash({"run.", "title", "description"}));
    EXPECT_EQ(h.read_double_attribute("/grid", "W"), g.W);
    EXPECT_EQ(h.read_double_attribute("/grid", "H"), g.H);
  }
  EXPECT_GE(granrt::h5_full_read_check(d + "/data.h5"), 13u);

  // a field snapshot
  {
    H5File h(d + "/fields/000002.h5", H5File::Mode::Read);
    std::vector<size_t> dims;
    const auto cf = h.read("/c", &dims);
    EXPECT_EQ(dims, (std::vector<size_t>{static_cast<size_t>(g.nz), static_cast<size_t>(g.nx)}));
    EXPECT_EQ(cf[g.index(3, g.nz - 1)], 1.0);
    EXPECT_EQ(cf[g.index(3, 0)], 0.0);
    EXPECT_NEAR(h.read("/u")[g.index(g.nx / 4, 0)], 0.02 * std::sin(2 * std::numbers::pi * g.x(g.nx / 4) / g.W), 1e-15);
    EXPECT_EQ(h.read_double_attribute("/", "time"), 10.0);
  }

  // data.xdmf: well-formed, a temporal collection referencing every snapshot dataset
  const std::string x = slurp(d + "/data.xdmf");
  EXPECT_EQ(xml_problem(x), "") << x.substr(0, 2000);
  EXPECT_TRUE(contains(x, "<Xdmf"));
  EXPECT_TRUE(contains(x, "CollectionType=\"Temporal\""));
  EXPECT_EQ(count(x, "<Time Value="), 3u);
  for (const char* ref : {"fields/000000.h5:/c", "fields/000001.h5:/u", "fields/000002.h5:/w"})
    EXPECT_TRUE(contains(x, ref)) << ref;
  EXPECT_TRUE(contains(x, "Dimensions=\"" + std::to_string(g.nz) + " " + std::to_string(g.nx) + "\""));
  // every referenced HDF5 file exists relative to data.xdmf
  for (size_t p = x.find("Format=\"HDF\">"); p != std::string::npos; p = x.find("Format=\"HDF\">", p + 1)) {
    const size_t b = p + 13, colon = x.find(':', b);
    EXPECT_TRUE(fs::exists(d + "/" + x.substr(b, colon - b))) << x.substr(b, colon - b);
  }

  // summary.json
  const MiniJson s = MiniJson::parse(slurp(d + "/summary.json"));
  EXPECT_EQ(s.at("solver").str, "continuum");
  EXPECT_EQ(s.at("case").str, "synthetic");
  EXPECT_TRUE(s.at("unstable").b);
  EXPECT_NEAR(s.at("onset_time_s").num, SyntheticRun::kOnset, 1e-8);
  EXPECT_NEAR(s.at("wavelength_over_H").num, SyntheticRun::kWavelengthOnset, 1e-9);
  EXPECT_NEAR(s.at("final_wavelength_over_H").num, SyntheticRun::kWavelengthFinal, 1e-9);
  EXPECT_NEAR(s.at("wall_time_s").num, SyntheticRun::kWall, 1e-12);
  for (const char* k : {"granrt_version", "t_end_s", "si.initial", "si.max", "si.t_max_s", "si.final",
                        "max_transverse_speed_over_mean_downslope", "mean_downslope_speed_m_s"})
    EXPECT_TRUE(s.has_path(k)) << k;
}

TEST(RunOutput, LoadRunReadsItBack) {
  TempDir tmp;
  const std::string d = tmp / "run";
  const granrt::Case c = testsupport::write_synthetic_run(d, "readback", {"geometry.theta_deg=24.5", "initial.seed=7"});
  const auto g = SyntheticRun::grid(c);
  const auto series = SyntheticRun::series();
  const auto st = SyntheticRun::spacetime(g);
  const granrt::RunRecord r = granrt::load_run(d);
  EXPECT_EQ(r.dir, d);
  EXPECT_EQ(r.solver, "continuum");
  EXPECT_EQ(r.the_case.name, "readback");
  EXPECT_EQ(r.the_case.values(), c.values());
  EXPECT_DOUBLE_EQ(r.the_case.real("geometry.theta_deg"), 24.5);
  EXPECT_EQ(r.the_case.hash(), c.hash());
  EXPECT_EQ(r.series.columns(), series.columns());
  ASSERT_EQ(r.series.rows(), series.rows());
  for (size_t j = 0; j < series.rows(); ++j) EXPECT_EQ(r.series.row(j), series.row(j)) << "row " << j;
  EXPECT_EQ(r.spacetime.times(), st.times());
  EXPECT_EQ(r.spacetime.rows(), st.rows());
  EXPECT_EQ(r.spacetime.W(), st.W());
  EXPECT_DOUBLE_EQ(r.wall_time_s, 0.5 * 10.0);
}

TEST(RunOutput, UpdateRewritesAndRefusesNonFinite) {
  TempDir tmp;
  granrt::Case c;
  c.resolve();
  c.name = "upd";
  granrt::RunDirectory rd(tmp / "run", false);
  rd.write_case(c);
  const auto g = SyntheticRun::grid(c, 8, 4);
  granrt::RunOutput out(rd, c, g, "dem");
  granrt::TimeSeries ts({"t", "si", "lateral_rms"});
  granrt::diag::SpaceTime st(g.W);
  for (int j = 0; j < 3; ++j) {
    ts.add_row({1.0 * j, 0.1 * j, 0.0});
    st.add(1.0 * j, std::vector<double>(8, 0.5));
    out.update(ts, st);
    H5File h(tmp / "run/data.h5", H5File::Mode::Read);
    EXPECT_EQ(h.read("/timeseries/t").size(), static_cast<size_t>(j + 1));
  }
  // A NaN field: RunError naming the field, and no snapshot file left behind.
  granrt::diag::Field bad(g, 0.5);
  bad(2, 1) = std::nan("");
  try {
    out.write_fields(3.0, {{"c", &bad}});
    FAIL() << "NaN field written";
  } catch (const RunError& e) {
    EXPECT_TRUE(contains(e.what(), "'c'")) << e.what();
  }
  EXPECT_TRUE(entries(tmp / "run/fields").empty());
  EXPECT_TRUE(temp_files(tmp / "run").empty());
  // A NaN summary: RunError, no summary.json.
  granrt::Json s = granrt::Json::object();
  s["si"]["final"] = std::nan("");
  EXPECT_THROW(out.finish(s, false), RunError);
  EXPECT_FALSE(fs::exists(tmp / "run/summary.json"));
  // Particles: snapshot file plus a particles collection in data.xdmf.
  granrt::ParticleSnapshot p;
  p.position = {0.1, 0.0, 0.01, 0.2, 0.0, 0.02};
  p.velocity = {0, 1, 0, 0, 1, 0};
  p.radius = {0.003, 0.006};
  p.species = {0, 1};
  out.write_particles(0.0, p);
  out.update(ts, st);
  EXPECT_TRUE(fs::exists(tmp / "run/particles/000000.h5"));
  const std::string x = slurp(tmp / "run/data.xdmf");
  EXPECT_EQ(xml_problem(x), "");
  EXPECT_TRUE(contains(x, "particles/000000.h5:/position"));
  H5File h(tmp / "run/particles/000000.h5", H5File::Mode::Read);
  EXPECT_EQ(h.read_int("/species"), (std::vector<int32_t>{0, 1}));
}

TEST(RunRecord, RejectsNonRunDirectories) {
  TempDir tmp;
  try {
    granrt::load_run(tmp.path());
    FAIL() << "empty directory loaded";
  } catch (const InputError& e) {
    EXPECT_TRUE(contains(e.what(), "case.resolved.toml")) << e.what();
  }
  EXPECT_THROW(granrt::load_run(tmp / "missing"), InputError);
  // damaged data.h5
  const std::string d = tmp / "run";
  testsupport::write_synthetic_run(d);
  spit(d + "/data.h5", "garbage");
  EXPECT_THROW(granrt::load_run(d), InputError);
}
