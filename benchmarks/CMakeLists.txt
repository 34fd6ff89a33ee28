# Benchmarks in the ASPECT manner: one folder per benchmark, benchmarks/<name>/ with case.toml,
# tolerances.toml (quantities, references, tolerances and their justification), the reference (an
# analytic code here or a CSV) and a README.md. How to add one: docs/architecture.md.

# The analytic references kept with their benchmarks (benchmarks/<name>/*.cpp), one library that
# the driver and the GoogleTests of the same physics link; headers are included as
# "<name>/<file>.hpp".
file(GLOB GRANRT_BENCHMARK_REFERENCE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*/*.cpp)
list(FILTER GRANRT_BENCHMARK_REFERENCE_SOURCES EXCLUDE REGEX "/driver/")
add_library(granrt_benchmark_references STATIC ${GRANRT_BENCHMARK_REFERENCE_SOURCES})
target_include_directories(granrt_benchmark_references PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(granrt_benchmark_references PUBLIC granrt_continuum granrt_common PRIVATE granrt_warnings)

# The one driver: runs a folder's case with the granrt binary and compares against its reference.
# Its reader, references and measures are a library of their own, which tests/benchmarks links
# (included there as "driver/<file>.hpp").
file(GLOB GRANRT_BENCHMARK_DRIVER_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/driver/*.cpp)
list(FILTER GRANRT_BENCHMARK_DRIVER_SOURCES EXCLUDE REGEX "/benchmark_driver\\.cpp$")
add_library(granrt_benchmark_driver STATIC ${GRANRT_BENCHMARK_DRIVER_SOURCES})
target_link_libraries(granrt_benchmark_driver PUBLIC granrt_benchmark_references granrt_common PRIVATE granrt_warnings)
add_executable(granrt_benchmark ${CMAKE_CURRENT_SOURCE_DIR}/driver/benchmark_driver.cpp)
target_link_libraries(granrt_benchmark PRIVATE granrt_benchmark_driver granrt_warnings)
add_dependencies(granrt_benchmark granrt)

# One CTest per folder holding a tolerances.toml: benchmark.<name>. A folder whose tolerances.toml
# declares `known_failing = "..."` is a benchmark the model does not meet yet: labelled
# known-failing, and it passes only when the driver printed its FAIL verdict with the numbers (the
# equivalent of WILL_FAIL that still turns CI red for a crash or for an unexpected pass).
file(GLOB GRANRT_BENCHMARK_FILES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*/tolerances.toml)
foreach(tolerances ${GRANRT_BENCHMARK_FILES})
  get_filename_component(dir ${tolerances} DIRECTORY)
  get_filename_component(name ${dir} NAME)
  add_test(NAME benchmark.${name} COMMAND granrt_benchmark ${dir} --granrt $<TARGET_FILE:granrt>)
  file(STRINGS ${tolerances} known_failing REGEX "^known_failing *=")
  if(known_failing)
    set_tests_properties(benchmark.${name} PROPERTIES LABELS "benchmark;known-failing"
                         PASS_REGULAR_EXPRESSION "\\] FAIL: [0-9]+ of [0-9]+ quantities")
  else()
    set_tests_properties(benchmark.${name} PROPERTIES LABELS benchmark)
  endif()
  set_tests_properties(benchmark.${name} PROPERTIES ENVIRONMENT "OMP_WAIT_POLICY=PASSIVE" TIMEOUT 300)
endforeach()
