# ridgeline::grid: the light grid vocabulary (geometry, layered grid, cost grid, distance transform,
# result types). Eigen only, so planning can use it without any heavy dependency.
ridgeline_add_library(grid SOURCES
  src/AtomicFile.cpp
  src/DistanceTransform.cpp
  src/LayeredGrid.cpp
  src/Limits.cpp)
target_link_libraries(ridgeline_grid PUBLIC Eigen3::Eigen)

# ridgeline::terrain: everything that reads terrain and maps from files, and the traversability
# pipeline. Heavy dependencies are PRIVATE and each is included by one .cpp file only.
find_package(PNG REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(Threads REQUIRED)
# PCL's config pulls in VTK, whose targets reference MPI::MPI_C (Debian 12): find MPI first.
find_package(MPI COMPONENTS C)
find_package(PCL 1.10 REQUIRED COMPONENTS common io filters segmentation)
find_package(octomap REQUIRED)
find_package(assimp REQUIRED)
find_package(GDAL REQUIRED)
ridgeline_add_library(terrain SOURCES
  src/ChildProcess.cpp
  src/CloudFilter.cpp
  src/EsriAscii.cpp
  src/Features.cpp
  src/GdalIo.cpp
  src/Georeference.cpp
  src/Image.cpp
  src/LasIo.cpp
  src/MeshIo.cpp
  src/OccupancyMap.cpp
  src/OctreeGround.cpp
  src/PclIo.cpp
  src/PlyBody.cpp
  src/PlyHeader.cpp
  src/PointCloud.cpp
  src/Rasterize.cpp
  src/RouteIo.cpp
  src/SyntheticTerrain.cpp
  src/TerrainIo.cpp
  src/TerrainPipeline.cpp
  src/Traversability.cpp
  src/XyzIo.cpp)
target_link_libraries(ridgeline_terrain PUBLIC ridgeline::grid
  PRIVATE PNG::PNG yaml-cpp Threads::Threads ${PCL_COMMON_LIBRARIES} ${PCL_IO_LIBRARIES}
          ${PCL_FILTERS_LIBRARIES} ${PCL_SEGMENTATION_LIBRARIES}
          ${OCTOMAP_LIBRARIES} assimp::assimp GDAL::GDAL)
target_include_directories(ridgeline_terrain SYSTEM PRIVATE ${PCL_INCLUDE_DIRS} ${OCTOMAP_INCLUDE_DIRS})
