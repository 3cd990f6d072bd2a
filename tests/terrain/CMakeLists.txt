ridgeline_add_test(test_grid
  SOURCES test_distance_transform.cpp test_map_loaders.cpp test_esri_ascii.cpp
  LIBS ridgeline::terrain
  LABELS terrain)
