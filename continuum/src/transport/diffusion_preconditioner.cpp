// Approximate-factorisation line preconditioner (see transport/diffusion_preconditioner.hpp).
#include "granrt/continuum/transport/diffusion_preconditioner.hpp"

#include <algorithm>
#include <stdexcept>

namespace granrt::continuum {

namespace {
/// Thomas algorithm: a = sub, b = diag, c = super (a[0], c[n-1] unused); x may alias d.
void thomas(int n, const double* a, const double* b, const double* c, const double* d, double* x, double* cp) {
  double beta = b[0];
  x[0] = d[0] / beta;
  for (int k = 1; k < n; ++k) {
    cp[k - 1] = c[k - 1] / beta;
    beta = b[k] - a[k] * cp[k - 1];
    x[k] = (d[k] - a[k] * x[k - 1]) / beta;
  }
  for (int k = n - 2; k >= 0; --k) x[k] -= cp[k] * x[k + 1];
}
}  // namespace

DiffusionPreconditioner::DiffusionPreconditioner(const diag::Grid& g) : g_(g) {
  const size_t n = static_cast<size_t>(std::max(g.nx, g.nz)) + 1;
  for (auto* v : {&a_, &b_, &cc_, &d_, &tmp_, &u_, &y_}) v->assign(n, 0.0);
}

DiffusionPreconditioner::DiffusionPreconditioner(std::shared_ptr<const ColumnSlab> slab)
    : DiffusionPreconditioner(slab->grid()) {
  slab_ = std::move(slab);
}

void DiffusionPreconditioner::setup(const std::vector<double>& Dx, const std::vector<double>& Dz,
                                    const std::vector<double>& weight) {
  if (!slab_) {
    Dx_ = Dx;
    Dz_ = Dz;
    weight_ = weight;
    return;
  }
  if (!weight.empty()) throw std::logic_error("DiffusionPreconditioner: no rate weight when distributed");
  // x-face i is the left face of cell i: the own faces of the extended grid, transposed to whole rows.
  std::vector<double> own(slab_->owned_cells());
  slab_->restrict_to_owned(Dx, g_.nz, own.data());
  slab_->columns_to_rows(own.data(), Dx_);
  Dz_ = Dz;
}

void DiffusionPreconditioner::solve_x_lines(double* rows, const double* Dx_rows, int k0, int count, double sx) const {
  const int nx = g_.nx;
  for (int kr = 0; kr < count; ++kr) {
    const int k = k0 + kr;
    for (int i = 0; i < nx; ++i) {
      const double Dl = Dx_rows[g_.index(i, kr)], Dr = Dx_rows[g_.index(i == nx - 1 ? 0 : i + 1, kr)];
      const double s = weight_.empty() ? sx : sx * weight_[g_.index(i, k)];
      a_[i] = -s * Dl;
      cc_[i] = -s * Dr;
      b_[i] = 1.0 + s * (Dl + Dr);
      d_[i] = rows[g_.index(i, kr)];
    }
    // Corners: A(0, n-1) = a_0 (face 0), A(n-1, 0) = c_{n-1} (face nx = face 0).
    const double beta = a_[0], alpha = cc_[nx - 1];
    if (beta == 0.0 && alpha == 0.0) {
      thomas(nx, a_.data(), b_.data(), cc_.data(), d_.data(), d_.data(), tmp_.data());
    } else {
      const double gs = -b_[0];
      const double b0 = b_[0], bn = b_[nx - 1];
      b_[0] = b0 - gs;
      b_[nx - 1] = bn - alpha * beta / gs;
      thomas(nx, a_.data(), b_.data(), cc_.data(), d_.data(), y_.data(), tmp_.data());
      std::fill(u_.begin(), u_.begin() + nx, 0.0);
      u_[0] = gs;
      u_[nx - 1] = alpha;
      thomas(nx, a_.data(), b_.data(), cc_.data(), u_.data(), u_.data(), tmp_.data());
      const double fact = (y_[0] + beta * y_[nx - 1] / gs) / (1.0 + u_[0] + beta * u_[nx - 1] / gs);
      for (int i = 0; i < nx; ++i) d_[i] = y_[i] - fact * u_[i];
    }
    for (int i = 0; i < nx; ++i) rows[g_.index(i, kr)] = d_[i];
  }
}

void DiffusionPreconditioner::solve(const double* r, double* x, double gamma) const {
  const int nx = g_.nx, nz = g_.nz;
  const double sz = gamma / (g_.dz() * g_.dz()), sx = gamma / (g_.dx() * g_.dx());
  // The columns this process holds: all of them, or the slab's (Dz_ then of its extended grid).
  const int i0 = slab_ ? slab_->first() : 0, n = slab_ ? slab_->columns() : nx;
  const int dz_shift = slab_ ? slab_->ghost() - i0 : 0, dz_nx = slab_ ? slab_->extended_grid().nx : nx;
  auto at = [&](int i, int k) { return static_cast<size_t>(i - i0) + static_cast<size_t>(n) * k; };
  if (x != r) std::copy(r, r + static_cast<size_t>(n) * nz, x);
  // (I - gamma L_z)^{-1}: one tridiagonal system per column, zero-flux walls.
  for (int i = i0; i < i0 + n; ++i) {
    const size_t iz = static_cast<size_t>(i + dz_shift);
    for (int k = 0; k < nz; ++k) {
      const double Db = k == 0 ? 0.0 : Dz_[iz + static_cast<size_t>(dz_nx) * k];
      const double Dt = k == nz - 1 ? 0.0 : Dz_[iz + static_cast<size_t>(dz_nx) * (k + 1)];
      const double s = weight_.empty() ? sz : sz * weight_[g_.index(i, k)];
      a_[k] = -s * Db;
      cc_[k] = -s * Dt;
      b_[k] = 1.0 + s * (Db + Dt);
      d_[k] = x[at(i, k)];
    }
    thomas(nz, a_.data(), b_.data(), cc_.data(), d_.data(), d_.data(), tmp_.data());
    for (int k = 0; k < nz; ++k) x[at(i, k)] = d_[k];
  }
  // (I - gamma L_x)^{-1}: one periodic tridiagonal system per row (Sherman-Morrison), on whole rows.
  if (nx == 1) return;
  if (nx == 2) throw std::logic_error("DiffusionPreconditioner: nx = 2 is not supported");
  if (!slab_) {
    solve_x_lines(x, Dx_.data(), 0, nz, sx);
    return;
  }
  slab_->columns_to_rows(x, rows_);
  solve_x_lines(rows_.data(), Dx_.data(), slab_->first_row(), slab_->rows_owned(), sx);
  slab_->rows_to_columns(rows_, x);
}

}  // namespace granrt::continuum
