#pragma once
// Tsuji damping of the Hertz contact (contact/hertz_normal_law.hpp): the restitution e and the
// duration of a head-on collision as functions of the damping constant eta, and back.
//
// A collision of effective mass m under F_n = K delta^{3/2} + eta sqrt(m K) delta^{1/4} delta'
// (K = k_n sqrt(r_eff)) at impact speed v becomes, with delta = L x, t = T tau,
// T = (m / K)^{2/5} v^{-1/5}, L = v T,
//   x'' = -x^{3/2} - eta x^{1/4} x',   x(0) = 0, x'(0) = 1,
// which holds no v, m or K: e = -x'(tau_c) depends on eta alone (Tsuji, Tanaka & Ishida 1992),
// and the contact lasts t_c = tau_c(eta) (m / K)^{2/5} v^{-1/5}, with the largest overlap
// delta_max = x_max(eta) (m / K)^{2/5} v^{4/5}.
//
// LAMMPS (pair granular, `damping tsuji`) takes e and computes eta by a polynomial fit,
// eta = 1.2728 - 4.2783 e + 11.087 e^2 - 22.348 e^3 + 27.467 e^4 - 18.022 e^5 + 4.8218 e^6,
// which is not exact for this oscillator: its eta(0.87) = 0.0703 returns e = 0.906. granrt
// solves the oscillator instead (tsuji_eta), and the LAMMPS export writes the input e' whose
// polynomial gives that eta (lammps_tsuji_input), so that both engines damp alike.
namespace granrt::dem {

struct TsujiCollision {
  double restitution = 0;  ///< e = -x'(tau_c)
  double duration = 0;     ///< tau_c, in units of T
  double max_overlap = 0;  ///< x_max, in units of L
};

/// The collision of the scaled oscillator for damping eta >= 0 (RK4, ~1e-8 accurate in e).
TsujiCollision tsuji_collision(double eta);

/// The eta whose collision returns restitution e (bisection on tsuji_collision); throws
/// InputError naming material.restitution when e is outside (e(eta = 2) = 0.0019, 1].
double tsuji_eta(double restitution);

/// LAMMPS 29 Sep 2021's polynomial eta(e) for `damping tsuji`, in its operation order.
double lammps_tsuji_eta(double restitution);

/// The e' in [0, 1] whose lammps_tsuji_eta is closest to eta (the polynomial decreases
/// monotonically on [0, 1], from 1.2728 to 3e-4); NaN when eta is below the polynomial's range.
double lammps_tsuji_input(double eta);

}  // namespace granrt::dem
