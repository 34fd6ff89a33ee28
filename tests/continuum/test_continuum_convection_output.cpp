// The continuum's convection diagnostics in its output (rolls.hpp, bands.hpp): the per-record
// columns roll_count, roll_strength_max_m2_s, band_count and the summary's rolls.* / bands.*
// entries; and a restart from a checkpoint written before those columns existed keeps the old
// columns (rows are written by column name) instead of failing.
#include <gtest/gtest.h>
#include <hdf5.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "granrt/h5_file.hpp"
#include "granrt/timeseries.hpp"

#include "continuum_cli_support.hpp"

namespace fs = std::filesystem;
using continuum_cli::read_series;
using continuum_cli::run_granrt;

namespace {

const std::string kCommon = "'" + std::string(GRANRT_SOURCE_DIR) +
                            "/cases/self_induced_H20_R1.5.toml' --set continuum.nx=32 --set continuum.nz=16"
                            " --set run.output_interval=1 --set run.progress_interval_s=0"
                            " --set run.checkpoint_wall_s=0";

std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

fs::path last_checkpoint(const fs::path& run) {
  fs::path ckpt;
  for (const auto& e : fs::directory_iterator(run / "checkpoints"))
    if (e.path().extension() == ".h5" && (ckpt.empty() || e.path() > ckpt)) ckpt = e.path();
  return ckpt;
}

// The CSV without the given columns.
std::string drop_columns(const std::string& csv, const std::vector<std::string>& drop) {
  std::istringstream is(csv);
  std::string line, out;
  std::vector<bool> keep;
  bool header = true;
  while (std::getline(is, line)) {
    if (line.empty()) continue;
    std::vector<std::string> cells;
    std::istringstream ls(line);
    std::string c;
    while (std::getline(ls, c, ',')) cells.push_back(c);
    if (header) {
      for (const auto& name : cells) keep.push_back(std::find(drop.begin(), drop.end(), name) == drop.end());
      header = false;
    }
    std::string row;
    for (size_t j = 0; j < cells.size(); ++j)
      if (keep[j]) row += (row.empty() ? "" : ",") + cells[j];
    out += row + "\n";
  }
  return out;
}

}  // namespace

TEST(ContinuumConvectionOutput, ColumnsAndSummaryEntries) {
  const fs::path run = continuum_cli::scratch("granrt_test_convection_output");
  fs::remove_all(run);
  ASSERT_EQ(run_granrt(kCommon + " --set run.t_end=3 --out '" + run.string() + "'"), 0);
  const auto s = read_series(run);
  for (const char* col : {"roll_count", "roll_strength_max_m2_s", "band_count"}) ASSERT_TRUE(s.has(col)) << col;
  const auto rolls = s.column("roll_count"), strength = s.column("roll_strength_max_m2_s");
  // The Stokes response to the initial noise already has (weak) alternating rolls; no bands before the onset.
  EXPECT_GT(rolls.back(), 0.0);
  EXPECT_GT(strength.back(), 0.0);
  for (double b : s.column("band_count")) EXPECT_EQ(b, 0.0);
  const std::string summary = slurp(run / "summary.json");
  for (const char* key : {"\"rolls\"", "\"final_count\"", "\"final_alternating\"", "\"final_strength_max_m2_s\"",
                          "\"bands\"", "\"merge_count\"", "\"merge_times_s\""})
    EXPECT_NE(summary.find(key), std::string::npos) << key;
  EXPECT_NE(summary.find("\"band_dip_final_m\""), std::string::npos);
  // Every field snapshot holds the free surface (free_surface.hpp): H + the dynamic topography,
  // which conserves volume, so its mean is H (0.12 m) to round-off.
  int snapshots = 0;
  for (const auto& e : fs::directory_iterator(run / "fields")) {
    if (e.path().extension() != ".h5") continue;
    granrt::H5File f(e.path().string(), granrt::H5File::Mode::Read);
    ASSERT_TRUE(f.exists("/surface_height")) << e.path();
    std::vector<size_t> dims;
    const auto h = f.read("/surface_height", &dims);
    ASSERT_EQ(dims, std::vector<size_t>{32});
    double mean = 0;
    for (double x : h) mean += x / 32;
    EXPECT_NEAR(mean, 0.12, 1e-12) << e.path();
    ++snapshots;
  }
  EXPECT_GT(snapshots, 0);
  fs::remove_all(run);
}

TEST(ContinuumConvectionOutput, RestartFromASeriesWithoutTheNewColumnsKeepsItsColumns) {
  const fs::path base = continuum_cli::scratch("granrt_test_convection_old_restart");
  fs::remove_all(base);
  const fs::path first = base / "first", second = base / "second";
  ASSERT_EQ(run_granrt(kCommon + " --set run.t_end=2 --out '" + first.string() + "'"), 0);
  const fs::path ckpt = last_checkpoint(first);
  ASSERT_FALSE(ckpt.empty());
  // Rewrite /series/csv as an older binary wrote it (no convection columns).
  std::string csv;
  {
    granrt::H5File f(ckpt.string(), granrt::H5File::Mode::Read);
    csv = f.read_text("/series/csv");
  }
  const std::string old_csv = drop_columns(csv, {"roll_count", "roll_strength_max_m2_s", "band_count"});
  ASSERT_LT(old_csv.size(), csv.size());
  {
    const hid_t f = H5Fopen(ckpt.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
    ASSERT_GE(f, 0);
    ASSERT_GE(H5Ldelete(f, "/series/csv", H5P_DEFAULT), 0);
    const hsize_t n = old_csv.size();
    const hid_t space = H5Screate_simple(1, &n, nullptr);
    const hid_t d = H5Dcreate2(f, "/series/csv", H5T_NATIVE_UINT8, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    ASSERT_GE(d, 0);
    ASSERT_GE(H5Dwrite(d, H5T_NATIVE_UINT8, H5S_ALL, H5S_ALL, H5P_DEFAULT, old_csv.data()), 0);
    H5Dclose(d);
    H5Sclose(space);
    H5Fclose(f);
  }
  ASSERT_EQ(run_granrt(kCommon + " --set run.t_end=4 --out '" + second.string() + "' --restart '" + ckpt.string() + "'"),
            0);
  const auto s = read_series(second);
  EXPECT_FALSE(s.has("roll_count"));
  EXPECT_TRUE(s.has("si"));
  EXPECT_EQ(s.rows(), 5u);  // t = 0 .. 4
  EXPECT_NEAR(s.column("t").back(), 4.0, 1e-12);
  // The summary still reports the rolls of the last flow.
  EXPECT_NE(slurp(second / "summary.json").find("\"final_alternating\""), std::string::npos);
  fs::remove_all(base);
}
