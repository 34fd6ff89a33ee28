// The continuum driver (see drivers/continuum_run.hpp for the numbered steps).
#include "granrt/continuum/drivers/continuum_run.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <iostream>
#include <map>
#include <memory>
#include <numeric>
#include <optional>
#include <stdexcept>
#include <utility>
#include <sstream>

#include "granrt/checkpoint.hpp"
#include "granrt/collective_failure.hpp"
#include "granrt/continuum/base_flow/base_flow.hpp"
#include "granrt/continuum/base_flow/full_base_flow.hpp"
#include "granrt/continuum/closures/calibration_file.hpp"
#include "granrt/continuum/transport/flux_balance.hpp"
#include "granrt/continuum/drivers/continuum_model.hpp"
#include "granrt/continuum/drivers/output_diagnostics.hpp"
#include "granrt/continuum/stokes/dynamic_topography.hpp"
#include "granrt/continuum/transport/imex_integrator.hpp"
#include "granrt/continuum/transport/initial_condition.hpp"
#include "granrt/continuum/stokes/petsc_session.hpp"
#include "granrt/continuum/transport/transport_coefficients.hpp"
#include "granrt/continuum/stokes/transverse_flow.hpp"
#include "granrt/diagnostics/band_history.hpp"
#include "granrt/diagnostics/rolls.hpp"
#include "granrt/diagnostics/segregation.hpp"
#include "granrt/diagnostics/summary.hpp"
#include "granrt/errors.hpp"
#include "granrt/fault_injection.hpp"
#include "granrt/launch.hpp"
#include "granrt/run_directory.hpp"
#include "granrt/run_loop.hpp"
#include "granrt/run_output.hpp"

namespace granrt::continuum {

namespace {

const std::vector<std::string> kTimeSeriesColumns = {
    "t", "si", "lateral_rms", "vrms", "max_transverse_speed", "mean_downslope_speed", "c_min", "c_max",
    "large_volume_rel_error", "surface_deflection_rms", "roll_count", "roll_strength_max_m2_s", "band_count",
    "flux_convective_m2_s", "flux_segregation_m2_s", "flux_diffusive_m2_s", "convective_fraction", "dt",
    "steps", "stokes_solves", "stokes_iterations", "wall_s"};

// A row by column name, written in the order of the series' own columns: a series restored from
// an older checkpoint (without the newer columns) keeps its columns and stays consistent.
void add_named_row(TimeSeries& series, const std::vector<std::pair<std::string, double>>& values) {
  std::vector<double> row;
  row.reserve(series.columns().size());
  for (const auto& col : series.columns()) {
    auto it = std::find_if(values.begin(), values.end(), [&](const auto& v) { return v.first == col; });
    if (it == values.end()) throw std::logic_error("continuum time series: no value for column '" + col + "'");
    row.push_back(it->second);
  }
  series.add_row(row);
}

// Summary entries of the rolls of the last recorded flow (the bands and their merges over the
// whole space-time diagram are in every solver's summary: diagnostics/band_history.hpp).
void add_roll_summary(Json& s, const std::optional<diag::RollReport>& rolls) {
  s["rolls"]["final_count"] = rolls ? Json(rolls->count()) : Json(nullptr);
  s["rolls"]["final_alternating"] = rolls ? Json(rolls->alternating) : Json(nullptr);
  s["rolls"]["final_strength_max_m2_s"] = rolls ? Json(rolls->max_strength_m2_s) : Json(nullptr);
  s["rolls"]["final_streamfunction_residual"] = rolls ? Json(rolls->residual) : Json(nullptr);
}

// Memory guard: the direct Stokes solve of N = 3 nx nz unknowns needs O(N^1.5) fill;
// refuse grids whose fields alone would not fit (clear error instead of an OOM kill).
void check_grid_size(long long nx, long long nz) {
  const double cells = static_cast<double>(nx) * static_cast<double>(nz);
  const double bytes = cells * 8.0 * 200.0;  // ~200 doubles per cell over all solver structures
  if (bytes > 16e9)
    throw InputError("continuum.nx x continuum.nz = " + std::to_string(nx) + " x " + std::to_string(nz) +
                     " needs ~" + std::to_string(static_cast<long long>(bytes / 1e9)) +
                     " GB; this machine allows grids up to ~1e7 cells");
}

}  // namespace

void check_continuum_inputs(const Case& c) {
  check_grid_size(c.integer("continuum.nx"), c.integer("continuum.nz"));
  (void)load_calibration(c.str("continuum.calibration"));
}

diag::Grid continuum_grid(const Case& c) {
  check_grid_size(c.integer("continuum.nx"), c.integer("continuum.nz"));
  diag::Grid g;
  g.nx = static_cast<int>(c.integer("continuum.nx"));
  g.nz = static_cast<int>(c.integer("continuum.nz"));
  g.W = c.length_m("geometry.W");
  g.H = c.length_m("geometry.H");
  return g;
}

namespace {

int run_continuum_on_ranks(const Case& c, const RunOptions& opt, CollectiveFailure* failure) {
  using clock = std::chrono::steady_clock;
  const auto wall0 = clock::now();
  auto wall = [&] { return std::chrono::duration<double>(clock::now() - wall0).count(); };

  // 0. Under an MPI launch (mpirun -n P): one run, its Stokes solve and its transport distributed
  //    over the P ranks in x-slabs of columns (transport/column_slab.hpp), each rank building its own
  //    columns of the initial state; at outputs the diagnostics are reductions of the ranks' own
  //    columns to rank 0, which writes the time series (drivers/output_diagnostics.hpp, launch.hpp);
  //    the field snapshots and checkpoints, the one at a failure included, are written
  //    collectively, each rank its own columns (h5_file.hpp), and a restart reads each rank's
  //    columns only. A case whose transport cannot be split keeps it replicated (rank 0 writes). A
  //    failure on some ranks only aborts the job (run_continuum below).
  const LaunchInfo launch = launch_info();
  const bool distributed = launch.world_size > 1;
  if (distributed) {
    if (launch.world_size > c.integer("continuum.nx"))
      throw InputError("mpirun -n " + std::to_string(launch.world_size) + ": continuum.nx = " +
                       std::to_string(c.integer("continuum.nx")) + " cells cannot be spread over that many ranks "
                       "(at most one rank per column of cells)");
    PetscSession::ensure_initialized();
  }
  // A decision every rank must take alike (a checkpoint, an interrupt) is taken if any rank takes it.
  auto on_all_ranks = [&](bool x) {
    if (!distributed) return x;
    int v = x ? 1 : 0;
    MPI_Allreduce(MPI_IN_PLACE, &v, 1, MPI_INT, MPI_MAX, MPI_COMM_WORLD);
    return v != 0;
  };

  std::string transport_replicated_because =
      distributed ? ContinuumModel::transport_not_distributable(c, launch.world_size) : "";
  if (distributed && c.str("run.mpi_transport") == "replicated") transport_replicated_because = "run.mpi_transport = replicated";
  const bool distributed_transport = distributed && transport_replicated_because.empty();

  // 1. Case, calibration, grid, base flow; 3.–4. closures and transverse flow (drivers/continuum_model.hpp)
  ContinuumModel model(c, opt.petsc_args, false, distributed ? MPI_COMM_WORLD : MPI_COMM_SELF, distributed_transport);
  const diag::Grid& g = model.grid;
  const CalibrationFile& cal = model.calibration;
  const Material& mat = model.material;
  const bool need_base = model.need_base;
  const std::shared_ptr<const BaseFlow>& base = model.base;
  TransverseFlow& flow = model.flow;
  const TransportProblem& pb = model.problem;
  const ImexOptions& imex_opt = model.imex;
  // The columns of the state this rank holds, reads on restart and writes (collectively) in the
  // snapshots and checkpoints: its slab, or the whole grid.
  const ColumnBlock own = model.slab ? ColumnBlock{g.nz, g.nx, model.slab->first(), model.slab->columns()}
                                     : ColumnBlock::whole(g.nz, g.nx);
  const MPI_Comm writers = model.slab ? model.slab->comm() : MPI_COMM_NULL;

  Case restart_case;
  if (!opt.restart.empty()) (void)open_checkpoint(opt.restart, c, "continuum");  // validates before any output
  RunDirectory dir(opt.out_dir.empty() ? RunDirectory::default_path(c, "continuum") : opt.out_dir, opt.force,
                   is_output_rank());
  const bool quiet = opt.quiet || !dir.writes();
  if (distributed) dir.log("distributed: the Stokes solve over " + std::to_string(launch.world_size) + " MPI ranks");
  if (model.slab) {
    std::string widths;
    for (int w : model.slab->columns_per_rank()) widths += (widths.empty() ? "" : ", ") + std::to_string(w);
    dir.log("distributed: the transport over " + std::to_string(launch.world_size) + " MPI ranks, x-slabs of " +
            widths + " columns, " + std::to_string(model.slab->ghost()) + " ghost columns each side");
  } else if (distributed) {
    dir.log("replicated transport (every rank integrates the whole grid): " + transport_replicated_because);
  }
  dir.write_case(c);
  dir.log("granrt continuum: case " + c.name + " (hash " + c.hash({"run.", "title", "description"}) + "), seed " +
          std::to_string(c.integer("initial.seed")));
  dir.log("calibration: " + cal.describe());
  if (!quiet) std::cout << "[continuum] case " << c.name << ", grid " << g.nx << " x " << g.nz << ", calibration "
                            << cal.describe() << "\n";
  // Lithostatic pressure at the base of the initial state: phi(c_mean) rho_p(c_mean) g cos(theta) H.
  const double c_mean = c.real("initial.large_fraction");
  const double p_base = cal.packing.phi(c_mean) * mat.rho_p(c_mean) * mat.g_normal() * g.H;
  const std::vector<std::string> extrapolation = extrapolation_warnings(cal, mat.density_ratio, p_base);
  for (const auto& w : extrapolation) {
    dir.log("warning: " + w);
    if (dir.writes()) std::cerr << "granrt continuum: warning: " << w << "\n";
  }
  PetscSession::ensure_initialized();

  // A sum over the cells of the state: this rank's part added over the slabs.
  auto sum_over_slabs = [&](double x) {
    if (model.slab) MPI_Allreduce(MPI_IN_PLACE, &x, 1, MPI_DOUBLE, MPI_SUM, model.slab->comm());
    return x;
  };

  // 2. Initial state: this rank's columns (the serial run's values, transport/initial_condition.hpp)
  const InitialState start = initial_state(c, g, cal.packing.phi(c.real("initial.large_fraction")), own);
  dir.log("initial state: " + start.source);
  {
    // The base flow and the pressure scale use initial.large_fraction: it should be the start's.
    double m = 0;
    for (double x : start.c.v) m += x / static_cast<double>(g.size());
    m = sum_over_slabs(m);
    if (std::fabs(m - c.real("initial.large_fraction")) > 0.01) {
      const std::string w = "the initial state's mean c = " + std::to_string(m) + " differs from initial.large_fraction = " +
                            std::to_string(c.real("initial.large_fraction")) + " (used by the base flow)";
      dir.log("warning: " + w);
      if (dir.writes()) std::cerr << "granrt continuum: warning: " << w << "\n";
    }
  }
  double t = start.t0, dt_hint = 0.0;
  std::vector<double> c0 = start.c.v;
  TimeSeries series(kTimeSeriesColumns);
  diag::SpaceTime spacetime(g.W);
  long steps_before = 0, solves_before = 0, iters_before = 0;
  if (!opt.restart.empty()) {
    H5File ck = open_checkpoint(opt.restart, c, "continuum");
    // This rank's columns only: the checkpoint holds the whole field, written on any number of ranks.
    if (!ck.exists("/state/c") || ck.dims("/state/c") != std::vector<size_t>{g.size()})
      throw InputError("--restart: checkpoint grid does not match the case grid");
    c0 = ck.read_columns("/state/c", own);
    t = ck.read_double_attribute("/", "time");
    dt_hint = ck.read_double_attribute("/state", "dt");
    steps_before = static_cast<long>(ck.read_double_attribute("/state", "steps"));
    solves_before = static_cast<long>(ck.read_double_attribute("/state", "stokes_solves"));
    iters_before = static_cast<long>(ck.read_double_attribute("/state", "stokes_iterations"));
    series = TimeSeries::from_csv(ck.read_text("/series/csv"));
    if (ck.exists("/spacetime/c_bar")) {
      std::vector<size_t> dims;
      auto flat = ck.read("/spacetime/c_bar", &dims);
      auto st = ck.read("/spacetime/t");
      for (size_t r = 0; r < dims[0]; ++r)
        spacetime.add(st[r], std::vector<double>(flat.begin() + static_cast<long>(r * dims[1]),
                                                 flat.begin() + static_cast<long>((r + 1) * dims[1])));
    }
    dir.log("restarted from " + opt.restart + " at t = " + std::to_string(t) + " s");
    if (!quiet) std::cout << "[continuum] restart from " << opt.restart << " at t = " << t << " s\n";
  }

  // 5. Integrator (re-created at each checkpoint so that a restart replays it exactly) ----
  // cstart: the whole field, or (local) this process's part of the state (ImexIntegrator::state()):
  // with a distributed transport c0 is this rank's columns (the initial state's or the checkpoint's).
  auto make_integrator = [&](double t0, const std::vector<double>& cstart, double dt0, bool local = false) {
    ImexOptions o = imex_opt;
    o.initial_dt = dt0;
    auto integ = std::make_unique<ImexIntegrator>(pb, o);
    if (local)
      integ->initialize_local(t0, cstart);
    else
      integ->initialize(t0, cstart);
    return integ;
  };
  auto integ = make_integrator(t, c0, dt_hint, static_cast<bool>(model.slab));
  const double volume0 = sum_over_slabs(integ->transport().large_volume(start.c.v));

  // 6. Output loop: an output every run.output_interval, checkpoints, interrupts (run_loop.hpp) --
  RunOutput out(dir, c, g, "continuum");
  Checkpointer ckpt(dir, c, "continuum");
  const double t_end = c.real("run.t_end");
  RunLoop loop({.label = "continuum", .rate_unit = "steps/s", .quiet = quiet, .wall = wall, .on_all_ranks = on_all_ranks},
               RunLoop::Schedule::from_case(c), dir, ckpt);
  long steps_done = steps_before, integ_steps_base = 0;
  IntegratorStats earlier;  // of the integrators before the last re-creation (GMRES work, for the log)
  // The whole last good state, on the output rank: what it writes alone when it fails alone (the
  // other ranks then wait in a collective call and cannot write their columns; driver.failed).
  std::vector<double> last_good = model.slab ? integ->output_state() : c0;
  double last_good_t = t;
  const double fraction = c.real("diagnostics.final_window");
  double surf_corr_sum = 0, surf_amp_sum = 0, surf_dip_sum = 0;
  int surf_n = 0;
  double flux_sum[3] = {0, 0, 0};  // advective, segregation, diffusive Q over the final window
  int flux_n = 0;
  const double onset_threshold = c.real("diagnostics.onset_threshold");
  std::optional<diag::RollReport> last_rolls;  // of the last recorded flow, for the summary
  bool bands_onset_seen = false;                // see counted_bands (a restart rebuilds it from the diagram)
  for (const auto& row : spacetime.rows()) bands_onset_seen = bands_onset_seen || diag::lateral_rms(row) >= onset_threshold;

  // cc: the columns `part` of the state; comm: write collectively over it (every rank its own
  // columns), MPI_COMM_NULL: the output rank alone writes the whole state.
  auto write_checkpoint = [&](double tc, const std::vector<double>& cc, const ColumnBlock& part, MPI_Comm comm,
                              double dt_last) {
    const std::string path = ckpt.write(tc, steps_done, [&](H5File& f) {
      f.write_columns("/state/c", cc, part, {g.size()});
      f.write_attribute("/state", "dt", dt_last);
      f.write_attribute("/state", "steps", static_cast<double>(steps_done));
      f.write_attribute("/state", "stokes_solves", static_cast<double>(solves_before + flow.stats().solves));
      f.write_attribute("/state", "stokes_iterations", static_cast<double>(iters_before + flow.stats().iterations));
      f.write_text("/series/csv", series.csv());  // the output rank's (the others hold no series)
      if (f.rank0_decides(!spacetime.rows().empty())) {
        f.write("/spacetime/t", spacetime.times(), {spacetime.times().size()});
        f.write("/spacetime/c_bar", spacetime.flat(), {spacetime.rows().size(), spacetime.nx()});
      }
    }, comm);
    dir.log("checkpoint " + path + " at t = " + std::to_string(tc) + " s");
  };

  // The recorded state on this process's own columns (the whole grid in one process or with a
  // replicated transport), with its flow (collective when distributed): the cell fields of the
  // snapshot and the pieces the diagnostics reduce (drivers/output_diagnostics.hpp).
  const diag::Grid own_grid = [&] {
    diag::Grid b = g;
    if (own.is_whole()) return b;  // g itself (its W, not dx nx)
    b.nx = own.columns;
    b.W = g.dx() * own.columns;
    return b;
  }();
  auto own_columns_state = [&](double tr) {
    OwnColumnsState s;
    s.has_base_flow = flow.has_base_flow();
    const std::vector<double>& cc = integ->state();
    // The flux balance's closures first, in a scope of their own: their face arrays are freed
    // before the cell fields are made (a lower peak of memory at outputs).
    if (model.slab) {
      flow.output_flow(cc);
      {
        // The closures of the extended grid, as the transport's.
        const diag::Grid& ge = model.slab->extended_grid();
        TransportCoefficients coeff;
        coeff.resize(ge);
        pb.coefficients(flow.output_state_extended(), tr, coeff);
        s.flux = flux_row_sums(ge, flow.output_state_extended(), flow.output_face_velocity(), coeff, model.slab->ghost(),
                               own.columns);
      }
      OwnColumnsOutput mine;
      flow.own_columns_output(mine);
      s.u.v = std::move(mine.u_centre);
      s.w.v = std::move(mine.w_centre);
      s.v.v = std::move(mine.v);
      s.eta.v = std::move(mine.eta);
      s.top_normal_stress = std::move(mine.top_normal_stress);
    } else {
      FaceVelocity uw(g);
      flow.solve(cc, uw);
      {
        TransportCoefficients coeff;
        coeff.resize(g);
        (*model.closures)(cc, tr, coeff);
        s.flux = flux_row_sums(g, cc, uw, coeff, 0, g.nx);
      }
      flow.last_flow().centre_velocity(s.u.v, s.w.v);
      s.eta.v = flow.viscosity();
      s.v.v = flow.has_base_flow() ? flow.base_state().v : std::vector<double>(cc.size(), 0.0);
      s.top_normal_stress = top_normal_stress(flow.last_flow(), flow.viscosity());
    }
    s.c.v = cc;
    for (diag::Field* f : {&s.c, &s.phi, &s.rho, &s.rho_star, &s.u, &s.w, &s.v, &s.eta}) f->grid = own_grid;
    flow.density(s.c.v, s.rho.v);
    s.phi.v.resize(cc.size());
    s.rho_star.v.resize(cc.size());
    for (size_t j = 0; j < cc.size(); ++j) {
      s.phi.v[j] = cal.packing.phi(cc[j]);
      s.rho_star.v[j] = s.rho.v[j] / mat.rho_small;
    }
    s.large_volume = integ->transport().large_volume(cc);
    return s;
  };


  // The time-series row of a recorded state's diagnostics (the output rank's), and the sums over
  // the final window of the summary.
  auto add_output_row = [&](double tr, const OutputDiagnostics& d) {
    const bool in_final_window = tr >= t_end - fraction * t_end - 1e-12;
    if (in_final_window) {
      flux_sum[0] += d.flux.advective_m2_s;
      flux_sum[1] += d.flux.segregation_m2_s;
      flux_sum[2] += d.flux.diffusive_m2_s;
      ++flux_n;
    }
    last_rolls = d.rolls;
    const auto bands = diag::counted_bands(d.c_bar, g.W, onset_threshold, bands_onset_seen);
    if (d.surface.defined && in_final_window) {
      surf_corr_sum += d.surface.correlation;
      surf_amp_sum += d.surface.rms_m;
      surf_dip_sum += d.surface.band_dip_m;
      ++surf_n;
    }
    const auto st = integ->stats();
    add_named_row(series, {{"t", tr},
                           {"si", d.si},
                           {"lateral_rms", d.lateral_rms},
                           {"vrms", d.vrms},
                           {"max_transverse_speed", d.max_speed},
                           {"mean_downslope_speed", d.mean_downslope_speed},
                           {"c_min", d.c_min},
                           {"c_max", d.c_max},
                           {"large_volume_rel_error", (d.large_volume - volume0) / volume0},
                           {"surface_deflection_rms", d.surface.rms_m},
                           {"roll_count", static_cast<double>(d.rolls.count())},
                           {"roll_strength_max_m2_s", d.rolls.max_strength_m2_s},
                           {"band_count", static_cast<double>(bands.size())},
                           {"flux_convective_m2_s", d.flux.advective_m2_s},
                           {"flux_segregation_m2_s", d.flux.segregation_m2_s},
                           {"flux_diffusive_m2_s", d.flux.diffusive_m2_s},
                           {"convective_fraction", d.flux.convective_fraction()},
                           {"dt", st.last_dt},
                           {"steps", static_cast<double>(steps_done)},
                           {"stokes_solves", static_cast<double>(solves_before + flow.stats().solves)},
                           {"stokes_iterations", static_cast<double>(iters_before + flow.stats().iterations)},
                           {"wall_s", wall()}});
    spacetime.add(tr, d.c_bar);
  };

  // A recorded state (the integrator's, at tr): its flow on every rank (collective), the
  // diagnostics reduced to the output rank, which writes the series, and the snapshot (written
  // collectively with a distributed transport, each rank its own columns; else by the output rank).
  auto record = [&](double tr, bool snapshot) {
    if (!model.slab && !dir.writes()) {
      // A replicated transport: the Stokes solve is collective, the rest the output rank's.
      FaceVelocity uw(g);
      flow.solve(integ->state(), uw);
      return;
    }
    const OwnColumnsState s = own_columns_state(tr);
    if (dir.writes()) fault_point("run.output");
    const OutputDiagnostics d = output_diagnostics(s, g, model.slab.get(), mat.g_normal());
    if (dir.writes()) add_output_row(tr, d);
    if (snapshot && model.slab)
      out.write_field_columns(tr,
                              {{"c", &s.c.v}, {"phi", &s.phi.v}, {"rho_star", &s.rho_star.v}, {"u", &s.u.v},
                               {"w", &s.w.v}, {"v", &s.v.v}, {"eta", &s.eta.v}},
                              own, writers, {{"surface_height", &d.surface_height}});
    else if (snapshot)
      out.write_fields(tr, {{"c", &s.c}, {"phi", &s.phi}, {"rho_star", &s.rho_star}, {"u", &s.u}, {"w", &s.w},
                            {"v", &s.v}, {"eta", &s.eta}},
                       {{"surface_height", &d.surface_height}});
    if (dir.writes()) out.update(series, spacetime);
  };

  // A checkpoint of the integrator's state at t: written collectively from the slabs when the
  // transport is distributed, else by the output rank from the whole state.
  auto write_state_checkpoint = [&](double dt_last) {
    if (model.slab)
      write_checkpoint(t, integ->state(), own, writers, dt_last);
    else
      write_checkpoint(t, last_good, ColumnBlock::whole(g.nz, g.nx), MPI_COMM_NULL, dt_last);
  };

  RunLoop::Driver driver;
  driver.now = [&] { return t; };
  driver.advance = [&](double t_next) {
    integ->advance(t_next);
    t = integ->time();
    const auto st = integ->stats();
    steps_done += st.steps - integ_steps_base;
    integ_steps_base = st.steps;
    // The whole state on the output rank for a failure there alone (gathered from the slabs when
    // the transport is distributed; every rank writes its own cells, integ->state(), of the
    // snapshots and checkpoints, and of the checkpoint of a failure common to all ranks).
    last_good = integ->output_state();
    last_good_t = t;
    return true;
  };
  driver.output = [&](bool snapshot) { record(t, snapshot); };
  driver.checkpoint = [&] {
    const double dt_last = integ->stats().last_dt;
    write_state_checkpoint(dt_last);
    // Restart point: the continuous run re-initialises the integrator exactly as a
    // restarted run does (same state, time and first step, a fresh Stokes solver state), so
    // both are identical.
    flow.reset();
    earlier.linear_iters += integ->stats().linear_iters;
    earlier.prec_solves += integ->stats().prec_solves;
    integ = make_integrator(t, integ->state(), dt_last, true);
    integ_steps_base = 0;
  };
  driver.failed = [&](const RunError& e) {
    // Distributed: first whether every rank failed (collective_failure.hpp). Keep the last good
    // state: written collectively, each rank its own columns, when every rank failed (all take
    // part; integ->state() is the state of the last completed advance, last_good_t); else by the
    // output rank alone, whole, since the other ranks are blocked. Then the time series and a
    // summary marked failed, and fail together, or abort the job.
    const bool together = !failure || failure->every_rank_failed();
    const bool collective = together && model.slab;
    bool written = true;
    if (collective) {
      try {
        write_checkpoint(last_good_t, integ->state(), own, writers, 0.0);
      } catch (const RunError& w) {
        // The ranks agree on a failed collective write (h5_file.hpp): all get here alike.
        written = false;
        dir.log("the checkpoint of the last good state could not be written: " + std::string(w.what()));
      }
    } else if (dir.writes()) {
      write_checkpoint(last_good_t, last_good, ColumnBlock::whole(g.nz, g.nx), MPI_COMM_NULL, 0.0);
    }
    if (dir.writes()) {
      diag::SummaryInputs si{"continuum", &c, &series, &spacetime, wall(), false};
      Json s = diag::build_summary(si);
      s["failed"] = std::string(e.what());
      s["failure_checkpoint"]["path"] = written ? Json(ckpt.last_path()) : Json(nullptr);
      s["failure_checkpoint"]["collective"] = collective;
      out.finish(s, false);
    }
    const std::string where = !written                 ? std::string(", its checkpoint not written")
                              : dir.writes()             ? " written to " + ckpt.last_path()
                              : ckpt.last_path().empty() ? std::string(", no checkpoint yet")
                                                         : ", last checkpoint " + ckpt.last_path();
    const std::string what =
        std::string(e.what()) + " (last good state at t = " + std::to_string(last_good_t) + " s" + where + ")";
    if (!together) failure->abort_job(what);
    throw RunError(what);
  };
  driver.work = [&] { return static_cast<double>(steps_done); };
  driver.status = [&] {
    return "SI " + std::to_string(series.column("si").back()).substr(0, 6) + "  A " +
           std::to_string(series.column("lateral_rms").back()).substr(0, 6);
  };
  // 7. Final checkpoint, summary and figures (the output rank; the other ranks hold no time series)
  driver.finish = [&](bool interrupted) -> std::string {
    write_state_checkpoint(integ->stats().last_dt);
    // What each rank held: its transport's cells (its slab's, or the whole grid when replicated),
    // its initial state's, and the values it received in gathers of the slabs (the output rank's:
    // the per-column pieces and the ranks' roll records at outputs, the last good state at each advance).
    std::vector<long> held(static_cast<size_t>(launch.world_size)), initial(held.size()), gathered(held.size());
    if (distributed) {
      long mine[3] = {integ->local_length(), static_cast<long>(start.c.v.size()),
                      model.slab ? static_cast<long>(model.slab->gathered_values()) : 0L};
      std::vector<long> all(3 * held.size());
      MPI_Allgather(mine, 3, MPI_LONG, all.data(), 3, MPI_LONG, MPI_COMM_WORLD);
      for (size_t r = 0; r < held.size(); ++r) {
        held[r] = all[3 * r];
        initial[r] = all[3 * r + 1];
        gathered[r] = all[3 * r + 2];
      }
    }
    if (!dir.writes()) return "";
    diag::SummaryInputs si{"continuum", &c, &series, &spacetime, wall(), interrupted};
    Json s = diag::build_summary(si);
    s["calibration"] = cal.describe();
    s["mpi_ranks"] = launch.world_size;
    if (distributed) {
      auto per_rank = [](const std::vector<long>& v) {
        Json a = Json::array();
        for (long n : v) a.push_back(static_cast<double>(n));
        return a;
      };
      s["transport"]["distributed"] = static_cast<bool>(model.slab);
      s["transport"]["cells_per_rank"] = per_rank(held);
      s["transport"]["initial_state_cells_per_rank"] = per_rank(initial);
      s["transport"]["gathered_values_per_rank"] = per_rank(gathered);
    }
    {
      Json w = Json::array();
      for (const auto& x : extrapolation) w.push_back(x);
      s["calibration_extrapolation"] = w;
    }
    s["grid"]["nx"] = g.nx;
    s["grid"]["nz"] = g.nz;
    s["coupling"] = c.str("continuum.coupling");
    s["base_flow"] = need_base ? base->name() : std::string("none");
    if (need_base) s["I_theta"] = flow.base_state().I;
    if (const auto* full = dynamic_cast<const FullBaseFlow*>(base.get())) {
      const FullBaseFlowReport r = full->report();
      s["base_solver"]["solves"] = r.solves;
      s["base_solver"]["cached"] = r.cached;
      s["base_solver"]["mean_newton_iterations"] = static_cast<double>(r.total_newton_iterations) / std::max(1L, r.solves);
      s["base_solver"]["seconds"] = r.total_seconds;
    }
    s["integrator"]["steps"] = steps_done;
    s["stokes"]["solver"] = flow.solver().last_report().method;
    s["stokes"]["solves"] = solves_before + flow.stats().solves;
    const double ns = static_cast<double>(std::max<long>(1, flow.stats().solves));
    s["stokes"]["mean_iterations"] = static_cast<double>(flow.stats().iterations) / ns;
    s["stokes"]["mean_solve_s"] = flow.stats().seconds / ns;
    s["mass"]["large_volume_rel_error_final"] = series.column("large_volume_rel_error").back();
    {
      auto cmax = series.column("c_max");
      s["bounds"]["c_max"] = *std::max_element(cmax.begin(), cmax.end());
      auto cmin = series.column("c_min");
      s["bounds"]["c_min"] = *std::min_element(cmin.begin(), cmin.end());
    }
    s["surface_deflection"]["rms_final_m"] = surf_n ? Json(surf_amp_sum / surf_n) : Json(nullptr);
    s["surface_deflection"]["corr_with_c_bar"] = surf_n ? Json(surf_corr_sum / surf_n) : Json(nullptr);
    s["surface_deflection"]["band_dip_final_m"] = surf_n ? Json(surf_dip_sum / surf_n) : Json(nullptr);
    // The flux balance of large grains over the final window (transport/flux_balance.hpp).
    s["flux_balance"]["convective_final_m2_s"] = flux_n ? Json(flux_sum[0] / flux_n) : Json(nullptr);
    s["flux_balance"]["segregation_final_m2_s"] = flux_n ? Json(flux_sum[1] / flux_n) : Json(nullptr);
    s["flux_balance"]["diffusive_final_m2_s"] = flux_n ? Json(flux_sum[2] / flux_n) : Json(nullptr);
    s["flux_balance"]["convective_fraction_final"] =
        flux_n && flux_sum[1] != 0 ? Json(-flux_sum[0] / flux_sum[1]) : Json(nullptr);
    add_roll_summary(s, last_rolls);
    out.finish(s);
    dir.log("transport: " + std::to_string(steps_done - steps_before) + " steps, " +
            std::to_string(earlier.linear_iters + integ->stats().linear_iters) + " GMRES iterations and " +
            std::to_string(earlier.prec_solves + integ->stats().prec_solves) +
            " preconditioner solves in the implicit stages");
    dir.log("finished at t = " + std::to_string(t) + " s after " + std::to_string(wall()) + " s wall");
    return std::to_string(steps_done) + " steps, " + std::to_string(flow.stats().solves) + " Stokes solves";
  };
  return loop.run(driver, opt.restart.empty());
}

}  // namespace

int run_continuum(const Case& c, const RunOptions& opt) {
  if (launch_info().world_size == 1) return run_continuum_on_ranks(c, opt, nullptr);
  // A rank that fails while the others wait in a collective call would hang the job: every
  // failure is agreed on first, and one that is not common to all ranks aborts the job.
  PetscSession::ensure_initialized();
  CollectiveFailure failure(MPI_COMM_WORLD);
  try {
    return run_continuum_on_ranks(c, opt, &failure);
  } catch (const std::exception& e) {
    if (!failure.every_rank_failed()) failure.abort_job(e.what());
    throw;
  }
}

}  // namespace granrt::continuum
