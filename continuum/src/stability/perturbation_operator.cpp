// Linearised Stokes + concentration operator at wavenumber k (see perturbation_operator.hpp).
#include "granrt/continuum/stability/perturbation_operator.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "granrt/errors.hpp"

namespace granrt::continuum::stability {

PerturbationOperator::PerturbationOperator(const FrozenProfiles& b) : base_(b) {
  const ChebyshevGrid& g = b.grid;
  const Eigen::Index n = g.points(), N = n - 1;
  const Eigen::MatrixXd& D1 = g.D1();
  // Flux amplitude Q[c^] (see the header).
  const Eigen::ArrayXd c = b.c.array(), one_m = 1.0 - c, cc = c * one_m;
  const Eigen::VectorXd qc = (b.ws.array() * (1.0 - 2.0 * c) + cc * b.dws_dc.array() - b.dDz_dc.array() * b.dcdz.array()).matrix();
  const Eigen::VectorXd qg = (cc * b.dws_dgd.array() - b.dDz_dgd.array() * b.dcdz.array()).matrix();
  const Eigen::VectorXd qp = (cc * b.dws_dp.array()).matrix();
  Eigen::MatrixXd Q = Eigen::MatrixXd(qc.asDiagonal()) - b.Dz.asDiagonal() * D1;
  if (qg.cwiseAbs().maxCoeff() > 0) Q += qg.asDiagonal() * b.G;
  if (qp.cwiseAbs().maxCoeff() > 0) Q += qp.asDiagonal() * b.P;
  // The column term of w_s reads the column's SI: a rank-one, non-local part of the flux.
  if (b.dws_dsi != 0.0 && b.S.size() == n) Q += (cc * b.dws_dsi).matrix() * b.S;
  A0_ = -D1 * Q;
  D1eta_D1_ = D1 * b.eta.asDiagonal() * D1;

  // No-flux rows at non-degenerate walls: eliminate those boundary values.
  std::vector<Eigen::Index> bnd;
  if (b.diffusion) {
    const double dmax = b.Dz.cwiseAbs().maxCoeff();
    for (Eigen::Index w : {Eigen::Index(0), N})
      if (dmax > 0 && std::abs(b.Dz(w)) > 1e-10 * dmax) bnd.push_back(w);
  }
  std::vector<Eigen::Index> red;
  for (Eigen::Index j = 0; j < n; ++j)
    if (std::find(bnd.begin(), bnd.end(), j) == bnd.end()) red.push_back(j);
  red_.resize(static_cast<Eigen::Index>(red.size()));
  for (size_t j = 0; j < red.size(); ++j) red_(static_cast<Eigen::Index>(j)) = red[j];
  const Eigen::Index nr = red_.size(), nb = static_cast<Eigen::Index>(bnd.size());
  E_.setZero(n, nr);
  for (Eigen::Index j = 0; j < nr; ++j) E_(red_(j), j) = 1.0;
  if (nb > 0) {
    Eigen::MatrixXd QBB(nb, nb), QBR(nb, nr);
    for (Eigen::Index a = 0; a < nb; ++a) {
      for (Eigen::Index q = 0; q < nb; ++q) QBB(a, q) = Q(bnd[static_cast<size_t>(a)], bnd[static_cast<size_t>(q)]);
      for (Eigen::Index q = 0; q < nr; ++q) QBR(a, q) = Q(bnd[static_cast<size_t>(a)], red_(q));
    }
    const Eigen::MatrixXd cb = -QBB.fullPivLu().solve(QBR);
    for (Eigen::Index a = 0; a < nb; ++a) E_.row(bnd[static_cast<size_t>(a)]) = cb.row(a);
  }
}

Eigen::MatrixXd PerturbationOperator::stokes_response(double k) const {
  const FrozenProfiles& b = base_;
  const Eigen::Index n = b.grid.points(), N = n - 1;
  if (b.drho_dc.cwiseAbs().maxCoeff() == 0.0 || k == 0.0) return Eigen::MatrixXd::Zero(n, n);
  const Eigen::MatrixXd& D1 = b.grid.D1();
  const Eigen::MatrixXd& D2 = b.grid.D2();
  const double k2 = k * k;
  Eigen::MatrixXd M = Eigen::MatrixXd::Zero(2 * n, 2 * n);
  M.topLeftCorner(n, n) = b.eta.asDiagonal() * D2;
  M.topLeftCorner(n, n).diagonal() += k2 * b.eta;
  M.topRightCorner(n, n) = -Eigen::MatrixXd::Identity(n, n);
  M.bottomLeftCorner(n, n) = -4.0 * k2 * D1eta_D1_;
  M.bottomRightCorner(n, n) = D2;
  M.bottomRightCorner(n, n).diagonal().array() += k2;
  const double s1 = M.topRows(n).cwiseAbs().maxCoeff(), s2 = M.bottomRows(n).cwiseAbs().maxCoeff();
  // Boundary rows (scaled like their block so that pivoting sees comparable rows).
  auto set_w_zero = [&](Eigen::Index j) {
    M.row(j).setZero();
    M(j, j) = s1;
  };
  auto set_wall = [&](Eigen::Index j, WallBc bc) {
    const Eigen::Index r = n + j;
    M.row(r).setZero();
    if (bc == WallBc::no_slip) {
      M.row(r).head(n) = D1.row(j) * (s2 / D1.row(j).cwiseAbs().maxCoeff());
    } else {
      M(r, n + j) = s2;
    }
  };
  set_w_zero(0);
  set_w_zero(N);
  set_wall(0, b.bottom);
  set_wall(N, b.top);
  Eigen::MatrixXd R = Eigen::MatrixXd::Zero(2 * n, n);
  for (Eigen::Index j = 1; j < N; ++j) R(n + j, j) = k2 * b.g_z * b.drho_dc(j);
  const Eigen::PartialPivLU<Eigen::MatrixXd> lu(M);
  return lu.solve(R).topRows(n);
}

Eigen::MatrixXd PerturbationOperator::matrix(double k) const {
  const FrozenProfiles& b = base_;
  Eigen::MatrixXd A = A0_;
  A.diagonal() -= k * k * b.Dx;
  if (b.dcdz.cwiseAbs().maxCoeff() > 0) A.noalias() -= b.dcdz.asDiagonal() * stokes_response(k);
  Eigen::MatrixXd Ar(red_.size(), A.cols());
  for (Eigen::Index j = 0; j < red_.size(); ++j) Ar.row(j) = A.row(red_(j));
  return Ar * E_;
}

namespace {
Eigen::Index leading_index(const Eigen::VectorXcd& ev) {
  Eigen::Index best = -1;
  for (Eigen::Index j = 0; j < ev.size(); ++j) {
    if (!std::isfinite(ev(j).real()) || !std::isfinite(ev(j).imag())) continue;
    if (best < 0 || ev(j).real() > ev(best).real()) best = j;
  }
  if (best < 0) throw RunError("stability: the eigenvalue solver returned no finite eigenvalue");
  return best;
}
}  // namespace

std::complex<double> PerturbationOperator::leading_growth_rate(double k) const {
  const Eigen::EigenSolver<Eigen::MatrixXd> es(matrix(k), false);
  if (es.info() != Eigen::Success) throw RunError("stability: eigenvalue iteration did not converge at k = " + std::to_string(k));
  const Eigen::VectorXcd ev = es.eigenvalues();
  return ev(leading_index(ev));
}

Mode PerturbationOperator::leading_mode(double k) const {
  const Eigen::EigenSolver<Eigen::MatrixXd> es(matrix(k), true);
  if (es.info() != Eigen::Success) throw RunError("stability: eigenvalue iteration did not converge at k = " + std::to_string(k));
  const Eigen::VectorXcd ev = es.eigenvalues();
  const Eigen::Index j = leading_index(ev);
  Mode m;
  m.k = k;
  m.sigma = ev(j);
  m.c_hat = E_.cast<std::complex<double>>() * es.eigenvectors().col(j);
  Eigen::Index imax;
  m.c_hat.cwiseAbs().maxCoeff(&imax);
  const std::complex<double> scale = m.c_hat(imax);
  if (std::abs(scale) > 0) m.c_hat /= scale;  // max |c^| = 1, real positive there
  m.w_hat = stokes_response(k).cast<std::complex<double>>() * m.c_hat;
  m.psi_hat = std::complex<double>(0.0, 1.0 / k) * m.w_hat;
  return m;
}

}  // namespace granrt::continuum::stability
