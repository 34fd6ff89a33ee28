#pragma once
// What a contact law may need of the two bodies beyond the coefficients of their species pair,
// in a lane type L (scalar_lane.hpp): the effective radius and mass of this very contact
// (polydisperse sizes, so not the pair's nominal values).
//   r_eff = R_i R_j / (R_i + R_j)   (R_i for the flat floor and lid)
//   m_eff = m_i m_j / (m_i + m_j)   (m_i when the partner is frozen: base, floor, lid)
// in LAMMPS pair granular's operation order. Only laws with kUsesPartners (hertz_normal_law.hpp)
// read them; the force pass fills them for those laws only (hooke never loads the masses).
namespace granrt::dem::contact {

template <class L>
struct ContactPartners {
  L r_eff;  ///< m
  L m_eff;  ///< kg
};

}  // namespace granrt::dem::contact
