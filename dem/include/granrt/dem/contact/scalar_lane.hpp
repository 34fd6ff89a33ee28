#pragma once
// The scalar lane of the contact law: one contact, in a double.
//
// The contact law (contact_law.hpp: the normal and tangential sub-model files,
// sphere_contact.hpp, floor_contact.hpp in this folder) is written once, as templates
// over a lane type L:
// L = double here (the portable force pass, the floor, the shear lid), L = Avx512Lane
// (avx512_lane.hpp) for eight contacts at once in the AVX-512 force pass. A lane offers
// +, -, *, / and sqrt (each one correctly rounded IEEE operation), negation and |x|
// (exact), compares giving a mask, select and any. The law uses nothing else, so both
// lanes give the same bits in every lane by construction.
//
// No fused multiply-add: neither lane has an fma, and a compiler allowed to contract
// a * b + c into one would break the agreement (only where FMA is enabled, e.g. in the
// AVX-512 functions). granrt_dem passes -ffp-contract=off to its own sources and to
// every target that links it (dem/CMakeLists.txt), so the law is never contracted;
// tests/dem/test_contact_law.cpp checks it.
#include <cmath>

namespace granrt::dem::contact {

inline double sqrt(double x) { return std::sqrt(x); }
inline double abs(double x) { return std::fabs(x); }
/// a where m holds, else b (both are evaluated; a lane never traps).
inline double select(bool m, double a, double b) { return m ? a : b; }
/// Whether any lane of m holds.
inline bool any(bool m) { return m; }

}  // namespace granrt::dem::contact
