# Tests of ridgeline::apps are added here.
ridgeline_add_test(test_terrain_cli
  SOURCES test_terrain_cli.cpp
  LIBS ridgeline_cli
  LABELS apps)
target_compile_definitions(test_terrain_cli PRIVATE RIDGELINE_EXE="$<TARGET_FILE:ridgeline>")
add_dependencies(test_terrain_cli ridgeline)
