# granrt_common: case files, units, run directories, HDF5/XDMF output, diagnostics.
# Shared unchanged by DEM, continuum, calibration and LAMMPS imports.
file(GLOB_RECURSE GRANRT_COMMON_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(granrt_common STATIC ${GRANRT_COMMON_SOURCES})
target_include_directories(granrt_common PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include ${CMAKE_BINARY_DIR}/generated)
target_include_directories(granrt_common SYSTEM PUBLIC ${TOML11_INCLUDE_DIR})
target_link_libraries(granrt_common PUBLIC PkgConfig::HDF5 MPI::MPI_CXX nlohmann_json::nlohmann_json PRIVATE granrt_warnings)
target_compile_definitions(granrt_common PRIVATE GRANRT_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
