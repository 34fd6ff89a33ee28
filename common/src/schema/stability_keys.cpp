// [stability]: linear stability of the segregating base state (model.md §5).
#include "granrt/case_schema.hpp"

namespace granrt {
void add_stability_keys(Schema& s) {
  s.integer("stability.n_cheb", 64, "-", "Chebyshev collocation points in z", 8, 1024);
  s.integer("stability.n_k", 64, "-", "Wavenumbers scanned", 1, 100000);
  auto& lmin = s.real("stability.lambda_min", 0.25, "H", "Shortest wavelength scanned", 0.0, 1e6);
  lmin.min_inclusive = false;
  auto& lmax = s.real("stability.lambda_max", 10.0, "H", "Longest wavelength scanned", 0.0, 1e6);
  lmax.min_inclusive = false;
  s.integer("stability.n_times", 40, "-", "Frozen times analysed between 0 and t_end", 1, 100000);
  auto& an = s.real("stability.noise_amplitude", 1e-3, "-", "Initial perturbation amplitude A_noise of c_bar", 0.0, 1.0);
  an.min_inclusive = false;
}
}  // namespace granrt
