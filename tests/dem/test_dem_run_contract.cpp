// The run-directory contract of `granrt dem` (README.md, "Outputs: the run directory", and the
// DEM's particle snapshots and stress fields) on the
// tiny case (dem_cli_support.hpp), run to t = 0.006 s with outputs every 0.003 s:
//   - every contract file exists: case.resolved.toml, summary.json, timeseries.csv,
//     data.h5, data.xdmf, log.txt, fields/NNNNNN.h5, particles/NNNNNN.h5, a checkpoint;
//   - timeseries.csv has the DEM columns and one row per output at t = k output_interval
//     (to within dt / 2: outputs fall on whole steps);
//   - the fields hold c, phi, rho_star, u, v, w and the stress (sxx ... tau_yz, p); the
//     solid volume of the phi field equals the particles' solid volume (the coarse-graining
//     is mass-conserving) to round-off;
//   - the per-cell species drift (w_large, w_small, n_large, n_small) is zero at t = 0 (no
//     interval) and at the next output bins every moving grain that started below the grid top once;
//   - data.h5 has /layers (outputs x layers) and its particle counts add up to the moving
//     particles of the snapshot below the layer top; the snapshot holds moving + base particles;
//   - summary.json's contract keys are finite numbers; solver "dem"; not interrupted.
// And bad input exits 2 with nothing written: box too small for the largest particle plus
// skin, dt above the stability limit of the stiffest pair, negative or zero sizes/densities.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <numbers>

#include "dem_cli_support.hpp"
#include "granrt/dem/dem_run.hpp"
#include "granrt/h5_file.hpp"

namespace fs = std::filesystem;
using demtest::csv_cells;
using demtest::newest_checkpoint;
using demtest::run_granrt;
using demtest::tiny_case;
using testsupport::MiniJson;
using testsupport::slurp;
using testsupport::spit;
using testsupport::TempDir;

TEST(DemRunContract, TinyRunWritesEveryContractFile) {
  TempDir tmp;
  const double t_end = 0.006, dt_out = 0.003, dt = 6e-6;
  spit(tmp / "tiny.toml", tiny_case(t_end, dt_out));
  const auto r = run_granrt(tmp.path(), {"dem", "tiny.toml", "--out", "run"});
  ASSERT_EQ(r.status, 0) << r.err;
  const std::string run = tmp / "run";
  for (const char* f : {"case.resolved.toml", "summary.json", "timeseries.csv", "data.h5", "data.xdmf", "log.txt",
                        "fields/000000.h5", "fields/000002.h5", "particles/000000.h5", "particles/000002.h5"})
    EXPECT_TRUE(fs::exists(fs::path(run) / f)) << f;
  EXPECT_FALSE(newest_checkpoint(run).empty());
  EXPECT_TRUE(testsupport::temp_files(run).empty());
  const std::string log = slurp(run + "/log.txt");
  EXPECT_NE(log.find("seed 42"), std::string::npos) << log;
  EXPECT_NE(log.find("settling took"), std::string::npos) << log;

  // Time series.
  const auto rows = csv_cells(slurp(run + "/timeseries.csv"));
  ASSERT_EQ(rows.size(), 1u + 3u);
  EXPECT_EQ(rows.front(), granrt::dem::dem_timeseries_columns());
  for (std::size_t k = 0; k < 3; ++k) EXPECT_NEAR(std::stod(rows[k + 1][0]), k * dt_out, 0.5 * dt) << "row " << k;

  // Summary.
  const MiniJson s = MiniJson::parse(slurp(run + "/summary.json"));
  EXPECT_EQ(s.at("solver").str, "dem");
  EXPECT_FALSE(s.at("interrupted").b);
  for (const char* key : {"t_end_s", "si.initial", "si.max", "si.t_max_s", "si.final", "mean_downslope_speed_m_s",
                          "wall_time_s", "particles.small", "particles.large", "particles.base", "particles.moving",
                          "particle_steps_per_s", "settle_time_s", "max_overlap_over_d", "escaped_particles",
                          "dem.steps"}) {
    ASSERT_TRUE(s.has_path(key)) << key;
    EXPECT_EQ(s.at(key).kind, MiniJson::Number) << key;
    EXPECT_TRUE(std::isfinite(s.at(key).num)) << key;
  }
  const double n_moving = s.at("particles.moving").num, n_base = s.at("particles.base").num;
  EXPECT_EQ(n_moving, s.at("particles.small").num + s.at("particles.large").num);
  EXPECT_GT(s.at("particles.large").num, 0);
  EXPECT_GT(n_base, 0);
  EXPECT_EQ(s.at("dem.steps").num, std::llround(t_end / dt));
  EXPECT_GT(s.at("settle_time_s").num, 0);

  // Fields: names and solid-volume conservation of phi at t = 0.
  granrt::H5File data(run + "/data.h5", granrt::H5File::Mode::Read);
  const double W = data.read_double_attribute("/grid", "W"), Hg = data.read_double_attribute("/grid", "H");
  std::vector<size_t> dims;
  granrt::H5File f0(run + "/fields/000000.h5", granrt::H5File::Mode::Read);
  for (const char* n : {"c", "phi", "rho_star", "u", "v", "w", "sxx", "syy", "szz", "sxy", "sxz", "syz", "p",
                        "p_kinetic", "tau_yz"})
    EXPECT_TRUE(f0.exists(std::string("/") + n)) << n;
  const auto phi = f0.read("/phi", &dims);
  ASSERT_EQ(dims.size(), 2u);
  granrt::H5File p0(run + "/particles/000000.h5", granrt::H5File::Mode::Read);
  const auto radius = p0.read("/radius");
  const auto species = p0.read_int("/species");
  EXPECT_EQ(radius.size(), static_cast<std::size_t>(n_moving + n_base));
  double v_particles = 0, v_field = 0;
  for (std::size_t i = 0; i < radius.size(); ++i)
    if (species[i] != 2) v_particles += 4.0 / 3.0 * std::numbers::pi * std::pow(radius[i], 3);
  const double L = 8 * 0.006;
  for (double x : phi) v_field += x * (W / dims[1]) * (Hg / dims[0]) * L;
  EXPECT_NEAR(v_field / v_particles, 1.0, 1e-12);

  // Layer statistics.
  std::vector<size_t> ld;
  const auto count = data.read("/layers/all/count", &ld);
  ASSERT_EQ(ld.size(), 2u);
  EXPECT_EQ(ld[0], 3u);
  for (const char* q : {"/layers/t", "/layers/z", "/layers/interval_s", "/layers/small/msd_z", "/layers/large/vy",
                        "/layers/all/c", "/layers/all/p", "/layers/all/tau", "/layers/all/shear_rate",
                        "/layers/all/inertial_number", "/layers/large/phi"})
    EXPECT_TRUE(data.exists(q)) << q;
  // Layers cover 0 <= z < 1.25 H (the field grid height): every moving particle of the
  // t = 0 snapshot below that height is counted once.
  const auto pos = p0.read("/position");
  double below = 0, n0 = 0;
  for (std::size_t i = 0; i < radius.size(); ++i)
    if (species[i] != 2 && pos[3 * i + 2] < Hg) below += 1;
  for (std::size_t k = 0; k < ld[1]; ++k) n0 += count[k];
  EXPECT_EQ(n0, below);

  // Per-cell species drift: no interval at t = 0; one interval later every grain that started
  // below the grid top is binned once, and the drifts are finite.
  for (const char* n : {"w_large", "w_small", "n_large", "n_small", "Dz_large", "Dz_small", "Dx_large", "Dx_small"}) EXPECT_TRUE(f0.exists(std::string("/") + n)) << n;
  for (double v : f0.read("/n_large")) EXPECT_EQ(v, 0);
  granrt::H5File f1(run + "/fields/000001.h5", granrt::H5File::Mode::Read);
  double binned = 0;
  for (const char* n : {"/n_large", "/n_small"})
    for (double v : f1.read(n)) binned += v;
  EXPECT_EQ(binned, below);
  for (const char* n : {"/w_large", "/w_small"})
    for (double v : f1.read(n)) EXPECT_TRUE(std::isfinite(v)) << n;
  EXPECT_EQ(data.read("/layers/interval_s")[1], std::stod(rows[2][0]) - std::stod(rows[1][0]));
}

namespace {
void expect_rejected(const std::string& label, const std::vector<std::string>& sets, const std::string& needle) {
  TempDir tmp;
  spit(tmp / "tiny.toml", tiny_case(0.003, 0.003));
  std::vector<std::string> args = {"dem", "tiny.toml", "--out", "run", "--quiet"};
  for (const auto& s : sets) {
    args.push_back("--set");
    args.push_back(s);
  }
  const auto r = run_granrt(tmp.path(), args);
  EXPECT_EQ(r.signal, 0) << label;
  EXPECT_EQ(r.status, 2) << label << ": " << r.err;
  EXPECT_EQ(r.err.rfind("granrt: error: ", 0), 0u) << label << ": " << r.err;
  EXPECT_NE(r.err.find(needle), std::string::npos) << label << ": " << r.err;
  EXPECT_FALSE(fs::exists(tmp / "run")) << label << ": the run directory was created";
}
}  // namespace

TEST(DemRunContract, BadInputExitsTwoAndWritesNothing) {
  expect_rejected("box too small", {"geometry.L=5"}, "box too small");
  expect_rejected("dt above the stability limit", {"dem.dt_over_contact_time=0.9"}, "stability limit");
  expect_rejected("negative size", {"material.d_small=-0.006"}, "material.d_small");
  expect_rejected("zero density", {"material.rho_small=0"}, "material.rho_small");
  expect_rejected("negative size ratio", {"material.size_ratio=-2"}, "material.size_ratio");
}
