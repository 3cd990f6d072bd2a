# Command-line tests: the `ridgeline` executable run as a user would.
ridgeline_add_test(test_cli
  SOURCES test_cli.cpp
  LIBS ridgeline::terrain nlohmann_json::nlohmann_json
  LABELS cli)
target_compile_definitions(test_cli PRIVATE RIDGELINE_EXE="$<TARGET_FILE:ridgeline>")
add_dependencies(test_cli ridgeline)

# Every Moving AI scenario shipped in ../shared must be solved optimally (the command exits 5 on a
# mismatch). The two 512x512 mazes take over a minute each: label `slow`, run with `ctest -L slow`.
set(_movingai "${RIDGELINE_SHARED_DIR}/benchmarks/movingai")
foreach(map arena den312d ost003d brc202d maze512-1-0 maze512-8-0)
  add_test(NAME movingai_${map}
           COMMAND ridgeline movingai "${_movingai}/${map}.map" "${_movingai}/${map}.map.scen" --heuristic octile)
  set(_labels movingai)
  if(map MATCHES "^maze")
    list(APPEND _labels slow)
  endif()
  set_tests_properties(movingai_${map} PROPERTIES LABELS "${_labels}"
                       REQUIRED_FILES "${_movingai}/${map}.map;${_movingai}/${map}.map.scen")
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

# Hardening: SIGINT/SIGTERM on long commands (exit 130, no complete-looking output) and limits.
ridgeline_add_test(test_hardening_cli
  SOURCES test_hardening_cli.cpp
  LIBS ridgeline::grid
  LABELS cli)
target_compile_definitions(test_hardening_cli PRIVATE RIDGELINE_EXE="$<TARGET_FILE:ridgeline>")
add_dependencies(test_hardening_cli ridgeline)
