find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(yaml-cpp REQUIRED)

# The command-line code is a static library so that tests can call it directly.
add_library(ridgeline_cli STATIC
  cli/BenchCommand.cpp
  cli/Cli.cpp
  cli/GridCommand.cpp
  cli/Limits.cpp
  cli/MapInput.cpp
  cli/MovingAiCommand.cpp
  cli/PlanCommand.cpp
  cli/PlanJson.cpp
  cli/RenderCommand.cpp
  cli/SceneFile.cpp
  cli/SearchOptions.cpp
  cli/SimulateCommand.cpp
  cli/TerrainFigures.cpp
  cli/TerrainGenCommand.cpp
  cli/TerrainProgress.cpp
  cli/VehicleConfig.cpp)
target_include_directories(ridgeline_cli PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_features(ridgeline_cli PUBLIC cxx_std_17)
target_link_libraries(ridgeline_cli
  PUBLIC ridgeline::planning ridgeline::terrain ridgeline::render CLI11::CLI11 nlohmann_json::nlohmann_json
  PRIVATE ridgeline_warnings yaml-cpp)

add_executable(ridgeline main.cpp)
target_link_libraries(ridgeline PRIVATE ridgeline_cli ridgeline_warnings)
install(TARGETS ridgeline RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
