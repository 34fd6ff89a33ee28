#pragma once
// The number of OpenMP threads a DEM pass uses: dem.threads when > 0, else OpenMP's default;
// 1 without OpenMP.
#ifdef _OPENMP
#include <omp.h>
#endif

namespace granrt::dem {

inline int thread_count(int threads) {
#ifdef _OPENMP
  return threads > 0 ? threads : omp_get_max_threads();
#else
  (void)threads;
  return 1;
#endif
}

}  // namespace granrt::dem
