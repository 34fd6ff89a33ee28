# libFuzzer harnesses (configure with the `fuzz` preset: clang, -DGRANRT_FUZZ=ON;
# scripts/ci-fuzz.sh builds and runs them).
#   fuzz_case_parser         granrt::parse_case_text          corpus fuzz/corpus/case
#   fuzz_calibration_parser  continuum::parse_calibration_text corpus fuzz/corpus/calibration
#
# The calibration harness compiles the parser's own translation units (the parser
# and the packing validator it calls) instead of linking all of granrt_continuum:
# that keeps PETSc/MPI out of the fuzz build and the build to a few files. If
# closures/calibration_file.cpp gains a dependency, add its source here.
add_executable(fuzz_case_parser fuzz_case_parser.cpp)
target_link_libraries(fuzz_case_parser PRIVATE granrt_common)

add_executable(fuzz_calibration_parser fuzz_calibration_parser.cpp
  ${CMAKE_SOURCE_DIR}/continuum/src/closures/calibration_file.cpp
  ${CMAKE_SOURCE_DIR}/continuum/src/closures/packing.cpp)
target_include_directories(fuzz_calibration_parser PRIVATE ${CMAKE_SOURCE_DIR}/continuum/include)
target_include_directories(fuzz_calibration_parser SYSTEM PRIVATE ${TOML11_INCLUDE_DIR})
target_compile_definitions(fuzz_calibration_parser PRIVATE GRANRT_CALIBRATION_SOURCE_DIR="${CMAKE_SOURCE_DIR}/calibration")
target_link_libraries(fuzz_calibration_parser PRIVATE granrt_common)

foreach(h fuzz_case_parser fuzz_calibration_parser)
  target_compile_options(${h} PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_options(${h} PRIVATE -fsanitize=fuzzer,address,undefined)
endforeach()
