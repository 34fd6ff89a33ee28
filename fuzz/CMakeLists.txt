# libFuzzer harnesses (configure with CC=clang CXX=clang++ -DGRANRT_FUZZ=ON).
foreach(h fuzz_case_parser)
  add_executable(${h} ${h}.cpp)
  target_compile_options(${h} PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_options(${h} PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_libraries(${h} PRIVATE granrt_common)
endforeach()
