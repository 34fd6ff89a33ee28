# granrt_calibration: one library target; sources are found by glob so that new
# concept files (one concept per file) need no CMake edit.
file(GLOB_RECURSE GRANRT_CALIBRATION_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(granrt_calibration STATIC ${GRANRT_CALIBRATION_SOURCES})
target_include_directories(granrt_calibration PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(granrt_calibration PUBLIC granrt_common PRIVATE granrt_warnings)
# The closure laws only (granrt_closures, no PETSc): the fits evaluate the same closure objects the continuum uses.
target_link_libraries(granrt_calibration PUBLIC granrt_closures Eigen3::Eigen)
# scripts/plot_calibration.py is found through the source tree (or $GRANRT_CALIBRATION_PLOT_SCRIPT).
target_compile_definitions(granrt_calibration PRIVATE GRANRT_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
