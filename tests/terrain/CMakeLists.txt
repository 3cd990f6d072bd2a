# Tests of ridgeline::terrain.
ridgeline_add_test(test_terrain
  SOURCES test_loaders.cpp test_rasterize.cpp test_features.cpp test_traversability.cpp test_synthetic.cpp
  LIBS ridgeline::terrain
  LABELS terrain)
