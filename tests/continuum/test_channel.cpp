// The steady channel (`granrt channel`, docs/channel.md), run as the real binary:
//  (1) with velocity = "uniform" (speed V everywhere) the march in y is the periodic continuum run with
//      t = y / V: the same c(x, z) at matching stations, to the integrator's tolerance (continuum.rtol);
//  (2) with the base-flow profile v(z) the large-grain flux sum v c dx dz is conserved along the channel
//      to round-off, while the plain volume sum c dx dz is not (c moves between slow and fast layers);
//  (3) bad input: a channel shorter than one cell, narrower than one grain, or a slope below the
//      stopping angle of the base flow -> exit 2, a message naming the key, no run directory.
// Small grids (24 x 8, W = 40 d), a few seconds each.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "../common/test_support.hpp"
#include "continuum_cli_support.hpp"
#include "granrt/h5_file.hpp"

namespace fs = std::filesystem;
using continuum_cli::run_subcommand;
using testsupport::MiniJson;

namespace {

const std::string kCase = std::string(GRANRT_SOURCE_DIR) + "/cases/self_induced_H20_R1.5.toml";
// A mixed inlet with enough composition noise that the transverse flow is not negligible.
const std::string kSmall =
    "'" + kCase + "' --set continuum.nx=24 --set continuum.nz=8 --set geometry.W=40 --set initial.noise=0.05"
    " --set run.progress_interval_s=0 --set run.checkpoint_wall_s=0 --set run.checkpoint_interval=0";

MiniJson summary(const fs::path& run) {
  std::ifstream in(run / "summary.json");
  std::stringstream ss;
  ss << in.rdbuf();
  return MiniJson::parse(ss.str());
}

std::vector<double> field(const fs::path& run, int snapshot, const std::string& name) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "fields/%06d.h5", snapshot);
  granrt::H5File f((run / buf).string(), granrt::H5File::Mode::Read);
  return f.read("/" + name);
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

}  // namespace

TEST(Channel, UniformSpeedEqualsPeriodicRunAtTEqualsYOverV) {
  const fs::path base = continuum_cli::scratch("granrt_test_channel_uniform");
  fs::remove_all(base);
  const int stations = 6;
  const fs::path ch = base / "channel", pe = base / "periodic";
  ASSERT_EQ(run_subcommand("channel", kSmall + " --set channel.velocity=uniform --set channel.length=400"
                                                " --set channel.stations=" + std::to_string(stations) +
                                                " --out '" + ch.string() + "'"),
            0);
  const MiniJson s = summary(ch);
  const double V = s.at("carrier.v_mean_m_s").num, L = s.at("channel.length_m").num;
  ASSERT_GT(V, 0.0);
  const double T = L / V;
  std::ostringstream t;
  t.precision(17);
  t << " --set run.t_end=" << T << " --set run.output_interval=" << T / stations;
  ASSERT_EQ(run_subcommand("continuum", kSmall + t.str() + " --out '" + pe.string() + "'"), 0);

  const double rtol = 1e-4;  // continuum.rtol of the case (the default): the integrator's own accuracy claim
  double worst = 0, si_change = 0;
  for (int k = 0; k <= stations; ++k) {
    const auto a = field(ch, k, "c"), b = field(pe, k, "c");
    ASSERT_EQ(a.size(), b.size());
    for (size_t j = 0; j < a.size(); ++j) worst = std::max(worst, std::fabs(a[j] - b[j]));
    if (k == stations) {
      const auto c0 = field(ch, 0, "c");
      for (size_t j = 0; j < a.size(); ++j) si_change = std::max(si_change, std::fabs(a[j] - c0[j]));
    }
  }
  std::cout << "[channel uniform] V = " << V << " m/s, T = " << T << " s, max |c_channel - c_periodic| = " << worst
            << ", max |c(L) - c(0)| = " << si_change << "\n";
  EXPECT_LE(worst, rtol);
  EXPECT_GT(si_change, 0.1);  // the state changed a lot along the channel: the comparison is not trivial
  EXPECT_GT(s.at("si.plateau").num, 0.05);
  // analyze/compare read time histories: a channel run is refused, its summary left as it is.
  const std::string analyze = "'" + std::string(GRANRT_BINARY) + "' analyze '" + ch.string() + "' > /dev/null 2>&1";
  const int st = std::system(analyze.c_str());
  EXPECT_TRUE(WIFEXITED(st) && WEXITSTATUS(st) == 2);
  EXPECT_EQ(summary(ch).at("solver").str, "channel");
  fs::remove_all(base);
}

TEST(Channel, LargeGrainFluxIsConservedWithTheVelocityProfile) {
  const fs::path run = continuum_cli::scratch("granrt_test_channel_flux");
  fs::remove_all(run);
  ASSERT_EQ(run_subcommand("channel", kSmall + " --set channel.velocity=profile --set channel.length=200"
                                                " --set channel.stations=5 --out '" + run.string() + "'"),
            0);
  const MiniJson s = summary(run);
  EXPECT_LE(s.at("mass.large_flux_rel_error_max").num, 1e-12);
  EXPECT_LT(s.at("carrier.v_min_m_s").num, 0.5 * s.at("carrier.v_mean_m_s").num);  // a real profile
  // The plain volume sum c changes: the conserved quantity really is the flux.
  double volume0 = 0, volume_end = 0;
  for (double x : field(run, 0, "c")) volume0 += x;
  for (double x : field(run, 5, "c")) volume_end += x;
  std::cout << "[channel profile] flux rel error max " << s.at("mass.large_flux_rel_error_max").num
            << ", plain volume change " << (volume_end - volume0) / volume0 << "\n";
  EXPECT_GT(std::fabs(volume_end - volume0) / volume0, 1e-4);
  EXPECT_GE(s.at("bounds.c_min").num, -1e-6);
  EXPECT_LE(s.at("bounds.c_max").num, 1.0 + 1e-6);
  fs::remove_all(run);
}

TEST(Channel, BadInputNamesTheKeyAndExitsTwo) {
  const fs::path base = continuum_cli::scratch("granrt_test_channel_bad");
  fs::remove_all(base);
  fs::create_directories(base);
  struct Bad {
    std::string sets, key;
  };
  // 24 x 8 cells over W = 40 d, H = 20 d: a cell is 2.5 d high; a 0.5 d width is half a grain;
  // the case's "columns_si" calibration (mu_s = 0.370, the rheology of "study") stops a flow below 20.3 deg.
  const Bad bad[] = {{"--set channel.length=1", "channel.length"},
                     {"--set geometry.W=0.5", "geometry.W"},
                     {"--set geometry.theta_deg=18", "geometry.theta_deg"}};
  for (const auto& b : bad) {
    const fs::path run = base / "run", err = base / "stderr.txt";
    EXPECT_EQ(run_subcommand("channel", kSmall + " " + b.sets + " --out '" + run.string() + "'", err.string()), 2)
        << b.sets;
    const std::string e = slurp(err);
    EXPECT_EQ(e.rfind("granrt: error: ", 0), 0u) << e;
    EXPECT_NE(e.find(b.key), std::string::npos) << b.sets << ": " << e;
    EXPECT_FALSE(fs::exists(run / "summary.json")) << b.sets;
  }
  fs::remove_all(base);
}
