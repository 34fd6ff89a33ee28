# granrt_closures: the closure laws (segregation, diffusivity, mu(I), packing, transverse
# viscosity) and the calibration file, src/closures/: no PETSc, no SUNDIALS. The continuum and the
# calibration fits both use this one copy; the calibration links nothing else of the continuum.
file(GLOB GRANRT_CLOSURE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/closures/*.cpp)
add_library(granrt_closures STATIC ${GRANRT_CLOSURE_SOURCES})
target_include_directories(granrt_closures PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(granrt_closures PUBLIC granrt_common PRIVATE granrt_warnings)
# calibration/default.toml is found through this definition in the source tree
# (and relative to the executable otherwise; see closures/calibration_file.hpp).
target_compile_definitions(granrt_closures PRIVATE GRANRT_CALIBRATION_SOURCE_DIR="${CMAKE_SOURCE_DIR}/calibration")

# granrt_continuum: the rest of the continuum (one library target; sources are found by glob so
# that new concept files, one concept per file, need no CMake edit).
file(GLOB_RECURSE GRANRT_CONTINUUM_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
list(FILTER GRANRT_CONTINUUM_SOURCES EXCLUDE REGEX "/src/closures/")
add_library(granrt_continuum STATIC ${GRANRT_CONTINUUM_SOURCES})
target_include_directories(granrt_continuum PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(granrt_continuum PUBLIC granrt_closures granrt_common PRIVATE granrt_warnings)
target_link_libraries(granrt_continuum PUBLIC PkgConfig::PETSC granrt_sundials Eigen3::Eigen)
target_link_libraries(granrt_continuum PUBLIC OpenMP::OpenMP_CXX)
# The figure scripts are found through the source tree (stability/stability_run.cpp).
target_compile_definitions(granrt_continuum PRIVATE GRANRT_CALIBRATION_SOURCE_DIR="${CMAKE_SOURCE_DIR}/calibration")
