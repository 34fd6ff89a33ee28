#pragma once
// The coefficients of one contact's law, in a lane type L (scalar_lane.hpp): the
// species pair's entry of PairCoefficients (pair_coefficients.hpp), with 1/k_t kept
// so that a slipping spring is reset by a product (0 when k_t = 0).
namespace granrt::dem::contact {

template <class L>
struct ContactCoefficients {
  L k_n;      ///< N/m
  L gamma_n;  ///< kg/s
  L k_t;      ///< N/m
  L inv_k_t;  ///< m/N
  L gamma_t;  ///< kg/s
  L mu;       ///< Coulomb friction coefficient
};

}  // namespace granrt::dem::contact
