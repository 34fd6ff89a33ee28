#pragma once
// Shared helpers of the Stokes verification tests: forward-mode dual numbers (exact derivatives
// of manufactured fields, so forcing terms are not derived by hand), discrete error norms on the
// MAC grid, and the observed order of accuracy.
#include <cmath>
#include <vector>

#include "granrt/continuum/stokes/staggered_grid.hpp"
#include "granrt/continuum/stokes/stokes_flow.hpp"

namespace granrt::continuum::testing {

/// Value and the two partial derivatives d/dx, d/dz; nest Dual2<Dual2<...>> for higher derivatives.
template <class T>
struct Dual2 {
  T v{}, dx{}, dz{};
  Dual2() = default;
  Dual2(T value, T d_dx, T d_dz) : v(value), dx(d_dx), dz(d_dz) {}
  Dual2(double constant) : v(constant), dx(0.0), dz(0.0) {}  // NOLINT: constants mix freely
};
template <class T> Dual2<T> operator+(const Dual2<T>& a, const Dual2<T>& b) { return {a.v + b.v, a.dx + b.dx, a.dz + b.dz}; }
template <class T> Dual2<T> operator-(const Dual2<T>& a, const Dual2<T>& b) { return {a.v - b.v, a.dx - b.dx, a.dz - b.dz}; }
template <class T> Dual2<T> operator-(const Dual2<T>& a) { return {-a.v, -a.dx, -a.dz}; }
template <class T> Dual2<T> operator*(const Dual2<T>& a, const Dual2<T>& b) {
  return {a.v * b.v, a.dx * b.v + a.v * b.dx, a.dz * b.v + a.v * b.dz};
}
template <class T> Dual2<T> operator+(const Dual2<T>& a, double b) { return {a.v + b, a.dx, a.dz}; }
template <class T> Dual2<T> operator+(double b, const Dual2<T>& a) { return a + b; }
template <class T> Dual2<T> operator-(const Dual2<T>& a, double b) { return {a.v - b, a.dx, a.dz}; }
template <class T> Dual2<T> operator-(double b, const Dual2<T>& a) { return {b - a.v, -a.dx, -a.dz}; }
template <class T> Dual2<T> operator*(const Dual2<T>& a, double b) { return {a.v * b, a.dx * b, a.dz * b}; }
template <class T> Dual2<T> operator*(double b, const Dual2<T>& a) { return a * b; }
template <class T> Dual2<T> sin(const Dual2<T>& a) {
  using std::cos, std::sin;
  return {sin(a.v), cos(a.v) * a.dx, cos(a.v) * a.dz};
}
template <class T> Dual2<T> cos(const Dual2<T>& a) {
  using std::cos, std::sin;
  return {cos(a.v), -1.0 * sin(a.v) * a.dx, -1.0 * sin(a.v) * a.dz};
}
template <class T> Dual2<T> exp(const Dual2<T>& a) {
  using std::exp;
  const T e = exp(a.v);
  return {e, e * a.dx, e * a.dz};
}

struct ErrorNorms {
  double l1 = 0, l2 = 0;  ///< mean |e| and sqrt(mean e^2) over the grid points (domain-size free)
};

/// Observed order between two grids whose spacing differs by `ratio`.
inline double observed_order(double e_coarse, double e_fine, double ratio = 2.0) {
  return std::log(e_coarse / e_fine) / std::log(ratio);
}

/// Velocity error over x-faces and interior z-faces, pressure error over cells after removing the
/// mean difference (pressure is defined up to a constant). `exact(x, z, component)` gives u (0), w (1), p (2).
template <class Exact>
void stokes_errors(const StokesFlow& f, Exact exact, ErrorNorms& vel, ErrorNorms& pres) {
  const StaggeredGrid& g = f.grid;
  double s1 = 0, s2 = 0;
  std::size_t n = 0;
  for (int j = 0; j < g.nz; ++j)
    for (int i = 0; i < g.nx; ++i) {
      const double e = f.u[g.x_face(i, j)] - exact(g.x_node(i), g.z_centre(j), 0);
      s1 += std::abs(e);
      s2 += e * e;
      ++n;
    }
  for (int j = 1; j < g.nz; ++j)
    for (int i = 0; i < g.nx; ++i) {
      const double e = f.w[g.z_face(i, j)] - exact(g.x_centre(i), g.z_node(j), 1);
      s1 += std::abs(e);
      s2 += e * e;
      ++n;
    }
  vel.l1 = s1 / n;
  vel.l2 = std::sqrt(s2 / n);
  std::vector<double> e(g.cells());
  double mean = 0;
  for (int j = 0; j < g.nz; ++j)
    for (int i = 0; i < g.nx; ++i) {
      e[g.cell(i, j)] = f.p[g.cell(i, j)] - exact(g.x_centre(i), g.z_centre(j), 2);
      mean += e[g.cell(i, j)];
    }
  mean /= e.size();
  s1 = s2 = 0;
  for (double v : e) {
    s1 += std::abs(v - mean);
    s2 += (v - mean) * (v - mean);
  }
  pres.l1 = s1 / e.size();
  pres.l2 = std::sqrt(s2 / e.size());
}

}  // namespace granrt::continuum::testing
