#pragma once
// Segregation index and concentration statistics (model.md §3).
//   SI = 2 (z_cm,large - z_cm,small) / H : +1 large fully above, 0 mixed, -1 reversed.
#include <vector>

#include "granrt/diagnostics/field.hpp"

namespace granrt::diag {

/// The solid volumes of the two species and their first moments in z, the sums SI is made of:
/// additive, so the moments of parts of a field (the column slabs of a distributed run) add up to
/// those of the whole field. SI = 2 (zl / vl - zs / vs) / H.
struct SpeciesMoments {
  double vl = 0, vs = 0, zl = 0, zs = 0;
  void add(double solid, double c, double z);
  double index(double H) const;  ///< 0 when one species is absent (no segregation to measure)
};

/// The moments of a field (any block of whole columns: its grid's z and H are the run's).
SpeciesMoments species_moments(const Field& c, const Field* phi = nullptr);

/// SI of a concentration field c (large-particle fraction of solids). `phi`
/// (solid fraction, same grid) weights the solid volume per cell; nullptr = uniform.
double segregation_index(const Field& c, const Field* phi = nullptr);

/// SI of each column i of the field (nx values), the same index over that column alone: the
/// column closure of the segregation velocity (closures/segregation_velocity.hpp) and a
/// diagnostic of bands. A column holding one species only has SI 0.
std::vector<double> column_segregation_index(const Field& c, const Field* phi = nullptr);

/// SI from particles: heights z (m, from the bed), solid volumes, species flags.
double segregation_index(const std::vector<double>& z, const std::vector<double>& volume,
                         const std::vector<bool>& is_large, double H);

/// Depth-averaged concentration c_bar(x) (solid-volume weighted if phi given).
std::vector<double> depth_average(const Field& c, const Field* phi = nullptr);

/// Horizontal (x) average of a field: a profile f(z), nz values.
std::vector<double> horizontal_average(const Field& f);

/// Lateral rms A = rms_x(c_bar - <c_bar>): zero for any purely vertical structure.
double lateral_rms(const std::vector<double>& c_bar);

}  // namespace granrt::diag
