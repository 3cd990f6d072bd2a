# ridgeline::planning: global (A* family, pruning) planners. Depends on the light grid types only.
ridgeline_add_library(planning SOURCES
  src/CostModel.cpp
  src/GridPlanner.cpp
  src/PaperMaps.cpp
  src/PathPruning.cpp)
target_link_libraries(ridgeline_planning PUBLIC ridgeline::grid)
