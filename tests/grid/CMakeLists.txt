# Tests of the grid core, linked with ridgeline::grid alone (so they also show that it needs nothing
# else).
ridgeline_add_test(test_grid
  SOURCES test_distance_transform.cpp test_atomic_file.cpp test_bilinear.cpp
  LIBS ridgeline::grid
  LABELS grid)
