# ridgeline::planning: global (A* family, pruning) and local (APF, fusion, simulation) planners.
# Depends on the light grid types only.
ridgeline_add_library(planning SOURCES
  src/CostModel.cpp
  src/GridPlanner.cpp
  src/MovingObstacle.cpp
  src/PaperMaps.cpp
  src/PathPruning.cpp
  src/PotentialField.cpp
  src/RoutePlanner.cpp
  src/RunMonitors.cpp
  src/DynamicWindow.cpp
  src/ObstacleTracker.cpp
  src/SafetyFilter.cpp
  src/SearchParams.cpp
  src/Simulation.cpp
  src/StaticField.cpp
  src/TerrainCost.cpp
  src/Vehicle.cpp)
target_link_libraries(ridgeline_planning PUBLIC ridgeline::grid)
