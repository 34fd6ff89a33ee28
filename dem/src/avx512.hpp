#pragma once
// Private to the DEM library: whether the AVX-512 code paths are compiled
// (GRANRT_DEM_AVX512 = 1 on x86-64 GCC/Clang unless -DGRANRT_DEM_NO_AVX512). The decision,
// the GRANRT_AVX512_FN / GRANRT_AVX512_INLINE attributes and the contact law's eight-contact
// lane live in contact/avx512_lane.hpp. The AVX-512 paths are compiled with per-function
// target attributes and chosen at run time (ContactForces::vector_kernel()), so the same
// binary runs on CPUs without AVX-512.
#include "granrt/dem/contact/avx512_lane.hpp"
