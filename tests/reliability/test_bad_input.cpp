// Bad input everywhere (docs/reliability.md, Bad input): a table of bad command lines, case files,
// calibration files, output directories and a simulated full disk, across every
// subcommand. Each must give exit 2 (bad input) or 1 (run-time I/O failure), a
// one-line "granrt: error: ..." / "granrt: run failed: ..." message naming the
// problem, no crash, and no partial output:
//   - exit 2: nothing at all is written (the whole scratch tree is unchanged);
//   - exit 1: every file under a final name is complete (HDF5 full read, CSV, JSON,
//     TOML, XDMF parse) and no temporary is left behind.
// `dem` inputs are only ones rejected at case validation (the engine lands separately).
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <functional>

#include "granrt/h5_file.hpp"
#include "reliability_support.hpp"

// The table rows are aggregates that leave trailing members at their defaults.
#pragma GCC diagnostic ignored "-Wmissing-field-initializers"

namespace fs = std::filesystem;
using reliability::contains;
using reliability::Result;
using reliability::RunSpec;
using testsupport::slurp;
using testsupport::spit;

namespace {

// A small, fast, valid case: the base every bad input starts from.
const char* kOkCase =
    "title = \"ok\"\n[geometry]\nH = 20\nW = 40\ntheta_deg = 23\n[run]\nt_end = 1\noutput_interval = 0.5\n"
    "[continuum]\nnx = 16\nnz = 8\n";

std::string default_calibration() { return slurp(std::string(GRANRT_SOURCE_DIR) + "/calibration/default.toml"); }

struct BadInput {
  std::string name;
  std::vector<std::string> args;               ///< relative to the scratch directory
  std::function<void(const std::string&)> setup;  ///< prepares files in the scratch directory
  int exit_code = 2;
  std::vector<std::string> needles;  ///< each must appear in the message; "a|b" = a or b
  std::optional<rlim_t> fsize_limit;  ///< simulated full disk
  bool unreadable = false;            ///< run without the privileges to read the chmod-000 file
  std::string out_dir;                ///< run directory to check after an exit 1
  std::function<void(const std::string&)> check;  ///< extra checks after the run
};

void file(const std::string& dir, const std::string& name, const std::string& text) { spit(dir + "/" + name, text); }

// The base case with `key = value` set in [section] (an existing `key = ...` line of that
// section is replaced; a missing section is appended).
std::string with(const std::string& section, const std::string& line) {
  std::string t = kOkCase;
  const std::string hdr = "[" + section + "]\n";
  const auto p = t.find(hdr);
  if (p == std::string::npos) return t + hdr + line + "\n";
  const std::string key = line.substr(0, line.find(' '));
  const auto end = t.find("\n[", p + hdr.size());
  const auto k = t.find("\n" + key + " = ", p + hdr.size() - 1);
  if (k != std::string::npos && (end == std::string::npos || k < end)) {
    const auto eol = t.find('\n', k + 1);
    return t.replace(k + 1, eol - k - 1, line);
  }
  return t.insert(p + hdr.size(), line + "\n");
}

// `text` without the table that starts at `header` (up to the next table header).
std::string without_table(std::string text, const std::string& header) {
  const auto b = text.find(header);
  if (b == std::string::npos) throw std::runtime_error("no " + header);
  const auto e = text.find("\n[", b + header.size());
  return text.erase(b, e == std::string::npos ? std::string::npos : e + 1 - b);
}

// default.toml with the first `from` after the table header `table` replaced by `to`.
std::string edit_calibration(const std::string& table, const std::string& from, const std::string& to) {
  std::string t = default_calibration();
  const auto h = t.find(table);
  const auto p = h == std::string::npos ? h : t.find(from, h);
  if (p == std::string::npos) throw std::runtime_error("calibration/default.toml has no " + table + " " + from);
  return t.replace(p, from.size(), to);
}

std::vector<BadInput> table() {
  std::vector<BadInput> t;
  auto add = [&](BadInput b) { t.push_back(std::move(b)); };
  auto ok = [](const std::string& d) { file(d, "ok.toml", kOkCase); };
  auto case_file = [](std::string text) {
    return [text](const std::string& d) { file(d, "c.toml", text); };
  };

  // ---- the case file itself -------------------------------------------------------------
  for (const std::string sub : {"continuum", "dem", "stability"})
    add({"missing case file (" + sub + ")", {sub, "missing.toml"}, nullptr, 2, {"missing.toml", "does not exist"}});
  add({"missing case file (map)", {"map", "missing.toml", "--vary", "geometry.theta_deg=22:24:2"}, nullptr, 2,
       {"missing.toml", "does not exist"}});
  add({"directory instead of case file", {"continuum", "adir.toml"},
       [](const std::string& d) { fs::create_directory(d + "/adir.toml"); }, 2, {"adir.toml", "directory"}});
  add({"directory instead of case file (stability)", {"stability", "adir.toml"},
       [](const std::string& d) { fs::create_directory(d + "/adir.toml"); }, 2, {"adir.toml", "directory"}});
  add({"unreadable case file (mode 000)", {"continuum", "locked.toml"},
       [](const std::string& d) {
         file(d, "locked.toml", kOkCase);
         fs::permissions(d + "/locked.toml", fs::perms::none);
       },
       2, {"locked.toml", "cannot be read"}, std::nullopt, /*unreadable=*/true});
  add({"empty case file", {"continuum", "c.toml"}, case_file(""), 2, {"c.toml", "empty"}});
  add({"blank case file (stability)", {"stability", "c.toml"}, case_file("  \n\n\t\n"), 2, {"c.toml", "empty"}});
  add({"/dev/null as case file", {"dem", "/dev/null"}, nullptr, 2, {"/dev/null"}});
  add({"symlink loop as case file", {"continuum", "loop.toml"},
       [](const std::string& d) {
         fs::create_symlink("loop2.toml", d + "/loop.toml");
         fs::create_symlink("loop.toml", d + "/loop2.toml");
       },
       2, {"loop.toml"}});
  add({"binary case file (NUL bytes)", {"map", "c.toml", "--vary", "geometry.theta_deg=22:24:2"},
       case_file(std::string("title = \"x\"\n\0\x01\x02\xff", 17)), 2, {"c.toml"}});
  add({"invalid TOML: unclosed table header", {"continuum", "c.toml"}, case_file("[geometry\nH = 20\n"), 2,
       {"invalid TOML", "c.toml"}});
  add({"invalid TOML: duplicate key", {"stability", "c.toml"}, case_file("[geometry]\nH = 20\nH = 30\n"), 2,
       {"invalid TOML", "c.toml"}});
  add({"invalid TOML: unterminated string", {"dem", "c.toml"}, case_file("title = \"open\n"), 2,
       {"invalid TOML", "c.toml"}});
  add({"invalid UTF-8 in a string", {"continuum", "c.toml"}, case_file("title = \"\xc3\x28\"\n"), 2, {"c.toml"}});

  // ---- wrong types ------------------------------------------------------------------------
  add({"wrong type: string for a real", {"continuum", "c.toml"}, case_file(with("geometry", "H = \"twenty\"")), 2,
       {"geometry.H"}});
  add({"wrong type: integer for a choice", {"dem", "c.toml"}, case_file(with("initial", "kind = 3")), 2,
       {"initial.kind"}});
  add({"wrong type: string for a boolean", {"continuum", "c.toml"},
       case_file(std::string(kOkCase) + "[continuum.model]\nsegregation = \"yes\"\n"), 2,
       {"continuum.model.segregation"}});
  add({"wrong type: array for a real", {"stability", "c.toml"}, case_file(with("material", "size_ratio = [2.0]")), 2,
       {"material.size_ratio"}});
  add({"wrong type: value where a section belongs", {"continuum", "c.toml"}, case_file("geometry = 5\n"), 2,
       {"geometry"}});
  add({"wrong type: fraction for an integer key", {"continuum", "c.toml"}, case_file(with("continuum", "nx = 32.5")),
       2, {"continuum.nx"}});
  add({"wrong type via --set: word for a real", {"stability", "ok.toml", "--set", "geometry.theta_deg=steep"}, ok, 2,
       {"geometry.theta_deg", "steep"}});

  // ---- NaN / inf / negative / zero ----------------------------------------------------------
  add({"nan in the case file", {"continuum", "c.toml"}, case_file(with("geometry", "H = nan")), 2,
       {"geometry.H", "finite"}});
  add({"inf in the case file", {"stability", "c.toml"}, case_file(with("run", "output_interval = inf")), 2,
       {"run.output_interval"}});
  add({"-inf via --set", {"dem", "ok.toml", "--set", "material.size_ratio=-inf"}, ok, 2, {"material.size_ratio"}});
  add({"nan via --set", {"continuum", "ok.toml", "--set", "material.restitution=nan"}, ok, 2,
       {"material.restitution"}});
  add({"negative end time", {"continuum", "ok.toml", "--set", "run.t_end=-1"}, ok, 2, {"run.t_end", "-1"}});
  add({"zero output interval", {"continuum", "ok.toml", "--set", "run.output_interval=0"}, ok, 2,
       {"run.output_interval"}});
  add({"zero grain diameter", {"stability", "ok.toml", "--set", "material.d_small=0"}, ok, 2, {"material.d_small"}});
  add({"negative grid size", {"continuum", "ok.toml", "--set", "continuum.nx=-4"}, ok, 2, {"continuum.nx"}});
  add({"unknown DEM cell", {"dem", "ok.toml", "--set", "dem.cell=couette"}, ok, 2, {"dem.cell", "couette"}});
  add({"negative shear-cell pressure", {"dem", "ok.toml", "--set", "dem.cell=shear", "--set", "dem.shear_pressure=-5"}, ok,
       2, {"dem.shear_pressure"}});
  add({"shear cell exported to LAMMPS", {"dem", "ok.toml", "--set", "dem.cell=shear", "--export-lammps", "deck"}, ok, 2,
       {"dem.cell", "shear"}});
  add({"zero restitution", {"dem", "ok.toml", "--set", "material.restitution=0"}, ok, 2,
       {"material.restitution", "(0, 1]"}});
  add({"fraction above one", {"continuum", "ok.toml", "--set", "initial.large_fraction=1.5"}, ok, 2,
       {"initial.large_fraction"}});
  add({"slope of 90 degrees", {"stability", "ok.toml", "--set", "geometry.theta_deg=90"}, ok, 2,
       {"geometry.theta_deg", "[0, 90)"}});
  add({"output interval longer than the run", {"continuum", "ok.toml", "--set", "run.output_interval=5"}, ok, 2,
       {"run.output_interval", "t_end"}});
  add({"lambda_min above lambda_max", {"stability", "ok.toml", "--set", "stability.lambda_min=20"}, ok, 2,
       {"stability.lambda_min"}});

  // ---- huge sizes ---------------------------------------------------------------------------
  add({"huge continuum grid (16384 x 16384)",
       {"continuum", "ok.toml", "--set", "continuum.nx=16384", "--set", "continuum.nz=16384", "--out", "big"}, ok, 2,
       {"continuum.nx", "16384", "GB"}});
  add({"grid size beyond the allowed range", {"continuum", "ok.toml", "--set", "continuum.nx=1000000"}, ok, 2,
       {"continuum.nx", "1000000"}});
  add({"integer overflow in the case file", {"continuum", "c.toml"},
       case_file(with("continuum", "nz = 99999999999999999999999")), 2, {"continuum.nz"}});
  add({"huge grid in a nonlinear map",
       {"map", "ok.toml", "--vary", "geometry.theta_deg=22:24:2", "--method", "nonlinear", "--set",
        "continuum.nx=16384", "--set", "continuum.nz=16384", "--out", "bigmap"},
       ok, 2, {"continuum.nx", "GB"}});
  add({"huge stability base column (stability.base_nz = 65536)",
       {"stability", "ok.toml", "--set", "stability.base_nz=65536", "--out", "st"}, ok, 2, {"stability.base_nz"}});
  add({"map with too many points", {"map", "ok.toml", "--vary", "geometry.theta_deg=20:25:100000", "--vary",
                                    "material.size_ratio=1.5:2.5:100000"},
       ok, 2, {"points"}});

  // ---- unknown keys ---------------------------------------------------------------------------
  add({"unknown key in the case file", {"continuum", "c.toml"}, case_file(with("geometry", "thetadeg = 24")), 2,
       {"'geometry.thetadeg'", "'geometry.theta_deg'"}});
  add({"unknown section", {"dem", "c.toml"}, case_file("[geometri]\nH = 20\n"), 2, {"geometri"}});
  add({"unknown nested key", {"continuum", "c.toml"},
       case_file(std::string(kOkCase) + "[continuum.model]\nsegregaton = true\n"), 2,
       {"continuum.model.segregaton", "continuum.model.segregation"}});
  add({"unknown key via --set", {"stability", "ok.toml", "--set", "stability.nchebb=32"}, ok, 2,
       {"'stability.nchebb'", "stability.n_cheb"}});
  add({"unknown --vary key", {"map", "ok.toml", "--vary", "geometry.Hh=10:20:2"}, ok, 2, {"geometry.Hh", "geometry.H"}});
  add({"--set without a value", {"continuum", "ok.toml", "--set", "geometry.theta_deg"}, ok, 2, {"KEY=VALUE"}});

  // ---- command line: unknown / conflicting options ----------------------------------------------
  add({"unknown subcommand", {"continum", "ok.toml"}, ok, 2, {"'continum'", "continuum"}});
  add({"unknown option", {"stability", "ok.toml", "--restart", "x.h5"}, ok, 2, {"'--restart'"}});
  add({"conflicting: dem --restart with --export-lammps",
       {"dem", "ok.toml", "--restart", "ck.h5", "--export-lammps", "deck"}, ok, 2, {"--restart", "--export-lammps"}});
  add({"conflicting: a key both varied and set",
       {"map", "ok.toml", "--vary", "geometry.theta_deg=22:24:2", "--set", "geometry.theta_deg=23"}, ok, 2,
       {"geometry.theta_deg", "--vary", "--set"}});
  add({"conflicting: calibrate --suite with run directories", {"calibrate", "--suite", "ok.toml", "somerun", "--out", "cal.toml"},
       ok, 2, {"--suite", "exclusive"}});
  add({"map --vary given twice", {"map", "ok.toml", "--vary", "geometry.H=10:20:2", "--vary", "geometry.H=10:20:2"},
       ok, 2, {"geometry.H", "twice"}});
  add({"map without --vary", {"map", "ok.toml"}, ok, 2, {"--vary"}});
  add({"map --method not allowed", {"map", "ok.toml", "--vary", "geometry.H=10:20:2", "--method", "spectral"}, ok, 2,
       {"spectral", "linear"}});
  add({"map --vary N = 0", {"map", "ok.toml", "--vary", "geometry.H=10:20:0"}, ok, 2, {"geometry.H", "N"}});
  add({"calibrate without --out", {"calibrate", "somerun"}, nullptr, 2, {"--out"}});
  add({"calibrate --plan without --suite", {"calibrate", "somerun", "--plan", "--out", "cal.toml"}, nullptr, 2,
       {"--plan", "--suite"}});
  add({"compare with one run", {"compare", "one"}, [](const std::string& d) { fs::create_directory(d + "/one"); }, 2,
       {"missing argument"}});
  add({"compare a missing run", {"compare", "nowhere", "alsonowhere"}, nullptr, 2, {"nowhere"}});
  add({"analyze a regular file", {"analyze", "afile"}, [](const std::string& d) { file(d, "afile", "x"); }, 2,
       {"afile"}});
  add({"analyze a directory that is not a run", {"analyze", "notarun"},
       [](const std::string& d) { fs::create_directory(d + "/notarun"); }, 2, {"notarun", "case.resolved.toml"}});
  add({"analyze a run with a truncated timeseries.csv", {"analyze", "run"},
       [](const std::string& d) {
         testsupport::write_synthetic_run(d + "/run");
         std::string csv = slurp(d + "/run/timeseries.csv");
         spit(d + "/run/timeseries.csv", csv.substr(0, csv.size() / 2 + 3));
       },
       2, {"timeseries.csv"}});
  add({"keys with an argument", {"keys", "extra"}, nullptr, 2, {"unexpected argument"}});

  // ---- output directory ---------------------------------------------------------------------------
  add({"--out under a regular file", {"continuum", "ok.toml", "--out", "afile/run"},
       [ok](const std::string& d) {
         ok(d);
         file(d, "afile", "not a directory\n");
       },
       2, {"afile/run"}});
  add({"--out is a regular file", {"stability", "ok.toml", "--out", "afile"},
       [ok](const std::string& d) {
         ok(d);
         file(d, "afile", "not a directory\n");
       },
       2, {"afile", "not a directory"}});
  add({"--out in a non-writable place (/proc)", {"continuum", "ok.toml", "--out", "/proc/granrt-reliability-run"}, ok,
       2, {"/proc/granrt-reliability-run"}});
  add({"--out non-empty without --force (continuum)", {"continuum", "ok.toml", "--out", "full"},
       [ok](const std::string& d) {
         ok(d);
         fs::create_directory(d + "/full");
         file(d, "full/keep.txt", "do not touch\n");
       },
       2, {"full", "--force"}});
  add({"--out non-empty without --force (map)", {"map", "ok.toml", "--vary", "geometry.H=10:20:2", "--out", "full"},
       [ok](const std::string& d) {
         ok(d);
         fs::create_directory(d + "/full");
         file(d, "full/keep.txt", "do not touch\n");
       },
       2, {"full", "--force"}});
  add({"--out non-empty without --force (compare)", {"compare", "a", "b", "--out", "full"},
       [](const std::string& d) {
         testsupport::write_synthetic_run(d + "/a");
         testsupport::write_synthetic_run(d + "/b");
         fs::create_directory(d + "/full");
         file(d, "full/keep.txt", "do not touch\n");
       },
       2, {"full", "--force"}});

  // ---- restart -----------------------------------------------------------------------------------
  add({"--restart: missing checkpoint", {"continuum", "ok.toml", "--restart", "nope.h5", "--out", "r"}, ok, 2,
       {"nope.h5", "does not exist"}});
  add({"--restart: a directory", {"continuum", "ok.toml", "--restart", "ckdir", "--out", "r"},
       [ok](const std::string& d) {
         ok(d);
         fs::create_directory(d + "/ckdir");
       },
       2, {"ckdir", "directory"}});
  add({"--restart: not an HDF5 file", {"continuum", "ok.toml", "--restart", "fake.h5", "--out", "r"},
       [ok](const std::string& d) {
         ok(d);
         file(d, "fake.h5", "this is not HDF5\n");
       },
       2, {"fake.h5"}});
  add({"--restart: an HDF5 file that is not a checkpoint", {"continuum", "ok.toml", "--restart", "other.h5", "--out", "r"},
       [ok](const std::string& d) {
         ok(d);
         granrt::H5File f(d + "/other.h5");
         f.write("/x", std::vector<double>{1, 2, 3}, {3});
         f.close();
       },
       2, {"other.h5", "checkpoint"}});

  // ---- calibration file -----------------------------------------------------------------------------
  auto cal_case = [](const std::string& cal_text, const std::string& cal_name = "cal.toml") {
    return [cal_text, cal_name](const std::string& d) {
      file(d, "c.toml", with("continuum", "calibration = \"" + cal_name + "\""));
      if (!cal_text.empty()) file(d, cal_name, cal_text);
    };
  };
  add({"calibration: missing entry", {"continuum", "c.toml", "--out", "r"},
       cal_case(without_table(default_calibration(), "[diffusion.kappa_z]")), 2,
       {"cal.toml", "diffusion.kappa_z", "missing"}});
  add({"calibration: out-of-range entry", {"continuum", "c.toml", "--out", "r"},
       cal_case(edit_calibration("[packing.phi_large]", "value = 0.60", "value = 0.80")), 2,
       {"cal.toml", "packing.phi_large", "0.8"}});
  add({"calibration: NaN entry", {"continuum", "c.toml", "--out", "r"},
       cal_case(edit_calibration("[rheology.mu_s]", "value = 0.383", "value = nan")), 2,
       {"cal.toml", "rheology.mu_s"}});
  add({"calibration: wrong units", {"continuum", "c.toml", "--out", "r"},
       cal_case(edit_calibration("[segregation.C_size]", "units = \"-\"", "units = \"m\"")),
       2, {"cal.toml", "segregation.C_size", "units"}});
  add({"calibration: missing file", {"continuum", "c.toml", "--out", "r"}, cal_case("", "nocal.toml"), 2,
       {"nocal.toml"}});
  add({"calibration: a directory", {"continuum", "c.toml", "--out", "r"},
       [](const std::string& d) {
         file(d, "c.toml", with("continuum", "calibration = \"caldir\""));
         fs::create_directory(d + "/caldir");
       },
       2, {"caldir", "directory"}});
  add({"calibration: invalid TOML", {"continuum", "c.toml", "--out", "r"}, cal_case("[rheology.mu_s\nvalue = 1\n"), 2,
       {"cal.toml", "invalid TOML"}});
  add({"calibration: bad entry in a nonlinear map",
       {"map", "c.toml", "--vary", "geometry.theta_deg=22:24:2", "--method", "nonlinear", "--out", "m"},
       cal_case(edit_calibration("[packing.phi_large]", "value = 0.60", "value = 0.80")), 2,
       {"cal.toml", "packing.phi_large"}});

  // ---- disk full (RLIMIT_FSIZE, SIGXFSZ ignored: writes fail with EFBIG) ----------------------------
  add({"disk full during a continuum run", {"continuum", "ok.toml", "--out", "r", "--quiet"}, ok, 1,
       {"cannot write|cannot close|cannot create|disk full|File too large"}, rlim_t(12000), false, "r"});
  add({"disk full during stability", {"stability", "ok.toml", "--out", "r", "--quiet"}, ok, 1,
       {"cannot write|cannot close|cannot create|disk full|File too large"}, rlim_t(3000), false, "r"});
  add({"disk full during compare", {"compare", "a", "b", "--out", "r"},
       [](const std::string& d) {
         testsupport::write_synthetic_run(d + "/a");
         testsupport::write_synthetic_run(d + "/b");
       },
       1, {"cannot write|cannot close|cannot create|disk full|File too large"}, rlim_t(200), false, "r"});
  return t;
}

bool matches(const std::string& line, const std::string& needle) {
  std::istringstream is(needle);
  std::string alt;
  while (std::getline(is, alt, '|'))
    if (contains(line, alt)) return true;
  return false;
}

class BadInputTable : public ::testing::TestWithParam<size_t> {};

}  // namespace

TEST(BadInput, TableHasAtLeastFortyInputsAcrossEverySubcommand) {
  const auto t = table();
  EXPECT_GE(t.size(), 40u);
  std::map<std::string, int> per_sub;
  for (const auto& b : t) ++per_sub[b.args.front()];
  for (const char* s : {"continuum", "dem", "stability", "map", "calibrate", "compare", "analyze", "keys"})
    EXPECT_GE(per_sub[s], 1) << s;
  std::cout << "[bad-input] " << t.size() << " bad inputs over " << per_sub.size() << " subcommands\n";
}

TEST_P(BadInputTable, RejectedCleanly) {
  const BadInput b = table().at(GetParam());
  SCOPED_TRACE(b.name);
  testsupport::TempDir tmp;
  if (b.setup) b.setup(tmp.path());
  if (b.unreadable) {
    if (::geteuid() == 0) {
      // root reads mode-000 files: the run drops to `nobody`. It enters the scratch directory
      // and opens the binary as root (run_granrt), so `nobody` needs search permission on the
      // scratch directory only, whatever the modes of the directories above it and the build tree.
      fs::permissions(tmp.path(), fs::perms::owner_all | fs::perms::group_exec | fs::perms::others_exec);
    } else if (std::ifstream(tmp / "locked.toml")) {
      GTEST_SKIP() << "cannot make a file unreadable here";
    }
  }
  const auto before = reliability::snapshot_tree(tmp.path());
  RunSpec spec;
  spec.cwd = tmp.path();
  spec.args = b.args;
  spec.fsize_limit = b.fsize_limit;
  spec.drop_privileges = b.unreadable;
  if (b.fsize_limit) {
    // The limit stands for a full disk under the run directory. MPI's own session files
    // (PMIx shared-memory store, shared-memory BTL) live elsewhere on a real system; keep
    // them out of the limit, or MPI_Init itself fails before granrt runs.
    spec.env = {"PMIX_MCA_gds=hash", "OMPI_MCA_btl=self"};
  }
  const Result r = reliability::run_granrt(spec);

  EXPECT_FALSE(r.timed_out) << "granrt hung (killed after the watchdog)";
  EXPECT_EQ(r.signal, 0) << "killed by signal " << r.signal << "\n" << r.err;
  EXPECT_EQ(r.status, b.exit_code) << "stderr:\n" << r.err;
  for (const auto& m : reliability::crash_markers()) EXPECT_FALSE(contains(r.err, m)) << "crash marker '" << m << "':\n" << r.err;
  const auto lines = r.err_lines();
  const std::string prefix = b.exit_code == 2 ? "granrt: error: " : "granrt: run failed: ";
  // The message: exactly one line on stderr (warnings such as "figures skipped" may precede a run failure).
  if (b.exit_code == 2) {
    EXPECT_EQ(lines.size(), 1u) << "stderr is not one line:\n" << r.err;
  }
  std::string msg;
  for (const auto& l : lines)
    if (l.rfind(prefix, 0) == 0) msg = l;
  EXPECT_FALSE(msg.empty()) << "no '" << prefix << "' line in:\n" << r.err;
  for (const auto& n : b.needles) EXPECT_TRUE(matches(msg, n)) << "message does not name '" << n << "': " << msg;

  if (b.exit_code == 2) {
    // Bad input is found before anything is written: the scratch tree is untouched.
    const auto after = reliability::snapshot_tree(tmp.path());
    EXPECT_EQ(reliability::tree_diff(before, after), "") << "bad input changed files:\n"
                                                         << reliability::tree_diff(before, after);
  } else {
    std::vector<std::string> temps;
    const std::string problems = reliability::check_run_files(tmp / b.out_dir, nullptr, &temps);
    EXPECT_EQ(problems, "") << "incomplete files under final names:\n" << problems;
    EXPECT_TRUE(temps.empty()) << "temporary left behind: " << (temps.empty() ? "" : temps.front());
    // And nothing outside the run directory changed.
    const auto after = reliability::snapshot_tree(tmp.path(), {b.out_dir});
    EXPECT_EQ(reliability::tree_diff(before, after), "");
  }
  if (b.check) b.check(tmp.path());
}

INSTANTIATE_TEST_SUITE_P(All, BadInputTable, ::testing::Range<size_t>(0, table().size()),
                         [](const ::testing::TestParamInfo<size_t>& info) {
                           std::string n = table().at(info.param).name;
                           std::string out;
                           for (char c : n) out += std::isalnum(static_cast<unsigned char>(c)) ? c : '_';
                           while (out.find("__") != std::string::npos) out.replace(out.find("__"), 2, "_");
                           if (!out.empty() && out.back() == '_') out.pop_back();
                           return std::to_string(info.param) + "_" + out;
                         });
