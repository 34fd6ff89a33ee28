// `mpirun -n 2 granrt continuum` (drivers/continuum_run.hpp): one run with its Stokes solve and its
// transport distributed over the ranks in x-slabs of columns (transport/column_slab.hpp), the
// diagnostics at outputs reduced from each rank's own columns to rank 0, which writes
// (drivers/output_diagnostics.hpp). It must give the serial run's results to the solvers'
// tolerances, build and hold only its slab's cells (initial state, transport state, output fields;
// the rolls labelled per rank, rank 0 handed only their records), write one run directory whose field
// snapshots and checkpoints (written collectively, each rank its own columns, the one at a failure
// of every rank too) are the serial run's to those tolerances in the same layout, restart on another
// number of ranks in both directions, and refuse more ranks than cell columns (exit 2).
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <iterator>
#include <map>
#include <string>
#include <vector>

#include "../common/test_support.hpp"
#include "granrt/case.hpp"
#include "granrt/continuum/drivers/continuum_run.hpp"
#include "granrt/diagnostics/roll_block_record.hpp"
#include "granrt/h5_file.hpp"
#include "granrt/timeseries.hpp"

#include "continuum_cli_support.hpp"

namespace fs = std::filesystem;
using continuum_cli::read_series;

namespace {

const std::string kCase = std::string(GRANRT_SOURCE_DIR) + "/cases/self_induced_H20_R1.5.toml";
// Past the onset within 40 s on a coarse grid (seeded strongly).
const std::string kRun = " --set continuum.nx=32 --set continuum.nz=16 --set initial.noise=0.05 --set run.t_end=40"
                         " --set run.output_interval=1 --set run.progress_interval_s=0 --set run.checkpoint_wall_s=0";

// wrap: put before the launcher (an environment, a timeout).
int granrt_on(int ranks, const std::string& args, const fs::path& log, const std::string& wrap = "") {
  const std::string launcher = ranks > 1 ? "mpirun --oversubscribe -np " + std::to_string(ranks) + " " : "";
  const std::string cmd = "GRANRT_PLOT_SCRIPT=/nonexistent OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 " +
                          wrap + launcher + "'" + GRANRT_BINARY + "' continuum " + args + " --quiet --force > '" +
                          log.string() + "' 2>&1";
  const int st = std::system(cmd.c_str());
  return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}

double column(const granrt::TimeSeries& s, size_t row, const std::string& name) {
  for (size_t j = 0; j < s.columns().size(); ++j)
    if (s.columns()[j] == name) return s.row(row)[j];
  ADD_FAILURE() << "no column " << name;
  return NAN;
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

testsupport::MiniJson summary(const fs::path& run) { return testsupport::MiniJson::parse(slurp(run / "summary.json")); }

// Max over rows of |a - b| / max(|a|, floor) of the named columns.
double max_relative_difference(const granrt::TimeSeries& a, const granrt::TimeSeries& b, const std::string& name) {
  double d = 0;
  for (size_t r = 0; r < a.rows(); ++r) {
    const double x = column(a, r, name), y = column(b, r, name);
    d = std::max(d, std::fabs(x - y) / std::max(std::fabs(x), 1e-12));
  }
  return d;
}

// What summary.json says of the transport: distributed or not, and the cells each rank's ARKODE state held.
void expect_transport(const testsupport::MiniJson& s, bool distributed, const std::vector<double>& cells_per_rank) {
  EXPECT_EQ(s.at("transport.distributed").b, distributed);
  const auto& cells = s.at("transport.cells_per_rank").arr;
  ASSERT_EQ(cells.size(), cells_per_rank.size());
  for (size_t r = 0; r < cells.size(); ++r) EXPECT_EQ(cells[r].num, cells_per_rank[r]) << "rank " << r;
}

// A short run on nx x 16 cells to t_end, one output per second.
std::string short_run(int nx, int t_end, const std::string& more) {
  return " --set continuum.nx=" + std::to_string(nx) + " --set continuum.nz=16 --set run.t_end=" + std::to_string(t_end) +
         " --set run.output_interval=1 --set run.progress_interval_s=0 --set run.checkpoint_wall_s=0" + more;
}

// The checkpoint of `run` at simulated time t (empty if none).
fs::path checkpoint_at(const fs::path& run, double t) {
  for (const auto& e : fs::directory_iterator(run / "checkpoints")) {
    granrt::H5File f(e.path().string(), granrt::H5File::Mode::Read);
    if (std::fabs(f.read_double_attribute("/", "time") - t) < 1e-9) return e.path();
  }
  return {};
}

const std::vector<std::string> kSnapshotFields = {"c", "phi", "rho_star", "u", "w", "v", "eta"};

// Bounds of the field comparisons (max-norm of the difference over the field's, every field of a
// snapshot), before and after the step collapse of kRun at 38-39 s (the step drops to 6e-4 s as the
// rolls steepen the fronts), which amplifies round-off ~1000-fold within a second. Direct Stokes
// solve, measured over 7 runs on 2 ranks (before and after the collective writes alike): up to
// 38 s two identical 2-rank runs differ by <= 1.5e-12 and the serial run from them by <= 1.1e-12;
// at 39-40 s by <= 9.2e-9 and <= 7.1e-9, since MUMPS on 2 ranks is not reproducible bit for bit
// from run to run. The bounds: 1e-9 before, 1e-7 after (what a run on 2 ranks reproduces itself
// to, with a margin of 10).
constexpr double kStepCollapse_s = 38.5;
struct FieldBounds {
  double before = 0, after = 0;
  double at(double t) const { return t > kStepCollapse_s ? after : before; }
};
const FieldBounds kDirectFields{1e-9, 1e-7};

// Max over the values of |a - b|, over the max of |a| (1 where a is zero everywhere).
double relative_max_norm_difference(const std::vector<double>& a, const std::vector<double>& b) {
  double d = 0, scale = 0;
  for (size_t i = 0; i < a.size(); ++i) {
    d = std::max(d, std::fabs(a[i] - b[i]));
    scale = std::max(scale, std::fabs(a[i]));
  }
  return d / (scale > 0 ? scale : 1.0);
}

// Every dataset of file b is the one of file a, same dimensions, values to `tol` relative to a's
// max-norm; the named attributes are equal. Returns the largest difference seen.
double expect_same_datasets(const fs::path& a, const fs::path& b, const std::vector<std::string>& names, double tol,
                            const std::vector<std::string>& attributes) {
  granrt::H5File fa(a.string(), granrt::H5File::Mode::Read), fb(b.string(), granrt::H5File::Mode::Read);
  double worst = 0;
  for (const auto& n : names) {
    EXPECT_TRUE(fa.exists(n)) << a << " " << n;
    EXPECT_TRUE(fb.exists(n)) << b << " " << n;
    if (!fa.exists(n) || !fb.exists(n)) continue;
    std::vector<size_t> da, db;
    const auto va = fa.read(n, &da), vb = fb.read(n, &db);
    EXPECT_EQ(da, db) << n;
    if (da != db) continue;
    const double d = relative_max_norm_difference(va, vb);
    EXPECT_LT(d, tol) << b << " " << n;
    worst = std::max(worst, d);
  }
  for (const auto& at : attributes) EXPECT_EQ(fa.read_double_attribute("/", at), fb.read_double_attribute("/", at)) << at;
  return worst;
}

// Every field snapshot of run b is the one of run a at the same time to the bound at that time
// (every field and the surface height, relative to a's max-norm of the field), in the same layout;
// b has a snapshot at every time of a's from its first on. Returns the largest difference.
double expect_same_snapshots(const fs::path& a, const fs::path& b, const FieldBounds& bounds) {
  std::vector<std::string> names;
  for (const auto& f : kSnapshotFields) names.push_back("/" + f);
  names.push_back("/surface_height");
  auto by_time = [](const fs::path& run) {
    std::map<double, fs::path> files;
    for (const auto& e : fs::directory_iterator(run / "fields")) {
      granrt::H5File f(e.path().string(), granrt::H5File::Mode::Read);
      files[f.read_double_attribute("/", "time")] = e.path();
    }
    return files;
  };
  const auto fa = by_time(a), fb = by_time(b);
  EXPECT_FALSE(fb.empty());
  if (fb.empty()) return NAN;
  EXPECT_EQ(fb.size(), static_cast<size_t>(std::distance(fa.lower_bound(fb.begin()->first), fa.end())));
  double worst = 0;
  for (const auto& [t, file] : fb) {
    const auto it = fa.find(t);
    EXPECT_NE(it, fa.end()) << "no snapshot at t = " << t << " in " << a;
    if (it != fa.end()) worst = std::max(worst, expect_same_datasets(it->second, file, names, bounds.at(t), {"time"}));
  }
  return worst;
}

class ContinuumMpi : public ::testing::Test {
 protected:
  void SetUp() override {
    base = continuum_cli::scratch("granrt_test_continuum_mpi") / ::testing::UnitTest::GetInstance()->current_test_info()->name();
    fs::remove_all(base);
    fs::create_directories(base);
  }
  void TearDown() override { fs::remove_all(base); }
  fs::path base;
};

// tol: of the time series (relative); fields: of the field snapshots and checkpoints (the final c
// field: max-norm, absolute).
// distributed_transport: the 2-rank run split its transport in slabs (else it ran it whole on each rank).
void expect_same_run(const fs::path& serial, const fs::path& parallel, double tol, const FieldBounds& fields_bound,
                     bool distributed_transport = true) {
  const auto a = read_series(serial), b = read_series(parallel);
  ASSERT_EQ(a.rows(), b.rows());
  ASSERT_EQ(a.rows(), 41u);
  for (const char* k : {"si", "lateral_rms", "roll_strength_max_m2_s", "flux_convective_m2_s"})
    EXPECT_LT(max_relative_difference(a, b, k), tol) << k;
  // The run is past its onset, so the comparison covers the convection, not only the stratification.
  EXPECT_GT(column(a, a.rows() - 1, "lateral_rms"), 0.1);
  // The final concentration field.
  granrt::H5File fa((serial / "fields/000040.h5").string(), granrt::H5File::Mode::Read);
  granrt::H5File fb((parallel / "fields/000040.h5").string(), granrt::H5File::Mode::Read);
  const auto ca = fa.read("/c"), cb = fb.read("/c");
  ASSERT_EQ(ca.size(), cb.size());
  double d = 0;
  for (size_t i = 0; i < ca.size(); ++i) d = std::max(d, std::fabs(ca[i] - cb[i]));
  EXPECT_LT(d, fields_bound.at(40.0));
  // Every snapshot, every field (each rank wrote its own columns of them), in the serial layout.
  const double fields = expect_same_snapshots(serial, parallel, fields_bound);
  // The final checkpoint: the state (written the same way) and its attributes.
  const fs::path ka = checkpoint_at(serial, 40.0), kb = checkpoint_at(parallel, 40.0);
  ASSERT_FALSE(ka.empty());
  ASSERT_FALSE(kb.empty());
  EXPECT_EQ(ka.filename(), kb.filename());  // the same step count
  const double state = expect_same_datasets(ka, kb, {"/state/c", "/spacetime/t", "/spacetime/c_bar"}, fields_bound.at(40.0),
                                            {"time", "step"});
  {
    granrt::H5File ga(ka.string(), granrt::H5File::Mode::Read), gb(kb.string(), granrt::H5File::Mode::Read);
    EXPECT_EQ(ga.read_double_attribute("/state", "steps"), gb.read_double_attribute("/state", "steps"));
    EXPECT_EQ(ga.read_double_attribute("/state", "stokes_solves"), gb.read_double_attribute("/state", "stokes_solves"));
    const auto sa_ = granrt::TimeSeries::from_csv(ga.read_text("/series/csv")),
               sb_ = granrt::TimeSeries::from_csv(gb.read_text("/series/csv"));
    EXPECT_EQ(sa_.columns(), sb_.columns());
    EXPECT_EQ(sa_.rows(), sb_.rows());
  }
  // The onset (first time the lateral rms reaches the threshold, interpolated between outputs).
  const auto sa = summary(serial), sb = summary(parallel);
  ASSERT_FALSE(sa.at("onset_time_s").is_null());
  EXPECT_LT(std::fabs(sa.at("onset_time_s").num - sb.at("onset_time_s").num), 1e3 * tol);
  EXPECT_EQ(sb.at("mpi_ranks").num, 2);
  EXPECT_EQ(sb.at("transport.distributed").b, distributed_transport);
  EXPECT_NE(slurp(parallel / "log.txt").find("distributed: the Stokes solve over 2 MPI ranks"), std::string::npos);
  EXPECT_EQ(slurp(parallel / "log.txt").find("distributed: the transport over 2 MPI ranks, x-slabs of 16, 16 columns") !=
                std::string::npos,
            distributed_transport);
  std::cout << "serial vs 2 ranks: max relative difference SI " << max_relative_difference(a, b, "si")
            << ", lateral rms " << max_relative_difference(a, b, "lateral_rms") << "; onset "
            << sa.at("onset_time_s").num << " s vs " << sb.at("onset_time_s").num << " s; final c max-norm " << d
            << "; snapshot fields (relative max-norm) " << fields << "; final checkpoint " << state << "\n";
}

TEST_F(ContinuumMpi, TwoRanksGiveTheSerialRunDirectSolve) {
  ASSERT_EQ(granrt_on(1, "'" + kCase + "'" + kRun + " --out '" + (base / "serial").string() + "'", base / "s.log"), 0);
  ASSERT_EQ(granrt_on(2, "'" + kCase + "'" + kRun + " --out '" + (base / "two").string() + "'", base / "p.log"), 0)
      << slurp(base / "p.log");
  // The two runs take the same steps, Stokes solves and GMRES iterations; MUMPS, ARKODE's norms
  // and dot products and the mean density sum in another order on two ranks: round-off, amplified
  // by the instability and the step collapse at 38-39 s (measured 5e-14 to 2e-13 in SI; in the max
  // norm of the final c 2e-11 once, 1e-10 to 2.6e-9 over 7 runs of 2026-12-25: kDirectFields).
  expect_same_run(base / "serial", base / "two", 1e-9, kDirectFields);
  // Rank 1 printed nothing (quiet output: nothing at all on success) (quiet output: nothing at all on success).
  EXPECT_EQ(slurp(base / "p.log").find("[continuum]"), std::string::npos);
}

// run.mpi_transport = replicated: the Stokes solve alone distributed, every rank running the serial
// transport bitwise; the runs then differ only by MUMPS's order of sums (measured 5e-15).
TEST_F(ContinuumMpi, ReplicatedTransportGivesTheSerialRunToRoundOff) {
  ASSERT_EQ(granrt_on(1, "'" + kCase + "'" + kRun + " --out '" + (base / "serial").string() + "'", base / "s.log"), 0);
  ASSERT_EQ(granrt_on(2, "'" + kCase + "'" + kRun + " --set run.mpi_transport=replicated --out '" +
                             (base / "two").string() + "'",
                      base / "p.log"),
            0)
      << slurp(base / "p.log");
  expect_same_run(base / "serial", base / "two", 1e-9, kDirectFields, false);
}

TEST_F(ContinuumMpi, TwoRanksGiveTheSerialRunIterativeSolve) {
  const std::string it = kRun + " --set continuum.stokes_solver=iterative";
  ASSERT_EQ(granrt_on(1, "'" + kCase + "'" + it + " --out '" + (base / "serial").string() + "'", base / "s.log"), 0);
  ASSERT_EQ(granrt_on(2, "'" + kCase + "'" + it + " --out '" + (base / "two").string() + "'", base / "p.log"), 0)
      << slurp(base / "p.log");
  // The two solves differ by the Krylov tolerance of the Stokes solve: measured 1e-7 relative in
  // the time series, and 2.4e-5 in the max norm of the final c, where the fronts of the rolls
  // (c from 0 to 1 across a few cells) move by that much; bounds 2e-6 and 1e-4.
  expect_same_run(base / "serial", base / "two", 2e-6, {1e-4, 1e-4});
}

// Each rank's transport holds only its slab: the ARKODE state vector's local length is its share of
// the columns times nz (33 columns over 2 ranks: 17 and 16), together the whole grid, once.
TEST_F(ContinuumMpi, EachRankIntegratesOnlyItsSlabOfColumns) {
  const std::string run = short_run(33, 2, "");
  ASSERT_EQ(granrt_on(2, "'" + kCase + "'" + run + " --out '" + (base / "two").string() + "'", base / "p.log"), 0)
      << slurp(base / "p.log");
  expect_transport(summary(base / "two"), true, {17 * 16, 16 * 16});
  EXPECT_NE(slurp(base / "two/log.txt").find("x-slabs of 17, 16 columns, 2 ghost columns each side"), std::string::npos);
  // The serial run's summary says nothing of a distribution.
  ASSERT_EQ(granrt_on(1, "'" + kCase + "'" + run + " --out '" + (base / "one").string() + "'", base / "s.log"), 0);
  EXPECT_FALSE(summary(base / "one").has_path("transport.distributed"));
}

// A case whose transport cannot be split (the full 2D base flow is one solve over the grid) keeps
// it replicated under mpirun, and says so.
TEST_F(ContinuumMpi, FullBaseFlowKeepsTheTransportReplicated) {
  const std::string run = short_run(32, 1, " --set continuum.base_flow=full");
  ASSERT_EQ(granrt_on(2, "'" + kCase + "'" + run + " --out '" + (base / "two").string() + "'", base / "p.log"), 0)
      << slurp(base / "p.log");
  expect_transport(summary(base / "two"), false, {32 * 16, 32 * 16});
  EXPECT_NE(slurp(base / "two/log.txt").find("replicated transport"), std::string::npos);
}

// Runs `options` on `write_ranks` ranks with a checkpoint at 20 s, restarts it from there on
// `restart_ranks` ranks into `name`, and expects the restarted run to continue the first one as if
// it had never stopped: its series to 1e-9, and its field snapshots from 20 s on and its final
// checkpoint to `bounds` (relative max-norm). A restart on another number of ranks reads its
// own columns of the state the other split wrote.
void expect_restart_continues(const fs::path& base, const std::string& options, int write_ranks, int restart_ranks,
                              const std::string& name, const FieldBounds& bounds) {
  const std::string ck = options + " --set run.checkpoint_interval=20";
  ASSERT_EQ(granrt_on(write_ranks, "'" + kCase + "'" + ck + " --out '" + (base / "first").string() + "'", base / "p.log"), 0)
      << slurp(base / "p.log");
  const fs::path at20 = checkpoint_at(base / "first", 20.0);
  ASSERT_FALSE(at20.empty());
  ASSERT_EQ(granrt_on(restart_ranks, "'" + kCase + "'" + ck + " --restart '" + at20.string() + "' --out '" +
                                         (base / name).string() + "'",
                      base / "restart.log"),
            0)
      << slurp(base / "restart.log");
  const auto a = read_series(base / "first"), b = read_series(base / name);
  ASSERT_EQ(a.rows(), b.rows());
  EXPECT_LT(max_relative_difference(a, b, "si"), 1e-9);
  EXPECT_LT(max_relative_difference(a, b, "lateral_rms"), 1e-9);
  // The restarted run writes the snapshots from its restart time on (fields/000000.h5 is t = 20 s).
  const double fields = expect_same_snapshots(base / "first", base / name, bounds);
  const fs::path ka = checkpoint_at(base / "first", 40.0), kb = checkpoint_at(base / name, 40.0);
  ASSERT_FALSE(ka.empty());
  ASSERT_FALSE(kb.empty());
  EXPECT_EQ(ka.filename(), kb.filename());
  const double state = expect_same_datasets(ka, kb, {"/state/c"}, bounds.at(40.0), {"time", "step"});
  std::cout << write_ranks << " -> " << restart_ranks << " ranks at 20 s: SI " << max_relative_difference(a, b, "si")
            << ", snapshot fields " << fields << ", final state " << state << "\n";
}

// The 2-rank checkpoint at 20 s, restarted on one rank: the run continues as the 2-rank one to
// round-off (direct Stokes solve).
TEST_F(ContinuumMpi, RestartsOnAnotherNumberOfRanks) { expect_restart_continues(base, kRun, 2, 1, "serial_from_20", kDirectFields); }

// The serial checkpoint at 20 s, restarted on two ranks, each reading its own columns: the run
// continues as the serial one to the round-off of the 2-rank solves (direct Stokes solve).
TEST_F(ContinuumMpi, SerialCheckpointRestartsOnTwoRanks) {
  expect_restart_continues(base, kRun, 1, 2, "two_from_20", kDirectFields);
}

// Restarted on two ranks again, the distributed integrator replays the continuous 2-rank run. With
// the iterative Stokes solve: MUMPS on two ranks is not bitwise reproducible from run to run (two
// identical runs differed by 2e-16 in SI at 4 s), fieldsplit + BoomerAMG is.
TEST_F(ContinuumMpi, RestartOnTheSameRanksReplaysTheRun) {
  expect_restart_continues(base, kRun + " --set continuum.stokes_solver=iterative", 2, 2, "two_from_20", kDirectFields);
}

// The summary's numbers per rank under `key` (transport.*).
std::vector<double> per_rank(const testsupport::MiniJson& s, const std::string& key) {
  std::vector<double> v;
  for (const auto& x : s.at(key).arr) v.push_back(x.num);
  return v;
}

// No rank holds the whole field at outputs: each builds and integrates its own columns, and the only
// values handed to a rank in gathers are rank 0's, per output two per-column profiles (c_bar and the
// lid's normal stress: 2 nx) and each rank's record of its roll regions (diagnostics/
// roll_block_record.hpp: a header and its two edge columns' labels, 7 + 2 nz, and 10 values per
// region), and the whole last good state at the start and after each advance (N each: what rank 0
// writes alone if it fails alone). Before, rank 0 was handed the state and the whole face flow u, w,
// p at each output and made some 45 whole-grid arrays from them, and then still the cell-centred u
// and w (2 N per output) for the rolls. 33 x 16 cells to 2 s: outputs at 0, 1, 2 s, two advances.
TEST_F(ContinuumMpi, NoRankHoldsTheWholeFieldAtOutputs) {
  const std::string run = short_run(33, 2, "");
  ASSERT_EQ(granrt_on(2, "'" + kCase + "'" + run + " --out '" + (base / "two").string() + "'", base / "p.log"), 0)
      << slurp(base / "p.log");
  const auto s = summary(base / "two");
  const double N = 33 * 16, nx = 33, nz = 16, ranks = 2, outputs = 3, advances = 2;
  EXPECT_EQ(per_rank(s, "transport.initial_state_cells_per_rank"), (std::vector<double>{17 * 16, 16 * 16}));
  EXPECT_EQ(per_rank(s, "transport.cells_per_rank"), (std::vector<double>{17 * 16, 16 * 16}));
  const std::vector<double> gathered = per_rank(s, "transport.gathered_values_per_rank");
  ASSERT_EQ(gathered.size(), 2u);
  EXPECT_EQ(gathered[1], 0);
  // Rank 0's roll records, at every output one per rank: its header and edge labels and its regions,
  // those of its slab of the output's u, w, which the snapshot holds (the very arrays of the
  // diagnostics), labelled here as each rank did.
  const granrt::diag::Grid g = granrt::continuum::continuum_grid(granrt::load_case((base / "two/case.resolved.toml").string()));
  double records = 0, regions = 0, snapshots = 0;
  for (const auto& e : fs::directory_iterator(base / "two" / "fields")) {
    granrt::H5File f(e.path().string(), granrt::H5File::Mode::Read);
    granrt::diag::Field u(g), w(g);
    u.v = f.read("/u");
    w.v = f.read("/w");
    ASSERT_EQ(u.v.size(), g.size());
    const granrt::diag::BlockFlow slabs[2] = {granrt::diag::block_of(u, w, 0, 17), granrt::diag::block_of(u, w, 17, 16)};
    const granrt::diag::StreamfunctionSums sums[2] = {granrt::diag::streamfunction_sums(slabs[0]),
                                                      granrt::diag::streamfunction_sums(slabs[1])};
    const double max_abs_psi = std::max(sums[0].max_abs_psi, sums[1].max_abs_psi);
    for (int r = 0; r < 2; ++r) {
      const granrt::diag::RollBlock b = granrt::diag::label_roll_regions(slabs[r], sums[r], max_abs_psi);
      records += static_cast<double>(granrt::diag::pack_roll_block(b).size());
      regions += static_cast<double>(b.regions.size());
    }
    ++snapshots;
  }
  ASSERT_EQ(snapshots, outputs);
  EXPECT_GT(regions, 0);
  EXPECT_EQ(records, outputs * ranks * (granrt::diag::kRollBlockHeaderValues + 2 * nz) +
                         granrt::diag::kRollRegionValues * regions);
  EXPECT_EQ(gathered[0], outputs * 2 * nx + records + (1 + advances) * N);
  std::cout << "rank 0 received " << gathered[0] << " values: " << records << " of roll records (" << regions
            << " region parts over " << outputs << " outputs; the flow was " << outputs * 2 * N << "), "
            << outputs * 2 * nx << " of profiles, "
            << (1 + advances) * N << " of the last good state\n";
}

// Every diagnostic of the time series is the serial run's: each is a reduction (sums over the cells
// per rank, per-column profiles gathered) fed to the shared library's one definition, so the 2-rank
// run differs only by the order of the sums, in the diagnostics and in the solvers (bounds: see
// TwoRanksGiveTheSerialRunDirectSolve; before the onset, so no step collapse amplifies them). The
// counts (steps, solves, rolls, bands) are equal.
TEST_F(ContinuumMpi, DiagnosticsAreTheSerialOnes) {
  const std::string run = short_run(33, 10, " --set initial.noise=0.05");
  ASSERT_EQ(granrt_on(1, "'" + kCase + "'" + run + " --out '" + (base / "one").string() + "'", base / "s.log"), 0);
  ASSERT_EQ(granrt_on(2, "'" + kCase + "'" + run + " --out '" + (base / "two").string() + "'", base / "p.log"), 0)
      << slurp(base / "p.log");
  const auto a = read_series(base / "one"), b = read_series(base / "two");
  ASSERT_EQ(a.rows(), b.rows());
  ASSERT_EQ(a.columns(), b.columns());
  for (const auto& name : a.columns()) {
    if (name == "wall_s") continue;
    if (name == "steps" || name == "stokes_solves" || name == "stokes_iterations" || name == "roll_count" ||
        name == "band_count") {
      for (size_t r = 0; r < a.rows(); ++r) EXPECT_EQ(column(a, r, name), column(b, r, name)) << name << " row " << r;
      continue;
    }
    if (name == "large_volume_rel_error") {
      // Round-off itself (the volume is conserved to it), whose sums the ranks make in another order.
      for (size_t r = 0; r < a.rows(); ++r) {
        EXPECT_LT(std::fabs(column(a, r, name)), 1e-12) << "row " << r;
        EXPECT_LT(std::fabs(column(b, r, name)), 1e-12) << "row " << r;
      }
      continue;
    }
    // Relative to the column's max-norm over the run (c_min passes near zero).
    double d = 0, scale = 0;
    for (size_t r = 0; r < a.rows(); ++r) {
      d = std::max(d, std::fabs(column(a, r, name) - column(b, r, name)));
      scale = std::max(scale, std::fabs(column(a, r, name)));
    }
    EXPECT_LE(d, 1e-9 * std::max(scale, 1e-300)) << name;
  }
  // The rolls, labelled per rank and joined on rank 0, are the serial run's: the comparison is of rolls
  // that exist.
  double rolls_seen = 0;
  for (size_t r = 0; r < a.rows(); ++r) rolls_seen = std::max(rolls_seen, column(a, r, "roll_count"));
  EXPECT_GE(rolls_seen, 2);
  // The summary's convection entries come from the same rows and the space-time diagram.
  const auto sa = summary(base / "one"), sb = summary(base / "two");
  EXPECT_EQ(sa.at("rolls.final_count").num, sb.at("rolls.final_count").num);
  EXPECT_GE(sa.at("rolls.final_count").num, 2);
  EXPECT_EQ(sa.at("rolls.final_alternating").b, sb.at("rolls.final_alternating").b);
  for (const char* k : {"rolls.final_strength_max_m2_s", "rolls.final_streamfunction_residual"}) {
    EXPECT_GT(sa.at(k).num, 0) << k;
    EXPECT_NEAR(sb.at(k).num, sa.at(k).num, 1e-9 * sa.at(k).num) << k;
  }
  EXPECT_EQ(sa.at("bands.final_count").num, sb.at("bands.final_count").num);
}

// The initial state each rank builds of its own columns is the serial run's bit for bit (the same
// seeded numbers per cell and the same sums of the noise's corrections, whatever the split): the
// first snapshot's c of a 2-rank run over 33 columns (17 + 16) equals the serial run's, for each
// kind of start and noise.
TEST_F(ContinuumMpi, InitialStateIsTheSerialOne) {
  const std::vector<std::string> starts = {
      " --set initial.noise=0.05",
      " --set initial.noise_kind=grains",
      " --set initial.kind=two_layer --set initial.noise=0.05",
  };
  for (size_t k = 0; k < starts.size(); ++k) {
    const std::string run = short_run(33, 1, starts[k]), tag = std::to_string(k);
    ASSERT_EQ(granrt_on(1, "'" + kCase + "'" + run + " --out '" + (base / ("one" + tag)).string() + "'", base / "s.log"), 0)
        << slurp(base / "s.log");
    ASSERT_EQ(granrt_on(2, "'" + kCase + "'" + run + " --out '" + (base / ("two" + tag)).string() + "'", base / "p.log"), 0)
        << slurp(base / "p.log");
    granrt::H5File fa((base / ("one" + tag) / "fields/000000.h5").string(), granrt::H5File::Mode::Read);
    granrt::H5File fb((base / ("two" + tag) / "fields/000000.h5").string(), granrt::H5File::Mode::Read);
    EXPECT_EQ(fa.read_double_attribute("/", "time"), 0.0);
    EXPECT_EQ(fa.read("/c"), fb.read("/c")) << starts[k];
    EXPECT_EQ(per_rank(summary(base / ("two" + tag)), "transport.initial_state_cells_per_rank"),
              (std::vector<double>{17 * 16, 16 * 16}));
  }
}

// A failure on every rank (injected at the 20th slab Stokes solve of each) ends the run as in one
// process, and its checkpoint of the last good state is written collectively, each rank its own
// columns: it holds the state of the uninterrupted run at that time (an output time) to round-off
// and restarts, here on one rank, from there.
TEST_F(ContinuumMpi, CheckpointOfACommonFailureIsCollectiveAndRestartable) {
  const std::string run = short_run(32, 6, "");
  ASSERT_EQ(granrt_on(2, "'" + kCase + "'" + run + " --out '" + (base / "whole").string() + "'", base / "w.log"), 0)
      << slurp(base / "w.log");
  const int st = granrt_on(2, "'" + kCase + "'" + run + " --out '" + (base / "failed").string() + "'", base / "f.log",
                           "GRANRT_FAULT='stokes.slab_solve:*:20' timeout -k 10 150 ");
  ASSERT_EQ(st, 1) << "124 = hung\n" << slurp(base / "f.log");
  const auto s = summary(base / "failed");
  ASSERT_TRUE(s.has("failed"));
  EXPECT_TRUE(s.at("failure_checkpoint.collective").b);
  const fs::path ck = s.at("failure_checkpoint.path").str;
  ASSERT_TRUE(fs::exists(ck)) << ck;
  granrt::H5File f(ck.string(), granrt::H5File::Mode::Read);
  const double t_fail = f.read_double_attribute("/", "time");
  const std::vector<double> state = f.read("/state/c");
  // The uninterrupted run's snapshot at that time.
  bool found = false;
  for (const auto& e : fs::directory_iterator(base / "whole" / "fields")) {
    granrt::H5File g(e.path().string(), granrt::H5File::Mode::Read);
    if (g.read_double_attribute("/", "time") != t_fail) continue;
    found = true;
    const auto c = g.read("/c");
    ASSERT_EQ(c.size(), state.size());
    EXPECT_LT(relative_max_norm_difference(c, state), kDirectFields.before);
  }
  ASSERT_TRUE(found) << "no snapshot at t = " << t_fail;
  // Restartable: one rank reads the whole state the two wrote; its first output (the state itself)
  // is the uninterrupted run's.
  ASSERT_EQ(granrt_on(1, "'" + kCase + "'" + run + " --restart '" + ck.string() + "' --out '" + (base / "again").string() + "'",
                      base / "r.log"),
            0)
      << slurp(base / "r.log");
  const auto a = read_series(base / "whole"), b = read_series(base / "again");
  ASSERT_GT(b.rows(), 0u);
  EXPECT_EQ(column(b, 0, "t"), t_fail);
  for (size_t r = 0; r < a.rows(); ++r)
    if (column(a, r, "t") == t_fail) {
      EXPECT_LT(std::fabs(column(a, r, "si") - column(b, 0, "si")), 1e-9 * std::fabs(column(a, r, "si")));
      EXPECT_LT(std::fabs(column(a, r, "lateral_rms") - column(b, 0, "lateral_rms")), 1e-9 * column(a, r, "lateral_rms"));
    }
}

TEST_F(ContinuumMpi, MoreRanksThanCellColumnsIsBadInput) {
  const int st = granrt_on(5, "'" + kCase + "' --set continuum.nx=4 --set continuum.nz=8 --set run.t_end=1 --out '" +
                                  (base / "bad").string() + "'",
                           base / "bad.log");
  EXPECT_EQ(st, 2) << slurp(base / "bad.log");
  EXPECT_NE(slurp(base / "bad.log").find("continuum.nx = 4 cells cannot be spread over"), std::string::npos)
      << slurp(base / "bad.log");
}

}  // namespace
