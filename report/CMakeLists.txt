# ridgeline::report: the self-contained report.html of a run directory. Reads the trajectory through
# ridgeline::run (RunRecord.hpp), grids through ridgeline::raster (ESRI ASCII), with ridgeline::grid and
# nlohmann-json (private); no OpenGL, PCL, VTK, OctoMap, GDAL or assimp.
find_package(nlohmann_json 3 REQUIRED)

ridgeline_add_library(report SOURCES
  src/Base64.cpp
  src/Html.cpp
  src/ProfilePlot.cpp
  src/RouteProfile.cpp
  src/RunReport.cpp)
target_link_libraries(ridgeline_report PUBLIC ridgeline::grid ridgeline::raster PRIVATE ridgeline::run nlohmann_json::nlohmann_json)
