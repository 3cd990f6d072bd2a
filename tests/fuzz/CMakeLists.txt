# libFuzzer harnesses (clang only: configure with CC=clang CXX=clang++ -DRIDGELINE_BUILD_FUZZERS=ON,
# which also instruments the libraries with -fsanitize=fuzzer-no-link,address,undefined).
# Seed corpora are under corpus/<harness>/; run e.g. `build-fuzz/tests/fuzz/fuzz_movingai
# tests/fuzz/corpus/fuzz_movingai -max_total_time=60`.
foreach(harness fuzz_esri_ascii fuzz_image fuzz_map_server fuzz_movingai)
  add_executable(${harness} ${harness}.cpp)
  target_link_libraries(${harness} PRIVATE ridgeline::terrain ridgeline_warnings)
  target_link_options(${harness} PRIVATE -fsanitize=fuzzer)
  add_test(NAME ${harness}_smoke
           COMMAND ${harness} ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${harness} -runs=2000 -max_len=4096)
  set_tests_properties(${harness}_smoke PROPERTIES LABELS fuzz)
endforeach()
