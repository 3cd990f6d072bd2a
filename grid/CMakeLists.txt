# ridgeline::grid: the grid core every module shares (geometry, layers and their names, cost grid,
# distance transform, slope and hillshade, Expected, limits, random). Eigen only, so planning can
# use it without any heavy dependency. Namespace ridgeline::grid; the error, limit and unit
# vocabulary (Expected, Status, Limits, kPi) is namespace ridgeline.
ridgeline_add_library(grid SOURCES
  src/AtomicFile.cpp
  src/DistanceTransform.cpp
  src/LayeredGrid.cpp
  src/Limits.cpp
  src/Slope.cpp)
target_link_libraries(ridgeline_grid PUBLIC Eigen3::Eigen)
