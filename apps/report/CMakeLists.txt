# ridgeline::report: the self-contained report.html of a run directory. Reads the run's files with
# ridgeline::terrain (ESRI ASCII grids, atomic writes) and nlohmann-json (private); no OpenGL.
find_package(nlohmann_json 3 REQUIRED)

ridgeline_add_library(report SOURCES
  src/Base64.cpp
  src/Html.cpp
  src/ProfilePlot.cpp
  src/RouteProfile.cpp
  src/RunReport.cpp)
target_link_libraries(ridgeline_report PUBLIC ridgeline::terrain PRIVATE nlohmann_json::nlohmann_json)
