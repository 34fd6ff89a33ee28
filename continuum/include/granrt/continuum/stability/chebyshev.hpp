#pragma once
// Chebyshev collocation on [0, H] for the linear stability problem (model.md §5).
//
// Nodes: Chebyshev–Gauss–Lobatto points of the computational variable
//   xi_j = -cos(pi j / N),  j = 0..N   (N + 1 points, increasing, xi_0 = -1, xi_N = 1)
// mapped to z in [0, H] (m) by either
//   plain:  z = H (1 + xi) / 2
//   sinh :  z = z_c + eps sinh(mu (xi - xi_0)),  mu = (A_0 + A_1) / 2,
//           xi_0 = (A_0 - A_1) / (A_0 + A_1),  A_0 = asinh(z_c / eps),  A_1 = asinh((H - z_c) / eps)
//           (z(-1) = 0, z(1) = H; Tang & Trummer 1996 type interior-layer map). Why: a front of
//           width eps at z_c (a segregated layer, a smoothed density step) is resolved with
//           ~N / mu points instead of ~N eps / H, and the map is analytic, so convergence stays
//           spectral. The wall clustering of the Lobatto points is kept.
// Differentiation: D_xi from the barycentric formula (weights w_j = (-1)^j, halved at the ends;
// diagonal by the negative-sum trick, which keeps D times a constant exactly zero), then
//   D1 = diag(1 / z_xi) D_xi,   D2 = D1 D1   (chain rule on the polynomial interpolant in xi).
// On the plain grid D1, D2 are exact for polynomials in z of degree <= N.
// Integration: (J f)_j = int_{z_j}^{H} f dz = int_{xi_j}^1 f z_xi dxi, via the Chebyshev
// coefficients of f z_xi and the antiderivative T_n -> T_{n+1}/(2(n+1)) - T_{n-1}/(2(n-1));
// exact for polynomials (in xi) of degree <= N.
// Cost: building the matrices is O(N^3) (D2 = D1 D1 and J); applying them O(N^2).
#include <Eigen/Dense>
#include <vector>

namespace granrt::continuum::stability {

/// Make Eigen run its dense products on one thread unless already inside an OpenMP parallel
/// region (where Eigen is serial anyway). Why: the stability matrices have ~100 rows; Eigen's
/// OpenMP GEMM gains nothing there and, on shared cores, was measured 50x slower (78 ms instead
/// of 1.6 ms per eigenvalue solve at N = 64). Called by every ChebyshevGrid constructor.
void serial_eigen();

class ChebyshevGrid {
 public:
  /// Plain Lobatto grid with n + 1 points on [0, H]. InputError unless n >= 4 and H > 0.
  ChebyshevGrid(int n, double H);
  /// sinh-mapped grid clustering points within ~eps of z_c (0 <= z_c <= H, 0 < eps).
  ChebyshevGrid(int n, double H, double z_c, double eps);

  int n() const { return n_; }            ///< polynomial degree N (N + 1 points)
  int points() const { return n_ + 1; }
  double H() const { return H_; }
  bool mapped() const { return mapped_; }
  double cluster_centre() const { return zc_; }
  double cluster_width() const { return eps_; }

  const Eigen::VectorXd& z() const { return z_; }      ///< nodes, m (z_0 = 0, z_N = H)
  const Eigen::VectorXd& xi() const { return xi_; }    ///< computational nodes in [-1, 1]
  const Eigen::VectorXd& dz_dxi() const { return zxi_; }
  const Eigen::MatrixXd& D1() const { return D1_; }    ///< d/dz, 1/m
  const Eigen::MatrixXd& D2() const { return D2_; }    ///< d^2/dz^2, 1/m^2
  /// (J f)_j = int_{z_j}^H f dz (m times the unit of f).
  Eigen::MatrixXd integral_to_top() const;
  /// Clenshaw–Curtis weights: sum_j w_j f_j = int_0^H f dz.
  Eigen::VectorXd quadrature_weights() const;
  /// Interpolation matrix (size zq x (N+1)) evaluating the interpolant at the points zq (m).
  Eigen::MatrixXd interpolation(const std::vector<double>& zq) const;
  /// Chebyshev coefficients a_n (f = sum_n a_n T_n(xi)) of nodal values f.
  Eigen::VectorXd coefficients(const Eigen::VectorXd& f) const;

  double z_of_xi(double xi) const;
  double xi_of_z(double z) const;

 private:
  void build();
  int n_;
  double H_, zc_ = 0, eps_ = 0, mu_ = 0, xi0_ = 0;
  bool mapped_ = false;
  Eigen::VectorXd xi_, z_, zxi_, w_;
  Eigen::MatrixXd D1_, D2_;
};

}  // namespace granrt::continuum::stability
