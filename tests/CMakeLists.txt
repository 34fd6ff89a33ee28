# Every tests/<area>/test_*.cpp becomes one GoogleTest executable; CTest
# discovers its cases. Tests check physics, never timing.
include(GoogleTest)
set(GRANRT_LONG_TESTS dem_test_chute_bagnold dem_test_lammps_ensemble dem_test_chute_flow
    calibration_test_calibration_suite calibration_test_run_calibrate continuum_test_continuum_mpi)
file(GLOB GRANRT_TEST_AREAS LIST_DIRECTORIES true RELATIVE ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/*)
foreach(area ${GRANRT_TEST_AREAS})
  if(IS_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/${area})
    file(GLOB tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${area}/test_*.cpp)
    foreach(src ${tests})
      get_filename_component(name ${src} NAME_WE)
      set(target ${area}_${name})
      add_executable(${target} ${src})
      # granrt_benchmark_references: the analytic solutions kept with their benchmarks
      # (benchmarks/<name>/), included as "<name>/<file>.hpp"; the benchmark driver's measures as "driver/<file>.hpp".
      target_link_libraries(${target} PRIVATE granrt_calibration granrt_benchmark_references granrt_continuum granrt_dem
                            granrt_common GTest::gtest GTest::gtest_main granrt_warnings)
      target_compile_definitions(${target} PRIVATE
        GRANRT_SOURCE_DIR="${CMAKE_SOURCE_DIR}" GRANRT_BINARY="$<TARGET_FILE:granrt>")
      add_dependencies(${target} granrt)
      # The benchmark driver's own tests (tests/benchmarks): its reader, references and measures,
      # and the driver executable itself, run on synthetic folders with a stand-in for granrt.
      if(area STREQUAL "benchmarks")
        target_link_libraries(${target} PRIVATE granrt_benchmark_driver)
        target_compile_definitions(${target} PRIVATE GRANRT_BENCHMARK_DRIVER="$<TARGET_FILE:granrt_benchmark>")
        add_dependencies(${target} granrt_benchmark)
      endif()
      # One ENVIRONMENT entry: gtest_discover_tests splits a list value into separate properties
      # (mpirun as root is allowed by the Makefile's exports, which ctest inherits).
      # A benchmark the model does not meet yet (test_*_known_failing.cpp): its assertions fail,
      # CTest expects that (WILL_FAIL) and labels it, so its numbers show on every run and an
      # unexpected pass turns CI red until the file is renamed.
      set(expectation "")
      if(name MATCHES "_known_failing$")
        set(expectation WILL_FAIL TRUE LABELS known-failing)
      endif()
      # A test of a failure whose symptom would be a hang (an MPI job waiting forever): a bound
      # from the harness, so that a hang fails the test instead of stalling the suite.
      if(name STREQUAL "test_mpi_rank_failure")
        list(APPEND expectation TIMEOUT 240)
      endif()
      # The seed-ensemble physics runs take minutes each: CTest starts them first (COST), so that on
      # two cores they run beside the short tests instead of at the end of the suite. ctest learns
      # the costs of a build directory it has run before; a fresh clone (CI) has none.
      if(target IN_LIST GRANRT_LONG_TESTS)
        list(APPEND expectation COST 1000)
      endif()
      gtest_discover_tests(${target} WORKING_DIRECTORY ${CMAKE_BINARY_DIR} DISCOVERY_TIMEOUT 60
                           PROPERTIES ENVIRONMENT "OMP_WAIT_POLICY=PASSIVE" ${expectation})
    endforeach()
  endif()
endforeach()
