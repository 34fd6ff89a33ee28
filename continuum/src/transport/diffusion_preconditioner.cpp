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

DiffusionPreconditioner::DiffusionPreconditioner(const diag::Grid& g) : DiffusionPreconditioner(g, 0, g.nx) {
  periodic_x_ = true;
}

DiffusionPreconditioner::DiffusionPreconditioner(const diag::Grid& g, int first, int columns)
    : g_(g), first_(first), columns_(columns), periodic_x_(false) {
  if (first < 0 || columns < 1 || first + columns > g.nx)
    throw std::logic_error("DiffusionPreconditioner: column window outside the grid");
  const size_t n = static_cast<size_t>(std::max(g.nx, g.nz)) + 1;
  for (auto* v : {&a_, &b_, &cc_, &d_, &tmp_, &u_, &y_}) v->assign(n, 0.0);
}

void DiffusionPreconditioner::setup(const std::vector<double>& Dx, const std::vector<double>& Dz,
                                    const std::vector<double>& weight) {
  Dx_ = Dx;
  Dz_ = Dz;
  weight_ = weight;
}

void DiffusionPreconditioner::solve(const double* r, double* x, double gamma) const {
  const int nx = g_.nx, nz = g_.nz, i0 = first_, n = columns_;
  const double sz = gamma / (g_.dz() * g_.dz()), sx = gamma / (g_.dx() * g_.dx());
  // Index of cell (i, k) of the grid in the window's arrays (the grid's own index for the whole row).
  auto w = [&](int i, int k) { return static_cast<size_t>(i - i0) + static_cast<size_t>(n) * k; };
  if (x != r) std::copy(r, r + static_cast<size_t>(n) * nz, x);
  // (I - gamma L_z)^{-1}: one tridiagonal system per column, zero-flux walls.
  for (int i = i0; i < i0 + n; ++i) {
    for (int k = 0; k < nz; ++k) {
      const double Db = k == 0 ? 0.0 : Dz_[i + static_cast<size_t>(nx) * k];
      const double Dt = k == nz - 1 ? 0.0 : Dz_[i + static_cast<size_t>(nx) * (k + 1)];
      const double s = weight_.empty() ? sz : sz * weight_[g_.index(i, k)];
      a_[k] = -s * Db;
      cc_[k] = -s * Dt;
      b_[k] = 1.0 + s * (Db + Dt);
      d_[k] = x[w(i, k)];
    }
    thomas(nz, a_.data(), b_.data(), cc_.data(), d_.data(), d_.data(), tmp_.data());
    for (int k = 0; k < nz; ++k) x[w(i, k)] = d_[k];
  }
  // (I - gamma L_x)^{-1}: one tridiagonal system per row, periodic (Sherman-Morrison) over the
  // whole row, cut at the window's ends otherwise (Thomas ignores a_[0] and cc_[n-1]).
  if (nx == 1) return;
  if (periodic_x_ && nx == 2) throw std::logic_error("DiffusionPreconditioner: nx = 2 is not supported");
  for (int k = 0; k < nz; ++k) {
    for (int j = 0; j < n; ++j) {
      const int i = i0 + j;
      const double Dl = Dx_[g_.index(i, k)], Dr = Dx_[g_.index(i == nx - 1 ? 0 : i + 1, k)];
      const double s = weight_.empty() ? sx : sx * weight_[g_.index(i, k)];
      a_[j] = -s * Dl;
      cc_[j] = -s * Dr;
      b_[j] = 1.0 + s * (Dl + Dr);
      d_[j] = x[w(i, k)];
    }
    // Corners: A(0, n-1) = a_0 (face 0), A(n-1, 0) = c_{n-1} (face nx = face 0).
    const double beta = periodic_x_ ? a_[0] : 0.0, alpha = periodic_x_ ? cc_[n - 1] : 0.0;
    if (beta == 0.0 && alpha == 0.0) {
      thomas(n, a_.data(), b_.data(), cc_.data(), d_.data(), d_.data(), tmp_.data());
    } else {
      const double gs = -b_[0];
      const double b0 = b_[0], bn = b_[n - 1];
      b_[0] = b0 - gs;
      b_[n - 1] = bn - alpha * beta / gs;
      thomas(n, a_.data(), b_.data(), cc_.data(), d_.data(), y_.data(), tmp_.data());
      std::fill(u_.begin(), u_.begin() + n, 0.0);
      u_[0] = gs;
      u_[n - 1] = alpha;
      thomas(n, a_.data(), b_.data(), cc_.data(), u_.data(), u_.data(), tmp_.data());
      const double fact = (y_[0] + beta * y_[n - 1] / gs) / (1.0 + u_[0] + beta * u_[n - 1] / gs);
      for (int j = 0; j < n; ++j) d_[j] = y_[j] - fact * u_[j];
    }
    for (int j = 0; j < n; ++j) x[w(i0 + j, k)] = d_[j];
  }
}

}  // namespace granrt::continuum
