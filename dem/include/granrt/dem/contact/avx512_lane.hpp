#pragma once
// The AVX-512 lane of the contact law: eight contacts, one per double of a __m512d.
// The same operations as the scalar lane (scalar_lane.hpp says why they give the same
// bits), each a single IEEE instruction: vaddpd, vsubpd, vmulpd, vdivpd, vsqrtpd,
// sign flip and |x| by bit masks, ordered compares into a __mmask8, blend. No fma.
//
// Compiled only on x86-64 GCC/Clang (GRANRT_DEM_AVX512 = 1) unless
// -DGRANRT_DEM_NO_AVX512. The functions carry the AVX-512 target attribute and are
// always inlined, so they can be used from functions with that attribute in a binary
// that also runs on CPUs without AVX-512 (the caller checks the CPU at run time).
#if defined(__x86_64__) && defined(__GNUC__) && !defined(GRANRT_DEM_NO_AVX512)
#define GRANRT_DEM_AVX512 1
// GCC 12 reports the intrinsics' _mm512_undefined_*() sources as maybe-uninitialized.
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#pragma GCC diagnostic ignored "-Wuninitialized"
#include <immintrin.h>

// AVX-512 F, VL, BW, DQ: what the force pass checks for (ContactForces::vector_kernel()).
#define GRANRT_AVX512_FN __attribute__((target("avx512f,avx512vl,avx512bw,avx512dq")))
#define GRANRT_AVX512_INLINE GRANRT_AVX512_FN inline __attribute__((always_inline))

namespace granrt::dem::contact {

struct Avx512Mask {
  __mmask8 m;
};

struct Avx512Lane {
  __m512d v;
  Avx512Lane() = default;
  GRANRT_AVX512_INLINE explicit Avx512Lane(__m512d x) : v(x) {}
  /// The same value in every lane.
  GRANRT_AVX512_INLINE explicit Avx512Lane(double x) : v(_mm512_set1_pd(x)) {}
};

GRANRT_AVX512_INLINE Avx512Lane operator+(Avx512Lane a, Avx512Lane b) { return Avx512Lane(_mm512_add_pd(a.v, b.v)); }
GRANRT_AVX512_INLINE Avx512Lane operator-(Avx512Lane a, Avx512Lane b) { return Avx512Lane(_mm512_sub_pd(a.v, b.v)); }
GRANRT_AVX512_INLINE Avx512Lane operator*(Avx512Lane a, Avx512Lane b) { return Avx512Lane(_mm512_mul_pd(a.v, b.v)); }
GRANRT_AVX512_INLINE Avx512Lane operator/(Avx512Lane a, Avx512Lane b) { return Avx512Lane(_mm512_div_pd(a.v, b.v)); }
// Negation flips the sign bit, as the scalar -x does (0 - x would turn -0 into +0).
GRANRT_AVX512_INLINE Avx512Lane operator-(Avx512Lane a) { return Avx512Lane(_mm512_xor_pd(a.v, _mm512_set1_pd(-0.0))); }
GRANRT_AVX512_INLINE Avx512Mask operator>(Avx512Lane a, Avx512Lane b) {
  return {_mm512_cmp_pd_mask(a.v, b.v, _CMP_GT_OQ)};  // ordered: false for NaN, as the scalar >
}
GRANRT_AVX512_INLINE Avx512Lane sqrt(Avx512Lane a) { return Avx512Lane(_mm512_sqrt_pd(a.v)); }
GRANRT_AVX512_INLINE Avx512Lane abs(Avx512Lane a) { return Avx512Lane(_mm512_abs_pd(a.v)); }
GRANRT_AVX512_INLINE Avx512Lane select(Avx512Mask m, Avx512Lane a, Avx512Lane b) {
  return Avx512Lane(_mm512_mask_blend_pd(m.m, b.v, a.v));
}
GRANRT_AVX512_INLINE bool any(Avx512Mask m) { return m.m != 0; }

}  // namespace granrt::dem::contact

#else
#define GRANRT_DEM_AVX512 0
#endif
