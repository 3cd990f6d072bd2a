# ridgeline::pipeline: the library facade. Scene files, the ground of a scene (map, terrain scan or
# generator), SceneRunner (terrain -> grid -> plan -> simulation -> run directory -> replay) and
# offline test suites. The `ridgeline` command is built on it.
find_package(nlohmann_json 3 REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(Threads REQUIRED)
ridgeline_add_library(pipeline SOURCES
  src/DynamicBench.cpp
  src/PlanOutput.cpp
  src/ReplayRun.cpp
  src/RunOutputs.cpp
  src/SceneJson.cpp
  src/SceneParser.cpp
  src/SceneRunner.cpp
  src/Suite.cpp
  src/VehicleFile.cpp
  src/VehicleModel.cpp)
target_link_libraries(ridgeline_pipeline
  PUBLIC ridgeline::planning ridgeline::terrain ridgeline::render ridgeline::report
  PRIVATE nlohmann_json::nlohmann_json yaml-cpp Threads::Threads)
# The default vehicle model for load_vehicle_model("").
target_compile_definitions(ridgeline_pipeline PRIVATE
  RIDGELINE_DEFAULT_VEHICLE_MODEL="${PROJECT_SOURCE_DIR}/data/models/rover.obj"
  RIDGELINE_INSTALLED_VEHICLE_MODEL="${CMAKE_INSTALL_FULL_DATADIR}/ridgeline/models/rover.obj")
