#pragma once
// Private to the DEM library: whether the AVX-512 code paths are compiled
// (GRANRT_DEM_AVX512 = 1 on x86-64 GCC/Clang unless -DGRANRT_DEM_NO_AVX512). They are
// compiled with per-function target attributes and chosen at run time
// (ContactForces::vector_kernel()), so the same binary runs on CPUs without AVX-512.
#if defined(__x86_64__) && defined(__GNUC__) && !defined(GRANRT_DEM_NO_AVX512)
#define GRANRT_DEM_AVX512 1
// GCC 12 reports the intrinsics' _mm512_undefined_*() sources as maybe-uninitialized.
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#pragma GCC diagnostic ignored "-Wuninitialized"
#include <immintrin.h>
#else
#define GRANRT_DEM_AVX512 0
#endif
