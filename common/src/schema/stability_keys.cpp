// [stability]: linear stability of the segregating base state (model.md §5).
#include "granrt/case_schema.hpp"

namespace granrt {
void add_stability_keys(Schema& s) {
  s.integer("stability.n_cheb", 64, "-", "Chebyshev collocation degree N in z (N + 1 points)", 8, 1024);
  s.integer("stability.n_k", 64, "-", "Wavenumbers scanned (log-spaced in wavelength)", 1, 100000);
  auto& lmin = s.real("stability.lambda_min", 0.25, "H", "Shortest wavelength scanned", 0.0, 1e6);
  lmin.min_inclusive = false;
  auto& lmax = s.real("stability.lambda_max", 10.0, "H", "Longest wavelength scanned", 0.0, 1e6);
  lmax.min_inclusive = false;
  s.integer("stability.n_times", 40, "-", "Frozen times analysed between 0 and t_end", 1, 100000);
  auto& an = s.real("stability.noise_amplitude", 1e-3, "-", "Initial perturbation amplitude A_noise of c_bar", 0.0, 1.0);
  an.min_inclusive = false;
  s.choice("stability.seed", "amplitude", {"amplitude", "grains"},
           "Seed of the onset estimate: stability.noise_amplitude, or \"grains\": the lateral rms one Fourier mode of c_bar "
           "gets from the composition noise of finite grains in a box of length geometry.L, sqrt(2 K / (W H)) "
           "(initial.noise_kind = \"grains\" of the continuum; noise_amplitude unused)");
  // At most 4096: the frozen-profile response uses dense nz x nz Jacobians (134 MB at 4096).
  s.integer("stability.base_nz", 200, "-", "Finite-volume cells of the 1D base column c0(z, t) (same scheme as the continuum)",
            8, 4096);
  s.boolean("stability.cluster", true,
            "Cluster the Chebyshev points (sinh map) at the steepest front of c0 when it is thinner than H/8");
  auto& kt = s.real("stability.k_tolerance", 1e-3, "-",
                    "Relative tolerance of the golden-section refinement of the fastest wavenumber k_max", 0.0, 0.1);
  kt.min_inclusive = false;
  s.choice("stability.accumulation", "signed", {"signed", "positive"},
           "Onset estimate int sigma_max dt: signed (decay below the noise counts, as in a seeded continuum run) "
           "or positive part only (fluctuations keep the noise level)");
  auto& sty = s.real("stability.steady_tolerance", 1e-5, "-",
                     "Base column taken as steady (later frozen times reuse the last analysis, integration stops) "
                     "once max |c0(t_j) - c0(t_j-1)| over a frozen interval is below this", 0.0, 1.0);
  sty.min_inclusive = true;
  s.integer("stability.onset_refine", 4, "-",
            "Extra frozen times inserted in the interval that holds the predicted onset (0 = none)", 0, 1000);
  s.integer("stability.map_n_cheb", 32, "-", "granrt map --method linear: Chebyshev degree per point", 8, 1024);
  s.integer("stability.map_n_k", 12, "-", "granrt map --method linear: wavenumbers scanned per frozen time", 1, 100000);
  s.integer("stability.map_n_times", 12, "-", "granrt map --method linear: frozen times per point", 1, 100000);
  auto& mkt = s.real("stability.map_k_tolerance", 1e-2, "-", "granrt map --method linear: relative tolerance of k_max", 0.0, 0.1);
  mkt.min_inclusive = false;
  auto& msty = s.real("stability.map_steady_tolerance", 1e-3, "-",
                      "granrt map --method linear: steady_tolerance per point (a map needs sigma to ~1e-3, not the slow "
                      "diffusive tail of the column)", 0.0, 1.0);
  msty.min_inclusive = true;
  s.integer("stability.map_base_nz", 32, "-", "granrt map --method linear: cells of the base column per point", 8, 4096);
}
}  // namespace granrt
