// `granrt dem CASE --engine lammps` (app/lammps_engine.hpp): the deck and SLURM job script,
// a LAMMPS run turned into the run-directory contract, and its failures (missing lmp or
// launcher: exit 2 naming the Debian package; a failed run: exit 1 with its log tail).
// Uses Debian's lmp on the tiny case of dem_cli_support.hpp (a few seconds).
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <sstream>
#include <vector>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include "dem_cli_support.hpp"
#include "granrt/h5_file.hpp"

namespace fs = std::filesystem;
using demtest::run_granrt;

namespace {

class LammpsEngine : public ::testing::Test {
 protected:
  void SetUp() override {
    tmp = fs::temp_directory_path() / ("granrt_lammps_engine_" + std::to_string(::getpid()) + "_" +
                                       ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(tmp);
    fs::create_directories(tmp);
    std::ofstream(tmp / "tiny.toml") << demtest::tiny_case(0.02, 0.01);
  }
  void TearDown() override { fs::remove_all(tmp); }
  fs::path tmp;
};

TEST_F(LammpsEngine, PrepareOnlyWritesTheDeckAndAJobScript) {
  const auto r = run_granrt(tmp.string(), {"dem", "tiny.toml", "--engine", "lammps", "--np", "4", "--prepare-only",
                                           "--out", "deck"});
  ASSERT_EQ(r.status, 0) << r.err;
  for (const char* f : {"in.granrt", "data.granrt", "case.resolved.toml", "job.slurm"})
    EXPECT_TRUE(fs::exists(tmp / "deck" / f)) << f;
  const std::string job = testsupport::slurp(tmp / "deck/job.slurm");
  EXPECT_NE(job.find("#SBATCH --ntasks=4"), std::string::npos) << job;
  EXPECT_NE(job.find("srun lmp -in in.granrt"), std::string::npos) << job;
  EXPECT_NE(job.find("granrt analyze ."), std::string::npos) << job;
  EXPECT_FALSE(fs::exists(tmp / "deck/log.lammps"));  // not run
  EXPECT_FALSE(fs::exists(tmp / "deck/data.h5"));
}

TEST_F(LammpsEngine, RunsLammpsAndWritesTheRunDirectory) {
  const auto r = run_granrt(tmp.string(), {"dem", "tiny.toml", "--engine", "lammps", "--out", "run", "--quiet"});
  ASSERT_EQ(r.status, 0) << r.err << r.out;
  for (const char* f : {"summary.json", "timeseries.csv", "data.h5", "data.xdmf", "log.lammps", "job.slurm"})
    EXPECT_TRUE(fs::exists(tmp / "run" / f)) << f;
  granrt::H5File h5((tmp / "run/data.h5").string(), granrt::H5File::Mode::Read);
  EXPECT_EQ(h5.read_string_attribute("/", "solver"), "lammps");
  // The outputs are those of the built-in engine on the same case, step for step (t = 0, the
  // step nearest 0.01 s and the last step, round(t_end / dt)).
  const auto r2 = run_granrt(tmp.string(), {"dem", "tiny.toml", "--out", "builtin", "--quiet"});
  ASSERT_EQ(r2.status, 0) << r2.err;
  const auto rows = demtest::csv_cells(testsupport::slurp(tmp / "run/timeseries.csv"));
  const auto ref = demtest::csv_cells(testsupport::slurp(tmp / "builtin/timeseries.csv"));
  ASSERT_EQ(rows.size(), 4u);  // header + 3 outputs
  ASSERT_EQ(rows.size(), ref.size());
  for (size_t i = 1; i < rows.size(); ++i) EXPECT_NEAR(std::stod(rows[i][0]), std::stod(ref[i][0]), 1e-12) << i;
  // The per-cell species drift (diagnostics/species_drift.hpp), from consecutive dumps: none at
  // t = 0; over the first interval every moving grain of the t = 0 dump that starts below the grid
  // top is binned once, with finite drifts.
  const double grid_top = h5.read_double_attribute("/grid", "H");
  double below = 0;
  {
    std::ifstream dump(tmp / "run/dump.granrt.0");
    std::string line;
    while (std::getline(dump, line) && line.rfind("ITEM: ATOMS", 0) != 0) {
    }
    for (double id, type, radius, x, y, z; dump >> id >> type >> radius >> x >> y >> z && std::getline(dump, line);)
      if (type != 3 && z < grid_top) below += 1;
  }
  granrt::H5File f0((tmp / "run/fields/000000.h5").string(), granrt::H5File::Mode::Read),
      f1((tmp / "run/fields/000001.h5").string(), granrt::H5File::Mode::Read);
  double binned = 0;
  for (const char* n : {"/n_large", "/n_small"}) {
    for (double v : f0.read(n)) EXPECT_EQ(v, 0) << n;
    for (double v : f1.read(n)) binned += v;
  }
  EXPECT_GT(below, 0);
  EXPECT_EQ(binned, below);
  for (const char* n : {"/w_large", "/w_small"})
    for (double v : f1.read(n)) EXPECT_TRUE(std::isfinite(v)) << n;
  // The layer profiles (fix ave/chunk of the deck) at t = 0 hold every moving grain of the
  // t = 0 dump, and their count-weighted mean downslope velocity is the dump's, at t = 0 and at
  // the first output (the same step: 0.01 s / dt rounds to the dump's step; 9 printed digits).
  ASSERT_TRUE(h5.exists("/profiles/t"));
  std::vector<size_t> dims;
  const auto pt = h5.read("/profiles/t");
  const auto ns = h5.read("/profiles/small/count", &dims), nl = h5.read("/profiles/large/count");
  const auto vs = h5.read("/profiles/small/vy"), vl = h5.read("/profiles/large/vy");
  ASSERT_EQ(dims.size(), 2u);
  ASSERT_GE(pt.size(), 2u);
  for (size_t q : {size_t{0}, size_t{1}}) {
    const std::string dump = q == 0 ? "run/dump.granrt.0" : "run/dump.granrt.1667";
    double n = 0, vy = 0;
    std::ifstream in(tmp / dump);
    std::string line;
    while (std::getline(in, line) && line.rfind("ITEM: ATOMS", 0) != 0) {
    }
    for (double id, type, radius, x, y, z, vx, v, vz; in >> id >> type >> radius >> x >> y >> z >> vx >> v >> vz;)
      if (type != 3) {
        n += 1;
        vy += v;
      }
    double pn = 0, pv = 0;
    for (size_t k = 0; k < dims[1]; ++k) {
      pn += ns[q * dims[1] + k] + nl[q * dims[1] + k];
      pv += ns[q * dims[1] + k] * vs[q * dims[1] + k] + nl[q * dims[1] + k] * vl[q * dims[1] + k];
    }
    EXPECT_EQ(pn, n) << dump;
    EXPECT_NEAR(pv / pn, vy / n, 1e-7 * std::max(1.0, std::abs(vy / n)) + 1e-9) << dump;
  }
}

TEST_F(LammpsEngine, MissingLammpsOrLauncherIsBadInput) {
  // GRANRT_LMP names the binary: a missing one is refused before anything is written.
  ::setenv("GRANRT_LMP", "/nonexistent/lmp", 1);
  auto r = run_granrt(tmp.string(), {"dem", "tiny.toml", "--engine", "lammps", "--out", "a"});
  ::unsetenv("GRANRT_LMP");
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_NE(r.err.find("Debian package lammps"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(tmp / "a"));
  r = run_granrt(tmp.string(), {"dem", "tiny.toml", "--engine", "lammps", "--launcher", "no-such-launcher -n 2", "--out", "b"});
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_NE(r.err.find("no-such-launcher"), std::string::npos) << r.err;
  // The LAMMPS options belong to --engine lammps.
  r = run_granrt(tmp.string(), {"dem", "tiny.toml", "--np", "2", "--out", "c"});
  EXPECT_EQ(r.status, 2) << r.err;
}

TEST_F(LammpsEngine, AFailedLammpsRunIsAFailedRunWithItsLog) {
  // `false` as the launcher: the command exits 1 without running LAMMPS.
  const auto r = run_granrt(tmp.string(), {"dem", "tiny.toml", "--engine", "lammps", "--launcher", "false", "--out", "f"});
  EXPECT_EQ(r.status, 1) << r.err;
  EXPECT_NE(r.err.find("LAMMPS failed (exit 1)"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(tmp / "f/summary.json"));
}

}  // namespace

// A LAMMPS run that stopped while writing its last dump: `granrt analyze` imports it up to the
// last complete output and marks it interrupted; a damaged dump before the last is bad input.
TEST_F(LammpsEngine, AnUnfinishedRunIsImportedUpToItsLastCompleteDump) {
  const auto r = run_granrt(tmp.string(), {"dem", "tiny.toml", "--engine", "lammps", "--out", "run", "--quiet"});
  ASSERT_EQ(r.status, 0) << r.err << r.out;
  std::vector<fs::path> dumps;
  for (const auto& e : fs::directory_iterator(tmp / "run"))
    if (e.path().filename().string().rfind("dump.granrt.", 0) == 0) dumps.push_back(e.path());
  ASSERT_EQ(dumps.size(), 3u);
  std::sort(dumps.begin(), dumps.end(), [](const fs::path& a, const fs::path& b) {
    return std::stoll(a.filename().string().substr(12)) < std::stoll(b.filename().string().substr(12));
  });
  // Cut the last dump in the middle of its atom lines.
  const std::string last = testsupport::slurp(dumps[2]);
  std::ofstream(dumps[2], std::ios::trunc) << last.substr(0, last.size() / 2);
  const auto a = run_granrt(tmp.string(), {"analyze", "run"});
  ASSERT_EQ(a.status, 0) << a.err;
  EXPECT_NE(a.err.find("incomplete"), std::string::npos) << a.err;
  const auto rows = demtest::csv_cells(testsupport::slurp(tmp / "run/timeseries.csv"));
  EXPECT_EQ(rows.size(), 3u);  // header + the 2 complete outputs
  const std::string summary = testsupport::slurp(tmp / "run/summary.json");
  EXPECT_NE(summary.find("\"interrupted\": true"), std::string::npos) << summary;
  // The same damage in the first dump: nothing to import from there, exit 2 naming the file.
  const std::string first = testsupport::slurp(dumps[0]);
  std::ofstream(dumps[0], std::ios::trunc) << first.substr(0, first.size() / 2);
  // File times tick coarsely: a dump replaced right after an import can carry a time no later
  // than data.h5's. Make that explicit: the damage must be seen all the same.
  fs::last_write_time(dumps[0], fs::last_write_time(tmp / "run/data.h5") - std::chrono::seconds(1));
  const auto b = run_granrt(tmp.string(), {"analyze", "run"});
  EXPECT_EQ(b.status, 2) << b.err;
  EXPECT_NE(b.err.find(dumps[0].filename().string()), std::string::npos) << b.err;
}

namespace {

// `id type radius x y z vx vy vz` rows of a dump.granrt.* file, in id order (the deck sorts).
std::vector<std::vector<double>> dump_rows(const fs::path& file) {
  std::ifstream in(file);
  std::vector<std::vector<double>> rows;
  bool atoms = false;
  for (std::string line; std::getline(in, line);) {
    if (line.rfind("ITEM: ATOMS", 0) == 0) {
      atoms = true;
      continue;
    }
    if (!atoms || line.empty()) continue;
    std::istringstream ls(line);
    std::vector<double> r;
    for (double x; ls >> x;) r.push_back(x);
    rows.push_back(r);
  }
  return rows;
}

}  // namespace

// A LAMMPS run continued from one of its restart files (in.granrt.continue) carries on with the
// pair springs: 10 steps after the restart its grains are where the uninterrupted run has them,
// up to the floor's springs (LAMMPS stores no state of fix wall/gran: a kick of ~5e-6 m/s to the
// few grains touching the floor). A continuation with every spring at zero (from a data file)
// is off by 1.5e-2 m/s at the same step, 3000 times more (docs/performance-dem.md).
TEST_F(LammpsEngine, ARestartedRunContinuesWithItsSprings) {
  // dt = 6e-6 s: restart files every 6667 steps (0.04 s), the last step 6677 (t_end 0.04006 s).
  std::string text = demtest::tiny_case(0.04006, 0.02);
  text.replace(text.find("checkpoint_wall_s = 0"), 21, "checkpoint_wall_s = 0\ncheckpoint_interval = 0.04");
  std::ofstream(tmp / "restart.toml") << text;
  auto r = run_granrt(tmp.string(), {"dem", "restart.toml", "--engine", "lammps", "--out", "whole", "--quiet"});
  ASSERT_EQ(r.status, 0) << r.err << r.out;
  ASSERT_TRUE(fs::exists(tmp / "whole/restart.granrt.a"));
  ASSERT_TRUE(fs::exists(tmp / "whole/in.granrt.continue"));
  ASSERT_TRUE(fs::exists(tmp / "whole/dump.granrt.6677"));
  // The same run stopped at its restart step: its later dump and run-directory files removed.
  fs::copy(tmp / "whole", tmp / "continued", fs::copy_options::recursive);
  for (const char* f : {"dump.granrt.6677", "data.h5", "summary.json", "timeseries.csv"}) fs::remove(tmp / "continued" / f);
  r = run_granrt(tmp.string(), {"dem", "restart.toml", "--engine", "lammps", "--out", "continued", "--restart",
                                "continued/restart.granrt.a", "--quiet"});
  ASSERT_EQ(r.status, 0) << r.err << r.out;
  EXPECT_TRUE(fs::exists(tmp / "continued/log.continue.lammps"));
  const auto a = dump_rows(tmp / "whole/dump.granrt.6677"), b = dump_rows(tmp / "continued/dump.granrt.6677");
  ASSERT_EQ(a.size(), b.size());
  ASSERT_GT(a.size(), 100u);
  double dx = 0, dv = 0, vmax = 0;
  for (size_t i = 0; i < a.size(); ++i)
    for (int j = 0; j < 3; ++j) {
      dx = std::max(dx, std::fabs(a[i][3 + j] - b[i][3 + j]));
      dv = std::max(dv, std::fabs(a[i][6 + j] - b[i][6 + j]));
      vmax = std::max(vmax, std::fabs(a[i][6 + j]));
    }
  EXPECT_LT(dv, 1e-4) << "max |dv| " << dv << " m/s of max |v| " << vmax;
  EXPECT_LT(dx, 1e-8) << "max |dx| " << dx << " m";
  // The continued directory is one complete run: all its outputs imported, not interrupted.
  const auto rows = demtest::csv_cells(testsupport::slurp(tmp / "continued/timeseries.csv"));
  EXPECT_EQ(rows.size(), 5u);  // header + t = 0, 0.02, 0.04, 0.04006 s
  EXPECT_EQ(testsupport::slurp(tmp / "continued/summary.json").find("\"interrupted\": true"), std::string::npos);
  // The continuation writes its own profile files (profiles.<species>.granrt.from<step>); merged,
  // the profiles are the whole run's.
  EXPECT_TRUE(fs::exists(tmp / "continued/profiles.small.granrt.from6667"));
  {
    granrt::H5File w((tmp / "whole/data.h5").string(), granrt::H5File::Mode::Read),
        c((tmp / "continued/data.h5").string(), granrt::H5File::Mode::Read);
    ASSERT_TRUE(c.exists("/profiles/t"));
    EXPECT_EQ(c.read("/profiles/t"), w.read("/profiles/t"));
    EXPECT_EQ(c.read("/profiles/large/count"), w.read("/profiles/large/count"));
  }
  // Bad input: no LAMMPS run directory, another case, no such restart file; --restart with --prepare-only.
  fs::create_directories(tmp / "empty");
  EXPECT_EQ(run_granrt(tmp.string(), {"dem", "restart.toml", "--engine", "lammps", "--out", "empty", "--restart",
                                      "whole/restart.granrt.a", "--quiet"}).status, 2);
  EXPECT_EQ(run_granrt(tmp.string(), {"dem", "restart.toml", "--engine", "lammps", "--out", "continued", "--restart",
                                      "continued/restart.granrt.a", "--set", "material.density_ratio=2", "--quiet"}).status, 2);
  EXPECT_EQ(run_granrt(tmp.string(), {"dem", "restart.toml", "--engine", "lammps", "--out", "continued", "--restart",
                                      "continued/no-such-file", "--quiet"}).status, 2);
  EXPECT_EQ(run_granrt(tmp.string(), {"dem", "restart.toml", "--engine", "lammps", "--out", "continued", "--restart",
                                      "continued/restart.granrt.a", "--prepare-only"}).status, 2);
}
