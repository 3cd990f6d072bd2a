# Command-line tests: the `ridgeline` executable run as a user would.
ridgeline_add_test(test_cli
  SOURCES test_cli.cpp
  LIBS ridgeline::terrain nlohmann_json::nlohmann_json
  LABELS cli)
target_compile_definitions(test_cli PRIVATE RIDGELINE_EXE="$<TARGET_FILE:ridgeline>")
add_dependencies(test_cli ridgeline)

# Every Moving AI scenario shipped in tests/data/movingai must be solved optimally (the command exits 5 on a
# mismatch). The two 512x512 mazes take over a minute each: label `slow`, run with `ctest -L slow`.
set(_movingai "${PROJECT_SOURCE_DIR}/tests/data/movingai")
foreach(map arena den312d ost003d brc202d maze512-1-0 maze512-8-0)
  add_test(NAME movingai_${map}
           COMMAND ridgeline movingai "${_movingai}/${map}.map" "${_movingai}/${map}.map.scen" --heuristic octile)
  set(_labels movingai)
  if(map MATCHES "^maze")
    list(APPEND _labels slow)
  endif()
  set_tests_properties(movingai_${map} PROPERTIES LABELS "${_labels}")
endforeach()


# Terrain commands (grid, terrain-gen, plan on terrain).
ridgeline_add_test(test_terrain_cli
  SOURCES test_terrain_cli.cpp
  LIBS ridgeline_cli
  LABELS apps)
target_compile_definitions(test_terrain_cli PRIVATE RIDGELINE_EXE="$<TARGET_FILE:ridgeline>")
add_dependencies(test_terrain_cli ridgeline)
# Tests of ridgeline::apps (the command-line code, called in-process).
find_package(nlohmann_json 3 REQUIRED)
ridgeline_add_test(test_render_command
  SOURCES test_render_command.cpp
  LIBS ridgeline_cli nlohmann_json::nlohmann_json)

# The library facade (scenes, SceneRunner, suites) and the run / demo / check commands.
ridgeline_add_test(test_pipeline
  SOURCES test_pipeline.cpp test_replay_run.cpp test_plan_output.cpp test_dynamic_bench.cpp
  LIBS ridgeline::pipeline ridgeline::run nlohmann_json::nlohmann_json
  LABELS apps)
target_compile_definitions(test_pipeline PRIVATE RIDGELINE_EXE="$<TARGET_FILE:ridgeline>")
add_dependencies(test_pipeline ridgeline)

# The shipped example suite must keep passing (JUnit XML in the build tree).
add_test(NAME check_mountain_suite
         COMMAND ridgeline check "${PROJECT_SOURCE_DIR}/data/suites/mountain.yaml" --jobs 2
                 --junit "${CMAKE_CURRENT_BINARY_DIR}/mountain_suite.xml")
set_tests_properties(check_mountain_suite PROPERTIES LABELS apps)
add_test(NAME check_paper_suite
         COMMAND ridgeline check "${PROJECT_SOURCE_DIR}/data/suites/paper.yaml" --jobs 2
                 --junit "${CMAKE_CURRENT_BINARY_DIR}/paper_suite.xml")
set_tests_properties(check_paper_suite PROPERTIES LABELS apps)

# Hardening: SIGINT/SIGTERM on long commands (exit 130, no complete-looking output) and limits.
ridgeline_add_test(test_hardening_cli
  SOURCES test_hardening_cli.cpp
  LIBS ridgeline::grid
  LABELS cli)
target_compile_definitions(test_hardening_cli PRIVATE RIDGELINE_EXE="$<TARGET_FILE:ridgeline>")
add_dependencies(test_hardening_cli ridgeline)

# Routes and grids out: grid --format ros read back by plan --map, plan --route checked with
# ogrinfo and gdaltransform.
ridgeline_add_test(test_routes_cli
  SOURCES test_routes_cli.cpp
  LIBS ridgeline::terrain nlohmann_json::nlohmann_json
  LABELS cli)
target_compile_definitions(test_routes_cli PRIVATE RIDGELINE_EXE="$<TARGET_FILE:ridgeline>")
add_dependencies(test_routes_cli ridgeline)
# Issue 12: bad values, endless inputs and huge numbers get the documented exit codes.
ridgeline_add_test(test_bounds_cli
  SOURCES test_bounds_cli.cpp
  LABELS cli)
target_compile_definitions(test_bounds_cli PRIVATE RIDGELINE_EXE="$<TARGET_FILE:ridgeline>")
add_dependencies(test_bounds_cli ridgeline)
# Issue 11's acceptance on the real files of tests/data/real (gdalsrsinfo and ogrinfo as oracles).
ridgeline_add_test(test_real_terrain_cli
  SOURCES test_real_terrain_cli.cpp
  LIBS nlohmann_json::nlohmann_json
  LABELS cli)
target_compile_definitions(test_real_terrain_cli PRIVATE RIDGELINE_EXE="$<TARGET_FILE:ridgeline>")
add_dependencies(test_real_terrain_cli ridgeline)

# The words of every enumeration in scenes, run.json and the CLI (one table beside each enum).
ridgeline_add_test(test_enum_names
  SOURCES test_enum_names.cpp
  LIBS ridgeline::planning ridgeline::render ridgeline::terrain
  LABELS apps)
