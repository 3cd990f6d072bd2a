# Tests of ridgeline::grid and ridgeline::terrain.
ridgeline_add_test(test_grid
  SOURCES test_distance_transform.cpp test_map_loaders.cpp test_esri_ascii.cpp
  LIBS ridgeline::terrain
  LABELS terrain)
ridgeline_add_test(test_terrain
  SOURCES test_loaders.cpp test_child_process.cpp test_fuzz_regressions.cpp test_rasterize.cpp test_features.cpp test_traversability.cpp test_synthetic.cpp
  LIBS ridgeline::terrain
  LABELS terrain)
# test_child_process exercises the private process wall around assimp (terrain/src/ChildProcess.hpp).
target_include_directories(test_terrain PRIVATE ${PROJECT_SOURCE_DIR}/terrain/src)
# LAS classes and CRS on real files (tests/data/real), point spacing, mesh up axes.
ridgeline_add_test(test_input_semantics
  SOURCES test_las_semantics.cpp test_mesh_up.cpp
  LIBS ridgeline::terrain
  LABELS terrain)
