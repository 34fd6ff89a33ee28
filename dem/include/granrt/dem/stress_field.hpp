#pragma once
// Coarse-grained stress tensor of a DEM frame on the x–z grid, averaged over y
// (a DEM field output, next to c, u, w, v, phi), with the same Gaussian kernel K as the other fields
// (diag::coarse_grain: width sigma, periodic in x, mirrored at z = 0 and z = grid.H,
// mass-conserving):
//
//   contact part  sigma^c_ab(x, z) = sum_i K_i W_i,ab           (W_i: contact moments
//                 1/2 sum_c l_a F_b of particle i, measurements.hpp; base particles
//                 included, they carry their half of the base contacts)
//   kinetic part  sigma^k_ab(x, z) = sum_i K_i m_i v_ia v_ib - rho u_a u_b,
//                 rho = sum_i K_i m_i, u = sum_i K_i m_i v_i / rho (moving particles)
//                 = the kernel-weighted velocity-fluctuation flux (Goldhirsch 2010)
//   total         sigma = sigma^c + sigma^k, positive in compression (Pa)
//
// K_i is the kernel per unit volume (1 / (dx dz L) times the cell integral). The
// off-diagonal contact components are symmetrised, (W_ab + W_ba) / 2: the antisymmetric
// part is the couple stress of the tangential forces, zero on average in steady flow.
// Derived: p = (sxx + syy + szz) / 3 and tau_yz = -syz, the shear stress on planes
// parallel to the bed that resists the downslope flow (compression-positive convention:
// a faster upper layer is dragged back by the one below, l_z F_y < 0, so syz < 0 and
// tau_yz > 0). In steady uniform flow the momentum balance gives
// szz(z) = int_z^h rho g cos(theta) dz' and tau_yz(z) = tan(theta) szz(z).
// The particle-centre form puts each particle's whole moment at its centre; it differs
// from the branch-vector form only at gradients over a particle diameter (sigma ~ d).
#include <vector>

#include "granrt/diagnostics/field.hpp"

namespace granrt::dem {

struct Particles;

struct StressFields {
  diag::Field sxx, syy, szz, sxy, sxz, syz;  ///< total stress (Pa)
  diag::Field p;                             ///< mean normal stress (Pa)
  diag::Field p_kinetic;                     ///< kinetic part of p (Pa)
  diag::Field tau_yz;                        ///< = -syz (Pa), > 0 for flow down y
};

/// `moments`: Engine::contact_moments() (9 per particle, every particle); L: box length along y (m).
StressFields coarse_grain_stress(const Particles& p, const std::vector<double>& moments, const diag::Grid& grid,
                                 double sigma, double L);

}  // namespace granrt::dem
