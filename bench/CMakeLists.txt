# Benchmarks print figures; they are never part of ctest.
file(GLOB GRANRT_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
foreach(src ${GRANRT_BENCH_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(bench_${name} ${src})
  target_link_libraries(bench_${name} PRIVATE granrt_calibration granrt_continuum granrt_dem granrt_common granrt_warnings)
endforeach()
