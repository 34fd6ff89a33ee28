#pragma once
// Segregation velocity of the large species relative to the mixture.
//
// Convention (used everywhere in granrt, do not double count the (1 - c)):
//
//   F_seg = w_s c (1 - c)            segregation flux of large grains along +z (m/s)
//   w_l   = w_s (1 - c)              velocity of the large grains relative to the bulk
//   w_sm  = -w_s c                   velocity of the small grains (c w_l + (1-c) w_sm = 0)
//
// so the "(1 - c)" of the Fan/Schlick large-grain velocity w_l = S gammadot (1 - c)
// sits in the flux, and w_s itself is the prefactor S gammadot. w_s > 0 lifts the
// large grains. Laws (l = length scale, d by default):
//
//   fan :  w_s = gammadot l (C_size ln R_d - C_dens ln R_rho)             [Fan et al. 2014;
//          C_size = 0.26 (Schlick et al. 2015, JFM 765), C_dens = 0.081 (Xiao et al. 2016, JFM 809)]
//   duan:  w_s = gammadot l [(C_size ln R_d - C_dens ln R_rho)
//                            + c (C_size_c ln R_d - C_dens_c ln R_rho)]
//          -> w_l = w_s (1 - c) is quadratic in c and changes sign at c* where w_s = 0
//          (the form of Duan, Umbanhowar, Ottino & Lueptow 2021, JFM 918: linear in
//          gammadot, quadratic in c, combined size and density).
//   asymmetric: w_s = gammadot l [C_size ln R_d e^{beta_size (c - 1/2)}
//                                 - C_dens ln R_rho e^{beta_dens (c - 1/2)}]
//          -> each term is convex and positive in c: beta > 0 makes a few large grains
//          among many small ones rise slowly and a few small grains among many large
//          ones sink fast (the asymmetry of Gajjar & Gray 2014, JFM 757, and van der
//          Vaart et al. 2015, PRL 114, with a convex rather than linear c dependence:
//          the segregating DEM columns, docs/calibration.md §7). beta = 0 is fan;
//          C_size, C_dens are the coefficients at c = 1/2.
//   optional pressure-aware weakening (form of Trewhela, Ancey & Gray 2021, JFM 916;
//          overburden weakening, Fry et al. 2019):
//          w_s -> w_s / (1 + p / (C_p rho_p g d_bar))
//          or, with weaken_size_only, the size term alone: overburden suppresses the
//          kinetic sieving of small grains through the gaps (Fry et al. 2019), not the
//          buoyancy of the dense ones, so the density term wins at depth and w_s may
//          change sign with pressure. S(c) below is then the value at p = 0.
//
//   optional inertial-number dependence (w_s not proportional to gammadot at fixed p; the
//          form of Fry, Umbanhowar, Ottino & Lueptow 2018, PRFluids 3, where shear rate and
//          pressure enter separately; exponent measured, docs/calibration.md §7):
//          w_s -> w_s (I / I_ref)^(-n_I),  I = gammadot d_bar / sqrt(p / rho_p), I_ref = 0.1,
//          I clamped to [1e-3, 10] (the free surface, p -> 0, stays finite)
//
//   optional column term (the drift falls as the whole column separates; a non-local closure
//          measured in the DEM columns, docs/calibration.md §16):
//          w_s -> w_s + C_col sqrt(g d_small) ln(1 - SI_col),  SI_col = max(SI of the column, 0),
//          C_col = C_SI + C_SI_rho ln R_rho (fitted column by column, the strength grows with the
//          density ratio, docs/calibration.md §16; on the joint fit AICc keeps C_SI_rho = 0, §17)
//          with SI_col the segregation index of the column the face belongs to
//          (diagnostics/segregation.hpp) and 1 - SI_col clamped to >= 1e-3. C_col >= 0 slows
//          the drift of a separated column; it is additive (not proportional to gammadot),
//          as the DEM columns show. w_s(c, gammadot, p) below is the local law without it;
//          callers that know the column add column_drift(SI_col).
//
//   optional basal wall term (the rough base expels large grains within ~1-2 d of it, at every
//          density ratio, slope and time: the drift of the lowest mobile layers of the DEM columns
//          is 4-7x the local law; docs/calibration.md §7 and §19):
//          w_s -> w_s + C_wall sqrt(g d_small) exp(-zeta / (l_wall d_small)),
//          zeta the height above the base (m; the continuum's z, a solid-volume coordinate).
//          Additive and c-independent like the column term; callers that know the height add
//          wall_drift(zeta).
//
// The length scale l is d (small diameter, as in Schlick 2015 / Xiao 2016) or
// d_bar (as model.md §4 writes it); selectable because the DEM decides.
#include <string>

#include "granrt/continuum/closures/material.hpp"

namespace granrt::continuum {

enum class SegregationLaw { fan, duan, asymmetric };
enum class SegregationLength { d_small, d_bar };

struct SegregationVelocity {
  SegregationLaw law = SegregationLaw::fan;
  SegregationLength length = SegregationLength::d_small;
  double C_size = 0.26;    ///< size coefficient, S_size = C_size l ln R_d, -
  double C_dens = 0.081;   ///< density coefficient, S_dens = C_dens l ln R_rho, -
  double C_size_c = 0.0;   ///< duan: c-slope of the size coefficient, -
  double C_dens_c = 0.0;   ///< duan: c-slope of the density coefficient, -
  double beta_size = 0.0;  ///< asymmetric: c-exponent of the size term, -
  double beta_dens = 0.0;  ///< asymmetric: c-exponent of the density term, -
  bool pressure_weakening = false;
  double C_p = 1.0;        ///< pressure scale p_ref = C_p rho_p g d_bar, -
  bool weaken_size_only = false;  ///< pressure weakens the size term only (density term unweakened)
  bool inertial_dependence = false;
  double n_I = 0.0;        ///< inertial-number exponent: w_s ∝ (I / I_ref)^(-n_I), -
  double C_SI = 0.0;       ///< column term: w_s += (C_SI + C_SI_rho ln R_rho) sqrt(g d_small) ln(1 - SI_col), -
  double C_SI_rho = 0.0;   ///< density-ratio slope of the column term's strength, -
  double C_wall = 0.0;     ///< basal wall term: w_s += C_wall sqrt(g d_small) exp(-zeta / (l_wall d_small)), -
  double l_wall = 1.0;     ///< decay length of the wall term, in d_small, -
  static constexpr double I_ref = 0.1, I_min = 1e-3, I_max = 10.0;
  static constexpr double kColumnGapMin = 1e-3;  ///< lower clamp of 1 - SI_col

  /// w_s (m/s) at concentration c, shear rate gammadot (1/s), pressure p (Pa). F_seg = w_s c (1 - c).
  double w_s(double c, double gammadot, double p, const Material& m) const;
  /// Segregation flux F_seg = w_s c (1 - c) (m/s) at a single state (for diagnostics/linearisation).
  double flux(double c, double gammadot, double p, const Material& m) const {
    return w_s(c, gammadot, p, m) * c * (1.0 - c);
  }
  /// d w_s / d c at fixed gammadot and p (m/s), for the linear stability analysis.
  double dws_dc(double c, double gammadot, double p, const Material& m) const;
  /// The strength of the column term for the mixture m: C_SI + C_SI_rho ln R_rho, -.
  double column_coefficient(const Material& m) const;
  /// The column term C_col sqrt(g d_small) ln(1 - SI_col) (m/s, <= 0 for C_col >= 0); 0 when C_col = 0.
  double column_drift(double si_column, const Material& m) const;
  /// Its derivative with respect to SI_col (m/s), for the linear stability.
  double dcolumn_drift_dsi(double si_column, const Material& m) const;
  bool has_column_term() const { return C_SI != 0.0 || C_SI_rho != 0.0; }
  /// The basal wall term C_wall sqrt(g d_small) exp(-zeta / (l_wall d_small)) (m/s) at the height
  /// zeta (m) above the base; 0 when C_wall = 0.
  double wall_drift(double height_above_base, const Material& m) const;
  bool has_wall_term() const { return C_wall != 0.0; }
  /// The dimensionless S(c) = w_s / (gammadot l) without pressure weakening.
  double S(double c, const Material& m) const;
  /// dS/dc.
  double dS_dc(double c, const Material& m) const;
};

const char* to_string(SegregationLaw law);
const char* to_string(SegregationLength len);

}  // namespace granrt::continuum
