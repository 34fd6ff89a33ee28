// Full 2D mu(I) base flow: y-momentum balance with PETSc SNES (see base_flow/full_base_flow.hpp).
#include "granrt/continuum/base_flow/full_base_flow.hpp"

#include <petscsnes.h>

#include <array>
#include <chrono>
#include <cmath>
#include <mutex>
#include <sstream>

#include "granrt/continuum/stokes/petsc_handle.hpp"
#include "granrt/continuum/stokes/petsc_session.hpp"
#include "granrt/errors.hpp"

namespace granrt::continuum {

using petsc::check;
using petsc::OptionsScope;

// Named, not anonymous: the face types are members of FullBaseFlow::Impl (-Wsubobject-linkage in a unity build).
namespace full_base_flow_detail {

/// One cell's coefficient in a face gradient g = sum_t (cx_t, cz_t) v_{j_t}.
struct Term {
  int j = 0;
  double cx = 0.0, cz = 0.0;
};

/// A face carrying the y-momentum flux F = eta(|g|) g_n between cell a (left / below; -1 for the base
/// wall) and cell b (right / above).
struct Face {
  int a = -1, b = -1;
  bool normal_x = false;
  double inv_h = 0.0;  // 1/dx or 1/dz
  double p = 0.0;      // pressure on the face, Pa
  double K = 0.0;      // compliance: the inertial number on the face is I = G / K (K = <sqrt(p) / m>), 1/s
  double k_lo = 0.0, k_hi = 0.0;  // z-faces: <sqrt(p) / m> over the lower / upper half interval
  std::array<Term, 10> t{};
  int nt = 0;
  void add(int j, double cx, double cz) {
    for (int q = 0; q < nt; ++q)
      if (t[q].j == j) {
        t[q].cx += cx;
        t[q].cz += cz;
        return;
      }
    if (nt == static_cast<int>(t.size())) throw std::logic_error("FullBaseFlow: face stencil overflow");
    t[nt++] = Term{j, cx, cz};
  }
};

/// Mean of sqrt(p) over an interval on which p is linear from p1 to p2 (both >= 0), exactly:
/// (2/3) (p1^1.5 - p2^1.5) / (p1 - p2) = (2/3) (a^2 + a b + b^2) / (a + b), a = sqrt(p1), b = sqrt(p2).
double mean_sqrt(double p1, double p2) {
  const double a = std::sqrt(p1), b = std::sqrt(p2);
  return a + b > 0.0 ? (2.0 / 3.0) * (a * a + a * b + b * b) / (a + b) : 0.0;
}

}  // namespace full_base_flow_detail
using namespace full_base_flow_detail;

struct FullBaseFlow::Impl {
  diag::Grid grid;
  Material m;
  MuOfI rheology;
  Packing packing;
  double surface_layer;
  FullBaseFlowOptions opt;
  ColumnBaseFlow column;
  double gmin = 0.0, scale = 1.0, g_sin = 0.0;

  // PETSc
  petsc::Handle<PetscOptions, PetscOptionsDestroy> options;
  petsc::Handle<SNES, SNESDestroy> snes;
  petsc::Handle<Vec, VecDestroy> x, r;
  petsc::Handle<Mat, MatDestroy> J;

  // Problem data of the current compute()
  BaseFlowState col;            // column solution for the current c (p, rho, phi, initial guess)
  std::vector<double> mcell;    // d_bar sqrt(rho_p), cells
  std::vector<double> dbar_cell;  // d_bar, cells
  std::vector<double> force;    // rho g sin(theta) / scale, cells
  std::vector<Face> faces;      // nx nz z-faces (k = 0 is the base), then nx nz x-faces
  std::vector<std::array<std::pair<int, double>, 3>> vz_terms;  // cell dv/dz = sum coeff v_j
  std::vector<int> vz_nterms;
  std::vector<double> flux;     // F of each face at the last residual evaluation, Pa

  // Warm start and cache
  std::mutex mutex;  // compute() and the accessors are serialised
  std::vector<double> v_prev;
  std::vector<double> last_c;
  BaseFlowState cached;
  bool have_cache = false;
  FullBaseFlowReport rep;
  std::vector<double> tau_base;

  Impl(const diag::Grid& g, const Material& mat, const MuOfI& mu, const Packing& pk, double sl,
       FullBaseFlowOptions o)
      : grid(g), m(mat), rheology(mu), packing(pk), surface_layer(sl), opt(std::move(o)),
        column(g, mat, mu, pk, sl) {
    if (!(opt.gammadot_min_factor > 0.0) || !std::isfinite(opt.gammadot_min_factor))
      throw InputError("full base flow: gammadot_min_factor must be > 0");
    if (grid.nx < 1 || grid.nz < 1) throw InputError("full base flow: the grid needs nx, nz >= 1");
    gmin = opt.gammadot_min_factor * std::sqrt(m.gravity / m.d_small);
    g_sin = m.g_downslope();
    scale = m.rho_small * g_sin;  // residual unit: the weight per volume of the small phase
    const PetscInt n = static_cast<PetscInt>(grid.size());

    PetscSession::ensure_initialized();
    check(PetscOptionsCreate(options.out()), "PetscOptionsCreate");
    std::string user;
    for (const auto& a : opt.petsc_args) user += a + " ";
    check(PetscOptionsInsertString(options, user.c_str()), "PetscOptionsInsertString(petsc_args)");

    check(VecCreateSeq(PETSC_COMM_SELF, n, x.out()), "VecCreateSeq");
    check(VecDuplicate(x, r.out()), "VecDuplicate");
    check(MatCreateSeqAIJ(PETSC_COMM_SELF, n, n, 9, nullptr, J.out()), "MatCreateSeqAIJ");
    check(MatSetOption(J, MAT_NEW_NONZERO_ALLOCATION_ERR, PETSC_FALSE), "MatSetOption");

    check(SNESCreate(PETSC_COMM_SELF, snes.out()), "SNESCreate");
    check(SNESSetOptionsPrefix(snes, "base_"), "SNESSetOptionsPrefix");
    check(SNESSetType(snes, SNESNEWTONLS), "SNESSetType");
    check(SNESSetFunction(snes, r, &Impl::residual_cb, this), "SNESSetFunction");
    check(SNESSetJacobian(snes, J, J, &Impl::jacobian_cb, this), "SNESSetJacobian");
    check(SNESSetTolerances(snes, opt.atol * std::sqrt(static_cast<double>(n)), 1e-14, 1e-14, opt.max_iterations,
                            100 * opt.max_iterations),
          "SNESSetTolerances");
    KSP ksp;
    PC pc;
    check(SNESGetKSP(snes, &ksp), "SNESGetKSP");
    check(KSPSetType(ksp, KSPPREONLY), "KSPSetType(preonly)");
    check(KSPGetPC(ksp, &pc), "KSPGetPC");
    check(PCSetType(pc, PCLU), "PCSetType(lu)");
    OptionsScope scope(options);
    check(SNESSetFromOptions(snes), "SNESSetFromOptions");
  }

  int cell(int i, int k) const {
    const int nx = grid.nx;
    i = ((i % nx) + nx) % nx;
    return i + nx * k;
  }
  double pf(int i, int k) const { return col.p_face[static_cast<size_t>(i) + static_cast<size_t>(grid.nx) * k]; }

  /// Geometry- and c-dependent coefficients of every face (col must hold the column solution of c).
  void build(const std::vector<double>& c) {
    const int nx = grid.nx, nz = grid.nz;
    const double dx = grid.dx(), dz = grid.dz();
    const size_t nc = grid.size();
    mcell.resize(nc);
    force.resize(nc);
    for (size_t j = 0; j < nc; ++j) {
      mcell[j] = m.d_bar(c[j]) * std::sqrt(m.rho_p(c[j]));
      force[j] = col.rho[j] * g_sin / scale;
    }
    faces.assign(2 * nc, Face{});
    // z-faces: K = mean of sqrt(p) / m over the centre-to-centre interval (p linear in each half cell).
    for (int k = 0; k < nz; ++k)
      for (int i = 0; i < nx; ++i) {
        Face& f = faces[cell(i, k)];  // z-face at the bottom of cell (i, k)
        f.normal_x = false;
        f.inv_h = 1.0 / dz;
        f.b = cell(i, k);
        f.p = pf(i, k);
        f.k_hi = mean_sqrt(f.p, col.p[f.b]) / mcell[f.b];
        if (k == 0) {
          f.a = -1;
          f.k_lo = 0.0;
          f.K = f.k_hi;               // interval [0, dz/2]
          f.add(f.b, 0.0, 2.0 / dz);  // v = 0 on the wall: g_z = v_P / (dz/2), g_x = 0
        } else {
          f.a = cell(i, k - 1);
          f.k_lo = mean_sqrt(col.p[f.a], f.p) / mcell[f.a];
          f.K = 0.5 * (f.k_lo + f.k_hi);
          f.add(f.b, 0.0, 1.0 / dz);
          f.add(f.a, 0.0, -1.0 / dz);
          for (int kk : {k - 1, k}) {
            f.add(cell(i + 1, kk), 0.25 / dx, 0.0);
            f.add(cell(i - 1, kk), -0.25 / dx, 0.0);
          }
        }
      }
    // Cell dv/dz = (sqrt(p_c) / m_P) mean_f (g_z,f / K_f) over the cell's flux-carrying z-faces: the face
    // inertial numbers interpolated to the centre (exact for the column solution, I = I_theta).
    vz_terms.assign(nc, {});
    vz_nterms.assign(nc, 0);
    for (int k = 0; k < nz; ++k)
      for (int i = 0; i < nx; ++i) {
        const int j = cell(i, k);
        const double w = std::sqrt(col.p[j]) / mcell[j] / (k < nz - 1 ? 2.0 : 1.0);
        auto& tl = vz_terms[j];
        int& n = vz_nterms[j];
        auto add = [&](int jj, double cz) {
          for (int q = 0; q < n; ++q)
            if (tl[q].first == jj) {
              tl[q].second += cz;
              return;
            }
          tl[n++] = {jj, cz};
        };
        for (int kf : {k, k + 1}) {
          if (kf == nz) continue;  // the free surface carries no flux
          const Face& f = faces[cell(i, kf)];
          for (int q = 0; q < f.nt; ++q)
            if (f.t[q].cz != 0.0) add(f.t[q].j, w * f.t[q].cz / f.K);
        }
      }
    // x-faces: K = mean of the two cells' sqrt(p) / m (p is uniform along the path within each column).
    for (int k = 0; k < nz; ++k)
      for (int i = 0; i < nx; ++i) {
        Face& e = faces[nc + cell(i, k)];  // x-face at the left of cell (i, k)
        e.normal_x = true;
        e.inv_h = 1.0 / dx;
        e.a = cell(i - 1, k);
        e.b = cell(i, k);
        e.p = 0.5 * (col.p[e.a] + col.p[e.b]);
        e.K = 0.5 * (std::sqrt(col.p[e.a]) / mcell[e.a] + std::sqrt(col.p[e.b]) / mcell[e.b]);
        e.add(e.b, 1.0 / dx, 0.0);
        e.add(e.a, -1.0 / dx, 0.0);
        for (int jj : {e.a, e.b})
          for (int q = 0; q < vz_nterms[jj]; ++q) e.add(vz_terms[jj][q].first, 0.0, 0.5 * vz_terms[jj][q].second);
      }
    flux.assign(faces.size(), 0.0);
  }

  struct FaceState {
    double gx, gz, eta, deta_ds, F;
  };
  FaceState face_state(const Face& f, const double* v) const {
    FaceState s{};
    for (int q = 0; q < f.nt; ++q) {
      s.gx += f.t[q].cx * v[f.t[q].j];
      s.gz += f.t[q].cz * v[f.t[q].j];
    }
    const double G = std::sqrt(s.gx * s.gx + s.gz * s.gz + gmin * gmin);
    const double I = G / f.K;
    const double mu = rheology.mu(I);
    s.eta = mu * f.p / G;
    s.deta_ds = f.p * (rheology.dmu_dI(I) * I - mu) / (2.0 * G * G * G);
    s.F = s.eta * (f.normal_x ? s.gx : s.gz);
    return s;
  }

  void residual(const double* v, double* R) {
    const size_t nc = grid.size();
    for (size_t j = 0; j < nc; ++j) R[j] = force[j];
    for (size_t q = 0; q < faces.size(); ++q) {
      const Face& f = faces[q];
      const FaceState s = face_state(f, v);
      flux[q] = s.F;
      const double w = s.F * f.inv_h / scale;
      if (f.a >= 0) R[f.a] += w;
      R[f.b] -= w;
    }
  }

  PetscErrorCode jacobian(const double* v, Mat A) {
    PetscFunctionBeginUser;
    PetscCall(MatZeroEntries(A));
    std::array<PetscInt, 10> cols{};
    std::array<PetscScalar, 20> vals{};
    for (const Face& f : faces) {
      const FaceState s = face_state(f, v);
      const double gn = f.normal_x ? s.gx : s.gz;
      for (int q = 0; q < f.nt; ++q) {
        const Term& t = f.t[q];
        const double dF = s.eta * (f.normal_x ? t.cx : t.cz) + gn * s.deta_ds * 2.0 * (s.gx * t.cx + s.gz * t.cz);
        cols[q] = t.j;
        vals[q] = dF * f.inv_h / scale;
        vals[10 + q] = -vals[q];
      }
      const PetscInt nt = f.nt;
      if (f.a >= 0) {
        const PetscInt row = f.a;
        PetscCall(MatSetValues(A, 1, &row, nt, cols.data(), vals.data(), ADD_VALUES));
      }
      const PetscInt row = f.b;
      PetscCall(MatSetValues(A, 1, &row, nt, cols.data(), vals.data() + 10, ADD_VALUES));
    }
    PetscCall(MatAssemblyBegin(A, MAT_FINAL_ASSEMBLY));
    PetscCall(MatAssemblyEnd(A, MAT_FINAL_ASSEMBLY));
    PetscFunctionReturn(0);
  }

  static PetscErrorCode residual_cb(SNES, Vec X, Vec F, void* ctx) {
    PetscFunctionBeginUser;
    auto* self = static_cast<Impl*>(ctx);
    const PetscScalar* v;
    PetscScalar* R;
    PetscCall(VecGetArrayRead(X, &v));
    PetscCall(VecGetArray(F, &R));
    self->residual(v, R);
    PetscCall(VecRestoreArray(F, &R));
    PetscCall(VecRestoreArrayRead(X, &v));
    PetscFunctionReturn(0);
  }

  static PetscErrorCode jacobian_cb(SNES, Vec X, Mat A, Mat, void* ctx) {
    PetscFunctionBeginUser;
    auto* self = static_cast<Impl*>(ctx);
    const PetscScalar* v;
    PetscCall(VecGetArrayRead(X, &v));
    PetscCall(self->jacobian(v, A));
    PetscCall(VecRestoreArrayRead(X, &v));
    PetscFunctionReturn(0);
  }

  /// Newton from the initial guess v0. Returns false (and a reason) if SNES fails or v is not finite.
  bool solve(const std::vector<double>& v0, std::vector<double>& v, std::string& why) {
    const PetscInt n = static_cast<PetscInt>(grid.size());
    PetscScalar* a;
    check(VecGetArray(x, &a), "VecGetArray");
    for (PetscInt j = 0; j < n; ++j) a[j] = v0[j];
    check(VecRestoreArray(x, &a), "VecRestoreArray");
    {
      OptionsScope scope(options);
      check(SNESSolve(snes, nullptr, x), "SNESSolve(base flow)");
    }
    SNESConvergedReason reason;
    PetscInt its = 0;
    check(SNESGetConvergedReason(snes, &reason), "SNESGetConvergedReason");
    check(SNESGetIterationNumber(snes, &its), "SNESGetIterationNumber");
    rep.newton_iterations = static_cast<int>(its);
    rep.total_newton_iterations += its;
    ++rep.solves;
    const PetscScalar* b;
    check(VecGetArrayRead(x, &b), "VecGetArrayRead");
    v.assign(b, b + n);
    check(VecRestoreArrayRead(x, &b), "VecRestoreArrayRead");
    // Residual of the returned v (also refreshes the face fluxes for the outputs).
    std::vector<double> R(grid.size());
    residual(v.data(), R.data());
    double s2 = 0.0;
    bool finite = true;
    for (size_t j = 0; j < R.size(); ++j) {
      s2 += R[j] * R[j];
      finite = finite && std::isfinite(v[j]);
    }
    rep.residual = std::sqrt(s2 / static_cast<double>(R.size()));
    std::ostringstream os;
    os << SNESConvergedReasons[reason] << " after " << its << " Newton iterations, scaled residual "
       << rep.residual;
    why = os.str();
    if (!finite) why += ", non-finite velocity";
    return reason > 0 && finite && std::isfinite(rep.residual);
  }

  void fill(const std::vector<double>& v, BaseFlowState& out) const {
    const int nx = grid.nx, nz = grid.nz;
    const double dx = grid.dx(), dz = grid.dz(), gN = m.g_normal();
    const size_t nc = grid.size(), nf = nc + static_cast<size_t>(nx);
    out = col;  // grid, I = I_theta, rho, phi, p, p_face (lithostatic, column-wise)
    out.v = v;
    out.gammadot.assign(nc, 0.0);
    out.eta.assign(nc, 0.0);
    out.gammadot_face.assign(nf, 0.0);
    out.v_face.assign(nf, 0.0);
    std::vector<double> vz(nc), vx(nc);
    for (int k = 0; k < nz; ++k)
      for (int i = 0; i < nx; ++i) {
        const int j = cell(i, k);
        double s = 0.0;
        for (int q = 0; q < vz_nterms[j]; ++q) s += vz_terms[j][q].second * v[vz_terms[j][q].first];
        vz[j] = s;
        vx[j] = (v[cell(i + 1, k)] - v[cell(i - 1, k)]) / (2.0 * dx);
        const double gd = std::sqrt(vx[j] * vx[j] + vz[j] * vz[j]);
        out.gammadot[j] = gd;
        const double pc = col.p[j], G = std::sqrt(gd * gd + gmin * gmin);
        const double I = G * mcell[j] / std::sqrt(pc);
        const double p_min = col.rho[j] * gN * surface_layer * dbar_cell[j];  // as ColumnBaseFlow
        const double p_eff = std::sqrt(pc * pc + p_min * p_min);
        // mu(I) d_bar sqrt(rho_p p_eff) / I = mu(I) sqrt(p p_eff) / G
        out.eta[j] = rheology.mu(I) * std::sqrt(pc * p_eff) / G;
      }
    for (int k = 0; k < nz; ++k)
      for (int i = 0; i < nx; ++i) {
        const Face& f = faces[cell(i, k)];
        double gx = 0.0, gz = 0.0;
        for (int q = 0; q < f.nt; ++q) {
          gx += f.t[q].cx * v[f.t[q].j];
          gz += f.t[q].cz * v[f.t[q].j];
        }
        const size_t fi = static_cast<size_t>(i) + static_cast<size_t>(nx) * k;
        // Face inertial number I_f = |g| / K_f turned into the point value on the face, as the column
        // model's mean of the one-sided rates: gammadot_f = I_f sqrt(p_f) <1/m>.
        const double inv_m = k == 0 ? 1.0 / mcell[f.b] : 0.5 * (1.0 / mcell[f.a] + 1.0 / mcell[f.b]);
        out.gammadot_face[fi] = std::sqrt(gx * gx + gz * gz) / f.K * std::sqrt(f.p) * inv_m;
        // Integrate dv/dz ~ sqrt(p) / m over the lower half interval (exact for the column solution).
        out.v_face[fi] = k == 0 ? 0.0 : v[f.a] + 0.5 * dz * gz * f.k_lo / f.K;
      }
    for (int i = 0; i < nx; ++i) {
      const int j = cell(i, nz - 1);
      const size_t fi = static_cast<size_t>(i) + static_cast<size_t>(nx) * nz;
      out.gammadot_face[fi] = std::fabs(vx[j]);
      out.v_face[fi] = v[j] + vz[j] * dz / 3.0;  // (dz/2) vz <sqrt(p)>/sqrt(p_c) over [z_c, H]
    }
  }

};

FullBaseFlow::FullBaseFlow(const diag::Grid& grid, const Material& m, const MuOfI& rheology, const Packing& packing,
                           double surface_layer, FullBaseFlowOptions options)
    : impl_(std::make_unique<Impl>(grid, m, rheology, packing, surface_layer, std::move(options))) {}

FullBaseFlow::~FullBaseFlow() = default;

void FullBaseFlow::compute(const std::vector<double>& c, BaseFlowState& out) const {
  Impl& s = *impl_;
  std::lock_guard<std::mutex> lock(s.mutex);
  if (c.size() != s.grid.size()) throw std::logic_error("FullBaseFlow::compute: c has the wrong size");
  if (s.have_cache && c == s.last_c) {
    ++s.rep.cached;
    out = s.cached;
    return;
  }
  for (double cj : c)
    if (!std::isfinite(cj)) throw RunError("full base flow: non-finite concentration");
  const auto t0 = std::chrono::steady_clock::now();
  s.column.compute(c, s.col);
  s.dbar_cell.resize(c.size());
  for (size_t j = 0; j < c.size(); ++j) s.dbar_cell[j] = s.m.d_bar(c[j]);
  s.build(c);
  std::vector<double> v;
  std::string why;
  s.rep.retried = false;
  const bool warm = !s.v_prev.empty();
  bool ok = s.solve(warm ? s.v_prev : s.col.v, v, why);
  if (!ok && warm) {
    s.rep.retried = true;
    std::string why2;
    ok = s.solve(s.col.v, v, why2);
    if (!ok) why = "from the previous solution: " + why + "; from the column solution: " + why2;
  }
  if (!ok) {
    // Continuation in the lateral heterogeneity: c_s = <c>_x + s (c - <c>_x) for s = 0, 1/4, ..., 1
    // (the last stage c itself), each Newton warm-started from the stage before, the first from
    // the column solution of the x-uniform <c>_x, which is its 2D solution. A strongly
    // heterogeneous c (the grains' noise of a short box) can stall Newton from the column
    // solution of c itself.
    s.rep.retried = true;
    const int nx = s.grid.nx;
    std::vector<double> row_mean(static_cast<size_t>(s.grid.nz), 0.0), cs(c.size());
    for (size_t j = 0; j < c.size(); ++j) row_mean[j / static_cast<size_t>(nx)] += c[j] / nx;
    std::vector<double> guess;
    std::string why3;
    bool ok3 = true;
    constexpr int kStages = 4;
    for (int stage = 0; stage <= kStages && ok3; ++stage) {
      const double w = static_cast<double>(stage) / kStages;
      for (size_t j = 0; j < c.size(); ++j) {
        const double cm = row_mean[j / static_cast<size_t>(nx)];
        cs[j] = stage == kStages ? c[j] : cm + w * (c[j] - cm);
      }
      s.column.compute(cs, s.col);
      for (size_t j = 0; j < c.size(); ++j) s.dbar_cell[j] = s.m.d_bar(cs[j]);
      s.build(cs);
      ok3 = s.solve(stage == 0 ? s.col.v : guess, v, why3);
      guess = v;
    }
    if (ok3)
      ok = true;
    else
      why += "; by continuation from the laterally averaged c: " + why3;
  }
  if (!ok) {
    s.v_prev.clear();  // do not warm-start from a failed iterate
    throw RunError("full base flow (PETSc SNES, -base_ options): Newton did not converge: " + why +
                   " (grid " + std::to_string(s.grid.nx) + " x " + std::to_string(s.grid.nz) + ")");
  }
  s.fill(v, out);
  s.tau_base.assign(s.flux.begin(), s.flux.begin() + s.grid.nx);
  s.v_prev = v;
  s.last_c = c;
  s.cached = out;
  s.have_cache = true;
  s.rep.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  s.rep.total_seconds += s.rep.seconds;
}

const diag::Grid& FullBaseFlow::grid() const { return impl_->grid; }
double FullBaseFlow::I_theta() const { return impl_->column.I_theta(); }
double FullBaseFlow::gammadot_min() const { return impl_->gmin; }
FullBaseFlowReport FullBaseFlow::report() const {
  std::lock_guard<std::mutex> lock(impl_->mutex);
  return impl_->rep;
}
std::vector<double> FullBaseFlow::base_shear_stress() const {
  std::lock_guard<std::mutex> lock(impl_->mutex);
  return impl_->tau_base;
}

}  // namespace granrt::continuum
