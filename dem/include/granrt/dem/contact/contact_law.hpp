#pragma once
// The DEM contact law, one source for every lane (scalar_lane.hpp says what a lane is):
//   hooke_normal_law.hpp                 normal sub-model `hooke`: linear spring-dashpot
//   hertz_normal_law.hpp                 normal sub-model `hertz`: Hertz spring, Tsuji damping
//   linear_history_tangential_law.hpp    tangential `linear_history`: spring, damping, Coulomb limit
//   linear_nohistory_tangential_law.hpp  tangential `linear_nohistory`: viscous, Coulomb limit
//   sphere_contact.hpp                   sphere-sphere geometry, contact-point velocity, force, torques
//   floor_contact.hpp                    sphere-floor contact
// A sub-model is a specialisation NormalLaw<NormalModel::X> or TangentialLaw<TangentialModel::X>
// (contact_model.hpp names them); sphere_contact and floor_contact take the model as a type
// ModelTag<N, T>, so the force pass is compiled once per model and never branches on it.
// The files are templates over the lane type L. GCC lets AVX-512 instructions be used only
// in functions compiled for AVX-512 (and inlines AVX-512 code only into those), so the law
// is compiled twice from the same text: in granrt::dem::contact for the portable lane
// (double; no target attribute, runs on any CPU) and, under the AVX-512 target, in
// granrt::dem::contact::avx512 for Avx512Lane (callers must be GRANRT_AVX512_FN and check
// the CPU first). The per-contact coefficients (contact_coefficients.hpp, contact_partners.hpp)
// and the model names (contact_model.hpp) are shared.
#include <cmath>

#include "granrt/dem/contact/avx512_lane.hpp"
#include "granrt/dem/contact/contact_coefficients.hpp"
#include "granrt/dem/contact/contact_model.hpp"
#include "granrt/dem/contact/contact_partners.hpp"
#include "granrt/dem/contact/scalar_lane.hpp"

// Always inlined: the law is a few dozen operations per contact, and inside the force pass's
// loops it must cost no call (and, for the vector lane, pass no 64-byte vector through memory).
#define GRANRT_CONTACT_INLINE inline __attribute__((always_inline))
#define GRANRT_CONTACT_LAW_PASS

namespace granrt::dem::contact {
template <NormalModel>
struct NormalLaw;  // specialised by each normal sub-model file
template <TangentialModel>
struct TangentialLaw;  // specialised by each tangential sub-model file
#include "granrt/dem/contact/hooke_normal_law.hpp"
#include "granrt/dem/contact/hertz_normal_law.hpp"
#include "granrt/dem/contact/linear_history_tangential_law.hpp"
#include "granrt/dem/contact/linear_nohistory_tangential_law.hpp"
#include "granrt/dem/contact/sphere_contact.hpp"
#include "granrt/dem/contact/floor_contact.hpp"
}  // namespace granrt::dem::contact

#if GRANRT_DEM_AVX512
#pragma GCC push_options
#pragma GCC target("avx512f,avx512vl,avx512bw,avx512dq")  // as GRANRT_AVX512_FN
namespace granrt::dem::contact::avx512 {
template <NormalModel>
struct NormalLaw;  // specialised by each normal sub-model file
template <TangentialModel>
struct TangentialLaw;  // specialised by each tangential sub-model file
#include "granrt/dem/contact/hooke_normal_law.hpp"
#include "granrt/dem/contact/hertz_normal_law.hpp"
#include "granrt/dem/contact/linear_history_tangential_law.hpp"
#include "granrt/dem/contact/linear_nohistory_tangential_law.hpp"
#include "granrt/dem/contact/sphere_contact.hpp"
#include "granrt/dem/contact/floor_contact.hpp"
}  // namespace granrt::dem::contact::avx512
#pragma GCC pop_options
#endif

#undef GRANRT_CONTACT_LAW_PASS
