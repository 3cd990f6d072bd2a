# Tests of ridgeline::raster and ridgeline::terrain.
ridgeline_add_test(test_maps
  SOURCES test_map_loaders.cpp test_esri_ascii.cpp
  LIBS ridgeline::terrain
  LABELS terrain)
ridgeline_add_test(test_terrain
  SOURCES test_loaders.cpp test_fast_readers.cpp test_ply_body.cpp test_child_process.cpp test_fuzz_regressions.cpp test_rasterize.cpp test_features.cpp test_traversability.cpp test_synthetic.cpp test_resolution.cpp test_georeference.cpp
  LIBS ridgeline::terrain
  LABELS terrain)
# test_child_process exercises the private process wall around assimp (terrain/src/ChildProcess.hpp),
# test_ply_body the PLY reader against PCL (terrain/src/PlyBody.hpp).
target_include_directories(test_terrain PRIVATE ${PROJECT_SOURCE_DIR}/terrain/src)
# Routes and map_server maps out, read back by GDAL/OGR itself (and checked with ogrinfo, gdaltransform).
find_package(GDAL REQUIRED)
ridgeline_add_test(test_route_io
  SOURCES test_route_io.cpp
  LIBS ridgeline::terrain GDAL::GDAL
  LABELS terrain)
# LAS classes and CRS on real files (tests/data/real), point spacing, mesh up axes.
ridgeline_add_test(test_input_semantics
  SOURCES test_las_semantics.cpp test_mesh_up.cpp
  LIBS ridgeline::terrain
  LABELS terrain)
