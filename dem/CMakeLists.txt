# granrt_dem: one library target; sources are found by glob so that new
# concept files (one concept per file) need no CMake edit.
file(GLOB_RECURSE GRANRT_DEM_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(granrt_dem STATIC ${GRANRT_DEM_SOURCES})
target_include_directories(granrt_dem PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(granrt_dem PUBLIC granrt_common PRIVATE granrt_warnings)
target_link_libraries(granrt_dem PUBLIC OpenMP::OpenMP_CXX)
# No FMA contraction anywhere in the DEM library, nor in what links it: the contact law
# (include/granrt/dem/contact/) is one template over a scalar and an AVX-512 lane, and
# the two give the same bits only if no a * b + c is fused (contact/scalar_lane.hpp). PUBLIC,
# so that a target including the law's headers (tests, benchmarks) compiles it the same way.
target_compile_options(granrt_dem PUBLIC $<$<CXX_COMPILER_ID:GNU,Clang>:-ffp-contract=off>)
