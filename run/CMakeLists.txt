# ridgeline::run: the run directory as one type, RunRecord (trajectory, obstacles, events, plans,
# metrics, camera, cost and elevation grids), with its reader. render, report and `ridgeline
# render` read runs through it. Light: the grid core, raster (ESRI ASCII) and JSON only.
find_package(nlohmann_json 3 REQUIRED)
ridgeline_add_library(run SOURCES
  src/RunRecord.cpp)
# nlohmann_json is public: RunJson.hpp hands run.json to viewers as a document.
target_link_libraries(ridgeline_run PUBLIC ridgeline::grid ridgeline::raster nlohmann_json::nlohmann_json)
