ridgeline_add_test(test_planning
  SOURCES test_grid_planner.cpp test_cost_model.cpp test_path_pruning.cpp test_paper_maps.cpp test_terrain_cost.cpp
    test_route_planner.cpp test_run_monitors.cpp test_safety_filter.cpp test_obstacle_tracker.cpp test_dynamic_window.cpp
  LIBS ridgeline::planning
  LABELS planning)
ridgeline_add_test(test_local_planning
  SOURCES test_local_planning.cpp
  LIBS ridgeline::planning ridgeline::pipeline
  LABELS planning)
# The run-directory test drives the real executable.
add_dependencies(test_local_planning ridgeline)
target_compile_definitions(test_local_planning PRIVATE RIDGELINE_CLI_EXE="$<TARGET_FILE:ridgeline>")
