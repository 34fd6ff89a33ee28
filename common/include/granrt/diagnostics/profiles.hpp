#pragma once
// Vertical profiles and transverse-velocity statistics.
#include <vector>

#include "granrt/diagnostics/field.hpp"

namespace granrt::diag {

/// Reduced density rho* = bulk density / rho_small, cell by cell:
///   rho* = phi (1 - c + R_rho c).
Field reduced_density(const Field& c, const Field& phi, double density_ratio);

struct TransverseStats {
  double vrms = 0;       ///< sqrt(<u^2 + w^2>) over the domain (cell-volume weighted)
  double max_speed = 0;  ///< max over cells of sqrt(u^2 + w^2)
};

/// The sums the statistics are made of: additive over parts of the domain (the column slabs of a
/// distributed run: sum and cells add, max_speed is the max).
struct TransverseSums {
  double sum_sq = 0;     ///< sum over cells of u^2 + w^2
  double cells = 0;
  double max_speed = 0;
};
TransverseSums transverse_sums(const Field& u, const Field& w);
TransverseStats transverse_stats(const TransverseSums& s);

/// Statistics of the transverse velocity (u, w), both at cell centres.
TransverseStats transverse_stats(const Field& u, const Field& w);

}  // namespace granrt::diag
