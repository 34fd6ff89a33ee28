#pragma once
// A priori test of the continuum on a particle run (`granrt apriori RUN_DIR`): the continuum's
// closures evaluated on the states of a DEM (or LAMMPS, or another continuum) run itself, term by
// term, instead of in a run of their own — the "a priori" test of turbulence closures on DNS
// fields. A full continuum run (a posteriori) that drifts from the DEM cannot say which term is
// wrong; this can, at any stage of the DEM run (e.g. during the overturn after the onset).
//
// For each test interval [t_j, t_j + T] (T = window_s, t_j every every_s over the run's field
// snapshots with c, phi, u, w):
//
// 1. Stokes response (the transverse rheology and buoyancy, model.md §4). For each snapshot n of
//    the interval, c_n is mapped onto the continuum grid by solid volume (solid_volume_map.hpp)
//    and the continuum's transverse flow for it is solved (stokes/transverse_flow.hpp: buoyancy
//    (rho(c) - <rho>) g_z with the calibrated packing, secant mu(I) viscosity of the base flow).
//    Its velocity (u_C, w_C) is sampled back at the run's cells by solid height
//    (sample_by_solid_height) and its w scaled by h(x)/H, h the run's free-surface height
//    (free_surface.hpp): the same streamfunction shape over a dilated depth h has u_D = u_C and
//    w_D = (h/H) w_C. Projected on the run's own coarse-grained (u_D, w_D) over the cells below
//    the surface (z < h(x)) — a matched filter, which the grain noise of a snapshot averages out of:
//        mobility ratio   a = sum_n <v_D,n, v_C,n> / sum_n <v_C,n, v_C,n>,  v = (u, w)
//        standard error   sd(a_n) / sqrt(N),  a_n = <v_D,n, v_C,n> / <v_C,n, v_C,n>
//                         (grain fluctuations of snapshots 0.5 s apart are independent)
//        correlation      r = <v_D, v_C> / (|v_D| |v_C|) of the interval means
//                         (one snapshot's grain noise hides the rolls: windowed_rolls.hpp)
//    Velocities, not streamfunctions: the run's psi integrates the grain noise of u up each
//    column and carries any net lateral drift of the periodic layer (psi = U z), neither of which
//    the continuum has; a drift U(z) is orthogonal to the continuum's rolls and drops out of a.
//    The interval-mean psi of both (rolls.hpp; the continuum's scaled by h/H) are written for
//    the figures.
//    a = 1: the run's grains move as the continuum's Stokes flow would move them; a > 1: the run
//    flows a times faster than the continuum for the same density field (the continuum is too
//    viscous, or its buoyancy too weak, by a); a < 1: the continuum is too mobile. The
//    transverse-forcing measurement of docs/calibration.md §8 is the same ratio for an imposed
//    force in a uniform mixture.
//
// 2. Tendency (segregation, diffusion and advection together). The continuum is integrated from
//    the mapped state at t_j over the interval — its own flow, closures and integrator — once as
//    it is and once without its segregation flux. SI and A = lateral rms of c_bar are measured on
//    the continuum's states and on the run's mapped snapshots with the same functions
//    (segregation.hpp, phi of the calibrated packing), at the run's snapshot times, and their
//    least-squares rates dSI/dt, dA/dt compared. The run without segregation says how much the
//    segregation holds the stratification against the overturn from that state.
//
// 3. Segregation drift (the segregation law and the base flow's shear rate and pressure it uses,
//    model.md §4). Where the run's snapshots carry the per-cell species drift
//    (diagnostics/species_drift.hpp: w_s,D = w_large - w_small, the transverse flow cancelled), the
//    continuum's own w_s for the mapped c of the interval's start (the previous snapshot: binning
//    by the end state would select cells by the displacements measured; closures at the z-faces,
//    transport_coefficients.hpp, averaged to cell centres) is sampled at the run's cells by solid
//    height (a local velocity: not scaled) and both are averaged over the cells below the surface with the cell weights
//    n_l n_s / (n_l + n_s):
//        drift ratio      b = <w_s,D>_W / <w_s,C>_W   (interval: all its snapshots' cells)
//        standard error   sd(<w_s,D>_W,n) / sqrt(N) / <w_s,C>_W
//    b = 1: the law (with the continuum's shear rate and pressure) lifts the large grains as fast
//    as the run's grains rise relative to the small ones, in the run's own state — before the
//    onset and in plumes and rolls alike. The law is also evaluated at the run's own local shear
//    rate |dv/dz| and sigma_zz (as the calibration samples it): <w_law>_W; b' = <w_s,D> / <w_law>
//    is the law's error alone, b / b' the base flow's. The same sums binned by the start state's c and by its solid
//    height (of the start state) say where the law departs (pooled over the intervals in the summary, drift_by_c.csv,
//    drift_by_height.csv).
//
// A continuum run tested against itself gives a = 1 and the run's own rates (the test of this
// module, tests/continuum/test_a_priori.cpp).
//
// Cost: per snapshot one Stokes solve; per interval two continuum integrations over T.
#include <string>
#include <vector>

#include "granrt/case.hpp"
#include "granrt/diagnostics/field.hpp"
#include "granrt/run_options.hpp"

namespace granrt::continuum {

struct APrioriOptions {
  double window_s = 2.5;  ///< T: length of each test interval (s)
  double every_s = 0;     ///< spacing of the intervals' starts (s); 0: = window_s (back to back)
};

struct APrioriInterval {
  double t_begin_s = 0, t_end_s = 0;  ///< times of its first and last snapshot
  int snapshots = 0;
  // 1. Stokes response (response_defined: the continuum's flow is not zero in at least 2 snapshots)
  bool response_defined = false;
  double mobility_ratio = 0, mobility_ratio_standard_error = 0;
  double correlation = 0;
  double psi_max_run_m2_s = 0, psi_max_continuum_m2_s = 0;  ///< max |interval-mean psi| below the surface (figures)
  double depth_ratio = 1;                                    ///< mean h / H of the run's columns
  /// sum_n <v_D,n, v_C,n> and sum_n <v_C,n, v_C,n> (m^2/s^2 summed over cells): the run's ratio
  /// pooled over intervals is the ratio of their sums.
  double projection_run = 0, projection_continuum = 0;
  /// Convective flux of large grains (diagnostics/convective_flux.hpp) of the run's own c and phi
  /// carried by its own w and by the continuum's w for the same density field (m^2/s, interval
  /// means; the standard error from the snapshots' scatter).
  double flux_run_m2_s = 0, flux_run_standard_error_m2_s = 0, flux_continuum_m2_s = 0;
  // 2. Tendency (1/s)
  double si_run = 0, a_run = 0;  ///< at t_begin, of the mapped snapshot
  double si_rate_run = 0, si_rate_continuum = 0, si_rate_no_segregation = 0;
  double a_rate_run = 0, a_rate_continuum = 0, a_rate_no_segregation = 0;
  // 3. Segregation drift (drift_defined: the snapshots carry the species drift and both species
  //    share some cell below the surface)
  bool drift_defined = false;
  double drift_run_m_s = 0, drift_run_standard_error_m_s = 0, drift_continuum_m_s = 0;  ///< <w_s>_W
  double drift_ratio = 0, drift_ratio_standard_error = 0;                                ///< b
  double drift_weight = 0;  ///< sum of the cell weights over the interval's snapshots
  /// <w_law>_W: the same law at the run's own local shear rate |dv/dz| and sigma_zz (snapshots with
  /// v and szz: DEM runs), which separates the law's error from that of the continuum's base flow
  /// (b = <w_s,D> / <w_s,C> holds both).
  bool drift_law_defined = false;
  double drift_law_run_state_m_s = 0;
  // Interval means on the run's field grid
  diag::Field psi_run, psi_continuum;  ///< m^2/s (psi_continuum sampled by solid height, scaled by h/H)
  diag::Field c_run;
  diag::Field ws_run, ws_continuum;  ///< weighted interval means of w_s (m/s; 0 where no weight)
};

/// Weighted sums of the drift comparison in one bin (of c, or of solid height), pooled over
/// snapshots and intervals: weight W, W w_D, W w_D^2, W w_C, cells.
struct DriftBin {
  double lo = 0, hi = 0;
  double weight = 0, run = 0, run_sq = 0, continuum = 0;
  double law = 0;         ///< sum W w_law: the law at the run's own shear rate and pressure
  double law_weight = 0;  ///< sum W over the cells where the law is defined (snapshots with v and szz)
  long cells = 0;
  /// One cell; `law_defined` false: its snapshot has no v or szz, so wl is not counted.
  void add(double w, double wd, double wc, double wl, bool law_defined);
  double law_mean() const { return law_weight > 0 ? law / law_weight : 0.0; }
  double run_mean() const { return weight > 0 ? run / weight : 0.0; }
  double continuum_mean() const { return weight > 0 ? continuum / weight : 0.0; }
  /// Standard error of run_mean: the per-cell variance sigma^2 / W_cell estimated from the scatter,
  /// sigma^2 = sum W (w_D - mean)^2 / (cells - 1), over the total weight.
  double run_standard_error() const;
};

struct DriftTables {
  std::vector<DriftBin> by_c;       ///< 10 bins of the run cell's c over [0, 1]
  std::vector<DriftBin> by_height;  ///< 10 bins of the cell's solid-height fraction zeta over [0, 1]
  /// 5 zeta bins x 10 c bins, index 10 zeta_bin + c_bin: c and height separated (large-rich cells
  /// lie high in a segregating flow, so the two 1D tables alone confound them).
  std::vector<DriftBin> by_height_and_c;
};

/// The intervals of a run (see the header comment). `c` is the continuum case: the run's resolved
/// case with any --set overrides (calibration, grid). Throws InputError for a run without usable
/// snapshots or a window that holds fewer than 3 of them.
class ContinuumModel;

/// The continuum's segregation prefactor w_s (m/s) at the cell centres of its grid for the state c
/// (0 everywhere when its segregation is off).
diag::Field cell_segregation_velocity(const ContinuumModel& m, const std::vector<double>& c, double t);

/// `tables` (optional) receives the drift sums of every interval pooled.
std::vector<APrioriInterval> a_priori_intervals(const std::string& run_dir, const Case& c, const APrioriOptions& o,
                                                const std::vector<std::string>& petsc_args, bool quiet = true,
                                                DriftTables* tables = nullptr);

/// `granrt apriori RUN_DIR`: the intervals written as a run directory (timeseries.csv, data.h5
/// with the interval-mean psi fields on the run's grid and XDMF, summary.json, figures). The
/// summary pools the mobility ratio over all intervals (sum of projections over sum of norms;
/// standard error sd(a_j) / sqrt(J) over the J intervals).
int run_a_priori(const std::string& run_dir, const std::vector<std::string>& sets, const APrioriOptions& o,
                 const RunOptions& run);

}  // namespace granrt::continuum
