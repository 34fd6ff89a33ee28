// ARKODE ARKStep IMEX integration of the concentration equation (see transport/imex_integrator.hpp).
#include "granrt/continuum/transport/imex_integrator.hpp"

#include <arkode/arkode_arkstep.h>
#include <nvector/nvector_parallel.h>
#include <nvector/nvector_serial.h>
#include <sunlinsol/sunlinsol_spgmr.h>

#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "granrt/case.hpp"
#include "granrt/continuum/transport/diffusion_preconditioner.hpp"
#include "granrt/errors.hpp"

namespace granrt::continuum {

ImexOptions ImexOptions::from_case(const Case& c) {
  ImexOptions o;
  o.rtol = c.real("continuum.rtol");
  o.atol = c.real("continuum.atol");
  o.max_dt = c.real("continuum.max_dt");
  o.min_dt = c.real("continuum.min_dt");
  if (o.min_dt > o.max_dt)
    throw InputError("continuum.min_dt = " + std::to_string(o.min_dt) + " s exceeds continuum.max_dt = " +
                     std::to_string(o.max_dt) + " s");
  return o;
}

struct ImexIntegrator::Impl {
  ImexIntegrator* self;
  SUNContext ctx = nullptr;
  N_Vector y = nullptr;
  long n_local = 0;  // length of this process's part of y
  void* mem = nullptr;
  SUNLinearSolver ls = nullptr;
  DiffusionPreconditioner prec;
  TransportCoefficients coef_e, coef_i, coef_p;
  std::vector<double> ce, ci, cp, out, src;  // scratch copies of the state and RHS
  std::exception_ptr error;
  std::string reason;     // last recoverable problem seen by a callback
  bool cfl_collapse = false;  // the explicit CFL limit fell below min_dt
  long velocity_evals = 0;
  bool velocity_valid = false;

  explicit Impl(ImexIntegrator* s) : self(s), prec(make_preconditioner(s->pb_)) {}

  static DiffusionPreconditioner make_preconditioner(const TransportProblem& pb) {
    if (!pb.slab) return DiffusionPreconditioner(pb.grid);
    return DiffusionPreconditioner(pb.slab);
  }
  const ColumnSlab* slab() const { return self->pb_.slab.get(); }
  /// The operator of the cells the callbacks work on: the whole grid, or the slab's extended grid.
  const TransportOperator& op() const { return self->slab_op_ ? *self->slab_op_ : self->op_; }
  /// True on every rank if `local` is true on every rank (callbacks must fail alike everywhere,
  /// or ARKODE would take different paths on different ranks).
  bool on_all_ranks(bool local) const {
    if (!slab()) return local;
    int v = local ? 1 : 0;
    MPI_Allreduce(MPI_IN_PLACE, &v, 1, MPI_INT, MPI_MIN, slab()->comm());
    return v != 0;
  }
  /// An RHS on the working cells -> the N_Vector (the owned columns when distributed).
  void store(const std::vector<double>& rate, N_Vector v) const {
    if (slab())
      slab()->restrict_to_owned(rate, slab()->grid().nz, N_VGetArrayPointer(v));
    else
      std::copy(rate.begin(), rate.end(), N_VGetArrayPointer(v));
  }
  /// The explicit CFL bound of the current velocity and segregation rate over all ranks.
  double stable_dt(double cfl) const {
    const ImexIntegrator& s = *self;
    if (!slab()) return op().explicit_stable_dt(s.uw_, coef_e.segregation_rate(), cfl, s.pb_.rate_weight);
    double h = op().explicit_stable_dt(s.uw_, coef_e.segregation_rate(), cfl, {}, slab()->ghost(), slab()->columns());
    MPI_Allreduce(MPI_IN_PLACE, &h, 1, MPI_DOUBLE, MPI_MIN, slab()->comm());
    return h;
  }
  ~Impl() {
    if (mem) ARKStepFree(&mem);
    if (ls) SUNLinSolFree(ls);
    if (y) N_VDestroy(y);
    if (ctx) SUNContext_Free(&ctx);
  }

  static Impl* of(void* user) { return static_cast<Impl*>(user); }

  /// rate *= omega per cell (the problem's rate weight; nothing when it has none).
  void weigh(std::vector<double>& rate) const {
    const auto& w = self->pb_.rate_weight;
    if (w.empty()) return;
    for (size_t j = 0; j < rate.size(); ++j) rate[j] *= w[j];
  }

  /// Copy an N_Vector into `dst` (distributed: the extended grid, ghost columns from the
  /// neighbours); false on every rank (and a reason) if some rank holds a non-finite value.
  bool load(N_Vector v, std::vector<double>& dst, double t) {
    const double* p = N_VGetArrayPointer(v);
    const size_t n = slab() ? slab()->owned_cells() : self->pb_.grid.size();
    const int nx = slab() ? slab()->columns() : self->pb_.grid.nx, i0 = slab() ? slab()->first() : 0;
    bool finite = true;
    for (size_t j = 0; j < n && finite; ++j)
      if (!std::isfinite(p[j])) {
        std::ostringstream os;
        os << "non-finite concentration " << p[j] << " in cell (i = " << i0 + static_cast<long>(j % nx)
           << ", k = " << j / nx << ") at t = " << t << " s";
        reason = os.str();
        finite = false;
      }
    if (!on_all_ranks(finite)) {
      if (finite) reason = "non-finite concentration on another rank at t = " + std::to_string(t) + " s";
      return false;
    }
    if (slab())
      slab()->extend(p, slab()->grid().nz, dst);
    else
      dst.assign(p, p + n);
    return true;
  }

  static int fe(realtype t, N_Vector yv, N_Vector ydot, void* user) {
    Impl* im = of(user);
    ImexIntegrator& s = *im->self;
    try {
      if (!im->load(yv, im->ce, t)) return 1;  // recoverable: ARKODE retries with a smaller step
      if (s.pb_.velocity && (s.opt_.coupling == VelocityCoupling::every_rhs || !im->velocity_valid)) {
        s.pb_.velocity(im->ce, t, s.uw_);
        ++im->velocity_evals;
        im->velocity_valid = true;
      }
      s.pb_.coefficients(im->ce, t, im->coef_e);
      im->op().explicit_rhs(im->ce, s.uw_, im->coef_e.ws, im->out);
      if (s.pb_.source) {
        im->src.assign(im->out.size(), 0.0);
        s.pb_.source(t, im->src);
        for (size_t j = 0; j < im->out.size(); ++j) im->out[j] += im->src[j];
      }
      im->weigh(im->out);
      im->store(im->out, ydot);
      const double* rate = N_VGetArrayPointer(ydot);
      bool finite = true;
      for (long j = 0; j < im->n_local && finite; ++j)
        if (!std::isfinite(rate[j])) {
          // A finite c with a non-finite rate: the velocity or the coefficients are broken;
          // smaller steps cannot cure that, so the failure is unrecoverable.
          std::ostringstream os;
          os << "non-finite explicit rate (velocity or segregation coefficient) in cell " << j << " at t = " << t << " s";
          im->reason = os.str();
          finite = false;
        }
      return im->on_all_ranks(finite) ? 0 : -1;
    } catch (...) {
      im->error = std::current_exception();
      return -1;
    }
  }

  static int fi(realtype t, N_Vector yv, N_Vector ydot, void* user) {
    Impl* im = of(user);
    ImexIntegrator& s = *im->self;
    try {
      if (!im->load(yv, im->ci, t)) return 1;
      s.pb_.coefficients(im->ci, t, im->coef_i);
      im->op().diffusion_rhs(im->ci, im->coef_i.Dx, im->coef_i.Dz, im->out);
      im->weigh(im->out);
      im->store(im->out, ydot);
      return 0;
    } catch (...) {
      im->error = std::current_exception();
      return -1;
    }
  }

  // Explicit stability limit: h <= cfl / rate (ARKODE multiplies hstab by the CFL fraction).
  static int estab(N_Vector, realtype, realtype* hstab, void* user) {
    Impl* im = of(user);
    ImexIntegrator& s = *im->self;
    if (im->coef_e.ws.empty()) {
      *hstab = std::numeric_limits<double>::max();
      return 0;
    }
    const double h = im->stable_dt(1.0);
    *hstab = std::isfinite(h) ? h : std::numeric_limits<double>::max();
    if (s.opt_.cfl * h < s.opt_.min_dt) {
      std::ostringstream os;
      os << "explicit CFL limit " << s.opt_.cfl * h << " s (max transverse speed " << s.uw_.max_speed()
         << " m/s) is below continuum.min_dt = " << s.opt_.min_dt << " s";
      im->reason = os.str();
      im->cfl_collapse = true;
    }
    return 0;
  }

  static int psetup(realtype t, N_Vector yv, N_Vector, booleantype, booleantype* jcur, realtype, void* user) {
    Impl* im = of(user);
    ImexIntegrator& s = *im->self;
    try {
      if (!im->load(yv, im->cp, t)) return 1;
      s.pb_.coefficients(im->cp, t, im->coef_p);
      im->prec.setup(im->coef_p.Dx, im->coef_p.Dz, s.pb_.rate_weight);
      *jcur = SUNTRUE;
      return 0;
    } catch (...) {
      im->error = std::current_exception();
      return -1;
    }
  }

  static int psolve(realtype, N_Vector, N_Vector, N_Vector r, N_Vector z, realtype gamma, realtype, int, void* user) {
    Impl* im = of(user);
    im->prec.solve(N_VGetArrayPointer(r), N_VGetArrayPointer(z), gamma);
    return 0;
  }
};

static void check_flag(int flag, const char* call) {
  if (flag < 0) throw std::runtime_error(std::string("SUNDIALS call ") + call + " failed with flag " + std::to_string(flag));
}

ImexIntegrator::ImexIntegrator(TransportProblem problem, ImexOptions options)
    : pb_(std::move(problem)), opt_(options), op_(pb_.grid, pb_.limiter), uw_(pb_.grid) {
  if (pb_.slab) {
    if (pb_.source || !pb_.rate_weight.empty())
      throw std::logic_error("ImexIntegrator: the distributed transport has no source and no rate weight");
    if (pb_.slab->grid().nx != pb_.grid.nx || pb_.slab->grid().nz != pb_.grid.nz)
      throw std::logic_error("ImexIntegrator: the slab is not of the problem's grid");
    slab_op_.emplace(pb_.slab->extended_grid(), pb_.limiter);
  }
  if (!pb_.coefficients) throw std::logic_error("ImexIntegrator: TransportProblem.coefficients is required");
  if (!(opt_.rtol > 0.0) || !(opt_.atol > 0.0)) throw InputError("continuum.rtol and continuum.atol must be > 0");
  if (!(opt_.min_dt > 0.0) || !(opt_.max_dt >= opt_.min_dt))
    throw InputError("continuum time steps: need 0 < min_dt <= max_dt");
  if (!(opt_.cfl > 0.0 && opt_.cfl <= 0.5)) throw InputError("continuum transport: cfl must be in (0, 0.5]");
  if (!pb_.rate_weight.empty()) {
    if (pb_.rate_weight.size() != pb_.grid.size())
      throw std::logic_error("ImexIntegrator: rate_weight needs one value per cell");
    for (double w : pb_.rate_weight)
      if (!(w > 0.0) || !std::isfinite(w)) throw std::logic_error("ImexIntegrator: rate_weight must be finite and > 0");
  }
}

ImexIntegrator::~ImexIntegrator() = default;

void ImexIntegrator::initialize(double t0, const std::vector<double>& c0) {
  if (c0.size() != pb_.grid.size())
    throw InputError("continuum initial concentration: " + std::to_string(c0.size()) + " values for " +
                     std::to_string(pb_.grid.size()) + " cells");
  for (double x : c0)
    if (!std::isfinite(x)) throw InputError("continuum initial concentration holds a non-finite value");
  if (!pb_.slab) {
    initialize_local(t0, c0);
    return;
  }
  std::vector<double> own(pb_.slab->owned_cells());
  pb_.slab->scatter_from_whole(c0, pb_.grid.nz, own.data());
  initialize_local(t0, own);
}

void ImexIntegrator::initialize_local(double t0, const std::vector<double>& c_local) {
  const size_t n = pb_.slab ? pb_.slab->owned_cells() : pb_.grid.size();
  if (c_local.size() != n)
    throw std::logic_error("ImexIntegrator::initialize_local: " + std::to_string(c_local.size()) + " values for " +
                           std::to_string(n) + " cells of this process");
  impl_ = std::make_unique<Impl>(this);
  Impl& im = *impl_;
  t_ = t0;
  check_flag(SUNContext_Create(nullptr, &im.ctx), "SUNContext_Create");
  c_ = c_local;
  if (pb_.slab) {
    const ColumnSlab& sl = *pb_.slab;
    uw_ = FaceVelocity(sl.extended_grid());
    im.y = N_VNew_Parallel(sl.comm(), static_cast<sunindextype>(c_.size()), static_cast<sunindextype>(pb_.grid.size()),
                           im.ctx);
    if (!im.y) throw std::runtime_error("N_VNew_Parallel failed");
  } else {
    uw_ = FaceVelocity(pb_.grid);
    im.y = N_VNew_Serial(static_cast<sunindextype>(pb_.grid.size()), im.ctx);
    if (!im.y) throw std::runtime_error("N_VNew_Serial failed");
  }
  im.n_local = static_cast<long>(c_.size());
  std::copy(c_.begin(), c_.end(), N_VGetArrayPointer(im.y));

  im.mem = ARKStepCreate(Impl::fe, pb_.diffusion ? Impl::fi : nullptr, t0, im.y, im.ctx);
  if (!im.mem) throw std::runtime_error("ARKStepCreate failed");
  check_flag(ARKStepSetUserData(im.mem, &im), "ARKStepSetUserData");
  check_flag(ARKStepSStolerances(im.mem, opt_.rtol, opt_.atol), "ARKStepSStolerances");
  const bool a436 = opt_.method == ImexMethod::ark436;
  if (pb_.diffusion) {
    check_flag(ARKStepSetTableNum(im.mem, a436 ? ARKODE_ARK436L2SA_DIRK_6_3_4 : ARKODE_ARK324L2SA_DIRK_4_2_3,
                                  a436 ? ARKODE_ARK436L2SA_ERK_6_3_4 : ARKODE_ARK324L2SA_ERK_4_2_3),
               "ARKStepSetTableNum");
    im.ls = SUNLinSol_SPGMR(im.y, SUN_PREC_LEFT, opt_.gmres_max_krylov, im.ctx);
    if (!im.ls) throw std::runtime_error("SUNLinSol_SPGMR failed");
    check_flag(ARKStepSetLinearSolver(im.mem, im.ls, nullptr), "ARKStepSetLinearSolver");
    check_flag(ARKStepSetPreconditioner(im.mem, Impl::psetup, Impl::psolve), "ARKStepSetPreconditioner");
    if (!pb_.coefficients_depend_on_c) check_flag(ARKStepSetLinear(im.mem, 1), "ARKStepSetLinear");
  } else {
    // Explicit only: SSPRK(3,3) of Shu & Osher (SSP coefficient 1: bounded under the same
    // CFL as forward Euler), embedded Heun/SSPRK(2,2) (first two stages) for error control.
    realtype cE[3] = {0.0, 1.0, 0.5};
    realtype AE[9] = {0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.25, 0.25, 0.0};
    realtype bE[3] = {1.0 / 6.0, 1.0 / 6.0, 2.0 / 3.0};
    realtype dE[3] = {0.5, 0.5, 0.0};
    ARKodeButcherTable Be = ARKodeButcherTable_Create(3, 3, 2, cE, AE, bE, dE);
    if (!Be) throw std::runtime_error("ARKodeButcherTable_Create failed");
    const int flag = ARKStepSetTables(im.mem, 3, 2, nullptr, Be);
    ARKodeButcherTable_Free(Be);
    check_flag(flag, "ARKStepSetTables");
  }
  check_flag(ARKStepSetMaxNumSteps(im.mem, opt_.max_steps), "ARKStepSetMaxNumSteps");
  if (opt_.fixed_dt > 0.0) {
    check_flag(ARKStepSetFixedStep(im.mem, opt_.fixed_dt), "ARKStepSetFixedStep");
  } else {
    check_flag(ARKStepSetMaxStep(im.mem, opt_.max_dt), "ARKStepSetMaxStep");
    check_flag(ARKStepSetMinStep(im.mem, opt_.min_dt), "ARKStepSetMinStep");
    check_flag(ARKStepSetStabilityFn(im.mem, Impl::estab, &im), "ARKStepSetStabilityFn");
    check_flag(ARKStepSetCFLFraction(im.mem, opt_.cfl), "ARKStepSetCFLFraction");
    // First step: within the CFL limit of the initial state (ARKODE's estimate is error-based only).
    const std::vector<double>* cw = &c_;
    if (pb_.slab) {
      pb_.slab->extend(c_.data(), pb_.grid.nz, im.ce);
      cw = &im.ce;
    }
    pb_.coefficients(*cw, t0, im.coef_e);
    if (pb_.velocity) {
      pb_.velocity(*cw, t0, uw_);
      ++im.velocity_evals;
      im.velocity_valid = true;
    }
    double h0 = std::min(opt_.max_dt, im.stable_dt(opt_.cfl));
    if (opt_.initial_dt > 0.0) h0 = std::min(h0, opt_.initial_dt);
    if (std::isfinite(h0) && (opt_.initial_dt > 0.0 || h0 < opt_.max_dt))
      check_flag(ARKStepSetInitStep(im.mem, std::max(h0, opt_.min_dt)), "ARKStepSetInitStep");
  }
  // Silence ARKODE's stderr messages: failures are reported as RunError with the reason.
  check_flag(ARKStepSetErrHandlerFn(im.mem, [](int, const char*, const char*, char*, void*) {}, nullptr),
             "ARKStepSetErrHandlerFn");
}

void ImexIntegrator::advance(double t_out) {
  if (!impl_) throw std::logic_error("ImexIntegrator::advance before initialize");
  Impl& im = *impl_;
  if (t_out <= t_) return;
  check_flag(ARKStepSetStopTime(im.mem, t_out), "ARKStepSetStopTime");
  // The first step after a stop time can be a short remainder that ARKODE carries over
  // from the clipped previous step: it is not a collapse (found by the stability maps:
  // 4 of 651 points failed with a 2e-11 s first step). ARKStepSetMinStep still guards it.
  bool first_step = true;
  while (t_ < t_out) {
    realtype tret = t_;
    im.reason.clear();
    const int flag = ARKStepEvolve(im.mem, t_out, im.y, &tret, ARK_ONE_STEP);
    if (im.error) {
      std::exception_ptr e = im.error;
      im.error = nullptr;
      try {
        std::rethrow_exception(e);
      } catch (const InputError&) {
        throw;
      } catch (const std::exception& ex) {
        std::ostringstream os;
        os << "continuum transport failed at t = " << t_ << " s: " << ex.what();
        throw RunError(os.str());
      }
    }
    double h = 0.0;
    ARKStepGetLastStep(im.mem, &h);
    if (flag < 0) {
      double tcur = t_;
      ARKStepGetCurrentTime(im.mem, &tcur);
      std::ostringstream os;
      os << "continuum transport failed at t = " << tcur << " s (last step " << h << " s, continuum.min_dt = "
         << opt_.min_dt << " s): " << ARKStepGetReturnFlagName(flag);
      if (flag == ARK_ERR_FAILURE || flag == ARK_CONV_FAILURE)
        os << " (the step collapsed: error test or nonlinear solve failing at the smallest allowed step)";
      if (!im.reason.empty()) os << "; " << im.reason;
      throw RunError(os.str());
    }
    if (im.cfl_collapse) {
      std::ostringstream os;
      os << "continuum time step collapsed at t = " << tret << " s: " << im.reason;
      throw RunError(os.str());
    }
    t_ = tret;
    const bool final_step = std::fabs(t_ - t_out) <= 1e-12 * std::max(1.0, std::fabs(t_out));
    if (opt_.fixed_dt <= 0.0 && h < opt_.min_dt * (1.0 - 1e-12) && !final_step && !first_step) {
      std::ostringstream os;
      os << "continuum time step collapsed to " << h << " s < continuum.min_dt = " << opt_.min_dt << " s at t = " << t_
         << " s";
      if (!im.reason.empty()) os << "; " << im.reason;
      throw RunError(os.str());
    }
    if (final_step) t_ = t_out;
    first_step = false;
    // Lagged coupling: the velocity of the accepted state is used during the next step.
    if (pb_.velocity && opt_.coupling == VelocityCoupling::per_step) {
      const double* p = N_VGetArrayPointer(im.y);
      std::vector<double> c;
      if (pb_.slab)
        pb_.slab->extend(p, pb_.grid.nz, c);
      else
        c.assign(p, p + pb_.grid.size());
      pb_.velocity(c, t_, uw_);
      ++im.velocity_evals;
    }
  }
  const double* p = N_VGetArrayPointer(im.y);
  c_.assign(p, p + im.n_local);
}

std::vector<double> ImexIntegrator::whole_state() const {
  if (!pb_.slab) return c_;
  std::vector<double> whole;
  pb_.slab->gather(c_.data(), pb_.grid.nz, whole);
  return whole;
}

std::vector<double> ImexIntegrator::output_state() const {
  if (!pb_.slab) return c_;
  std::vector<double> whole;
  pb_.slab->gather_to_output_rank(c_.data(), pb_.grid.nz, whole);
  return whole;
}

long ImexIntegrator::local_length() const {
  return impl_ ? impl_->n_local : 0L;
}

IntegratorStats ImexIntegrator::stats() const {
  IntegratorStats s;
  if (!impl_) return s;
  void* m = impl_->mem;
  long v = 0, fe = 0, fi = 0;
  ARKStepGetNumSteps(m, &v); s.steps = v;
  ARKStepGetNumStepAttempts(m, &v); s.attempts = v;
  ARKStepGetNumErrTestFails(m, &v); s.error_test_fails = v;
  ARKStepGetNumRhsEvals(m, &fe, &fi); s.fe_evals = fe; s.fi_evals = fi;
  if (pb_.diffusion) {
    ARKStepGetNumNonlinSolvIters(m, &v); s.newton_iters = v;
    ARKStepGetNumLinIters(m, &v); s.linear_iters = v;
    ARKStepGetNumPrecSolves(m, &v); s.prec_solves = v;
  }
  s.velocity_evals = impl_->velocity_evals;
  double h = 0.0;
  ARKStepGetLastStep(m, &h);
  s.last_dt = h;
  return s;
}

}  // namespace granrt::continuum
