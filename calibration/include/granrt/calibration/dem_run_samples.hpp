#pragma once
// From one DEM run directory to the samples of every calibration fit.
//
// Steady window: the outputs with t >= t_end - window_fraction (t_end - t_0) (at least
// min_outputs). The flow is steady there when the mean downslope speed U(t)
// (timeseries.csv) drifts by less than max_relative_drift: |dU/dt| T_window / <U> (dU/dt
// from a least-squares line over the window), or with a trend below 2 standard errors of
// the fitted slope (a fluctuation, not a drift: a slow, intermittent flow around a constant
// mean, e.g. plane shear at I ~ 0.01); a flow with <U> < min_speed has stopped.
// Otherwise the run is rejected (InputError naming the run, the drift and the window).
//
// Core layers: time-averaged phi_all(z) over the window; the free surface z_s is the
// highest layer centre with phi >= phi_max / 2; core = layers with
// base_margin d <= z <= z_s - surface_margin d_l (d, d_l the nominal diameters).
//
// Samples (time averages over the steady window with block-averaged standard errors:
// the window is cut into min(5, n) blocks, stderr = std(block means) / sqrt(blocks)):
//   rheology: per core layer, I = inertial_number_all, mu = mu_all, phi = phi_all, c = c_all;
//   packing:  per core layer, (c, phi, rho* = phi_small + R_rho phi_large);
//   diffusion: per core layer and steady output k >= 1, group all:
//             var_x = msd_x - dx_mean^2, var_z likewise, lag = interval_k, sigma = var sqrt(2/(n-1)),
//             gammadot = time-averaged |shear_rate_all|, d_bar = c d_l + (1 - c) d;
//   segregation (runs with both species, R_d or R_rho != 1): per core layer and every
//             output k >= 1 with c_min < c < 1 - c_min and both species present:
//             w_s = (dz_mean_large - dz_mean_small) / interval, w_rel = (1 - c) w_s,
//             sigma^2 = (1 - c)^2 (var_l / n_l + var_s / n_s) / interval^2; c, gammadot, p
//             averaged over rows k - 1 and k.
// Runs of one species (R_d = R_rho = 1) give rheology, packing and diffusion samples;
// their packing c is `pure_phase_c` (0: small, 1: large), decided by run_calibrate.
#include <string>
#include <vector>

#include "granrt/calibration/diffusivity_fit.hpp"
#include "granrt/calibration/layer_history.hpp"
#include "granrt/calibration/packing_fit.hpp"
#include "granrt/calibration/rheology_fit.hpp"
#include "granrt/calibration/segregation_fit.hpp"
#include "granrt/case.hpp"
#include "granrt/continuum/closures/material.hpp"
#include "granrt/timeseries.hpp"

namespace granrt::calibration {

struct SampleOptions {
  double window_fraction = 0.5;
  int min_outputs = 4;
  double max_relative_drift = 0.05;
  double min_speed = 1e-3;   ///< m/s
  double base_margin = 2.0;  ///< d_small
  double surface_margin = 1.5;  ///< d_large
  double c_min = 0.02;
  /// A run that is not steady but flows (the suite's segregation transients, mixtures whose
  /// speed changes as they segregate): true = keep only its segregation samples (local in
  /// gammadot, c, p: no steady state needed) and record why (RunSamples::excluded_reason);
  /// a stopped run then gives no samples. false = reject the run (InputError), the default
  /// for runs the user names explicitly.
  bool unsteady_segregation_only = false;
  /// false: a flow whose speed still drifts slowly is accepted for the local samples (diffusion
  /// per output interval at the layer's shear rate, segregation per interval): the steadiness
  /// guards mu(I) and the packing, so a calibration that does not fit them (--fit without
  /// rheology: a segregating column's speed changes with its composition) need not require it.
  /// A stopped flow is still rejected.
  bool require_steady = true;
  /// The pressure of the samples. true (default): the bed-normal stress sigma_zz, which is what
  /// the continuum imposes (its p is the lithostatic overburden and its base flow sets
  /// tau / sigma_zz = tan theta): mu = tau / sigma_zz, I = gammadot d_bar / sqrt(sigma_zz / rho_p)
  /// and the segregation samples' p = sigma_zz. false: p = trace / 3, mu = tau / p and I as the
  /// DEM layers record them (sigma_zz / p ~ 1.07 in the segregating columns).
  bool normal_stress_pressure = true;
  /// The layer segregation samples only from the output intervals that end at t >= this (s):
  /// a column's late, segregated state alone (its drift at a fixed local state falls along the
  /// run: docs/calibration.md §11), without the spin-up and the transient.
  double segregation_from_s = 0;
};

struct DemRunData {
  std::string dir;
  Case the_case;
  continuum::Material material;
  TimeSeries series;
  LayerHistory layers;
  long long seed = 0;
  std::string granrt_version;
  bool single_species() const;  ///< R_d = 1 and R_rho = 1
};

/// load_run() + /layers + the run's version attribute. InputError naming what is missing.
DemRunData load_dem_run(const std::string& dir);

/// The run up to time t_max (s): its layer history and time series without the later outputs.
/// An instability run's layers average over x, so they measure 1D closures only until its
/// bands form (granrt calibrate --until). InputError naming the run if fewer than 2 outputs remain.
DemRunData up_to(const DemRunData& run, double t_max);

struct SteadyWindow {
  bool steady = false;
  std::string reason;           ///< why not steady
  size_t k_begin = 0, k_end = 0;  ///< outputs [k_begin, k_end)
  double t_begin = 0, t_end = 0;
  double mean_speed = 0, relative_drift = 0;
  double drift_significance = 0;  ///< |fitted slope| / its standard error
};

SteadyWindow find_steady_window(const DemRunData& run, const SampleOptions& opt = {});

/// The inertial number of layer j at output k with the pressure of the samples
/// (SampleOptions::normal_stress_pressure: sigma_zz, else the layer's trace / 3).
double layer_inertial_number(const LayerHistory& L, size_t k, size_t j, bool normal_stress_pressure);

/// The core of outputs [k0, k1) (the rule in the header comment): layers between
/// base_margin d above the base and surface_margin d_l below the free surface z_s of the
/// outputs' mean phi(z). Empty `layers` when the flow is too thin for the margins.
struct CoreLayers {
  std::vector<size_t> layers;
  double surface_z = 0;  ///< m
  double z_lo = 0, z_hi = 0;  ///< m, the core's bounds
};
CoreLayers core_layers(const DemRunData& run, size_t k0, size_t k1, const SampleOptions& opt = {});

struct RunSamples {
  SteadyWindow window;
  /// Non-empty when the run gave no rheology, packing or diffusion samples (unsteady or
  /// stopped, with SampleOptions::unsteady_segregation_only): the reason.
  std::string excluded_reason;
  std::vector<size_t> core_layers;
  double surface_z = 0;
  std::vector<RheologyPoint> rheology;
  std::vector<PackingPoint> packing;
  std::vector<DisplacementSample> disp_x, disp_z;
  std::vector<SegregationSample> segregation;
};

/// All samples of a run. InputError: the flow is not steady (reason; unless
/// opt.unsteady_segregation_only), no core layer.
/// `pure_phase_c` is used for single-species runs only.
RunSamples extract_samples(const DemRunData& run, double pure_phase_c, const SampleOptions& opt = {});

/// Mean and block-averaged standard error of `v` (min(5, n) blocks).
std::pair<double, double> block_mean(const std::vector<double>& v);

}  // namespace granrt::calibration
