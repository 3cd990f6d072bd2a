# ridgeline::grid: the light grid vocabulary (geometry, layered grid, cost grid, distance transform,
# result types). Eigen only, so planning can use it without any heavy dependency.
ridgeline_add_library(grid SOURCES
  src/AtomicFile.cpp
  src/DistanceTransform.cpp
  src/LayeredGrid.cpp)
target_link_libraries(ridgeline_grid PUBLIC Eigen3::Eigen)

# ridgeline::terrain: everything that reads terrain and maps from files (heavy dependencies PRIVATE).
find_package(PNG REQUIRED)
find_package(yaml-cpp REQUIRED)
ridgeline_add_library(terrain SOURCES
  src/EsriAscii.cpp
  src/Image.cpp
  src/OccupancyMap.cpp)
target_link_libraries(ridgeline_terrain PUBLIC ridgeline::grid PRIVATE PNG::PNG yaml-cpp)
