# libFuzzer harnesses (clang only: configure with CC=clang CXX=clang++ -DRIDGELINE_BUILD_FUZZERS=ON,
# which also instruments the libraries with -fsanitize=fuzzer-no-link,address,undefined).
# Seed corpora are under corpus/<harness>/, inputs that once crashed or hung a harness under
# regressions/<harness>/. Run e.g. `build-asan/tests/fuzz/fuzz_movingai -max_total_time=60
# -dict=... tests/fuzz/corpus/fuzz_movingai` (scripts/sanitize.sh runs each one for a short time).
#
# CTest: <harness>_regressions replays every seed and regression input once (a crash, a leak or a
# hang over -timeout fails it); scripts/sanitize.sh then fuzzes each harness for a fixed time.
set(_harnesses fuzz_esri_ascii fuzz_image fuzz_map_server fuzz_movingai
               fuzz_xyz fuzz_las fuzz_pcd fuzz_ply fuzz_mesh fuzz_geotiff fuzz_octomap fuzz_scene fuzz_suite)
foreach(harness ${_harnesses})
  add_executable(${harness} ${harness}.cpp)
  target_link_libraries(${harness} PRIVATE ridgeline::terrain ridgeline_warnings)
  target_link_options(${harness} PRIVATE -fsanitize=fuzzer)
  set(_inputs ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${harness})
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${harness})
    list(APPEND _inputs ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${harness})
  endif()
  # Given directories, libFuzzer with -runs=0 only executes the inputs found there.
  add_test(NAME ${harness}_regressions COMMAND ${harness} -runs=0 -timeout=20 -rss_limit_mb=3072 ${_inputs})
  set_tests_properties(${harness}_regressions PROPERTIES LABELS fuzz)
endforeach()
target_link_libraries(fuzz_scene PRIVATE ridgeline::pipeline)
target_link_libraries(fuzz_suite PRIVATE ridgeline::pipeline)
set(RIDGELINE_FUZZ_HARNESSES ${_harnesses} CACHE INTERNAL "The libFuzzer harnesses")
