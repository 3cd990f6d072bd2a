find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(yaml-cpp REQUIRED)

# `ridgeline demo` carries its scene in the executable, so it runs from any directory.
set(demo_scene "${PROJECT_SOURCE_DIR}/data/scenes/demo.yaml")
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS "${demo_scene}")
file(READ "${demo_scene}" RIDGELINE_DEMO_SCENE)
configure_file(cli/DemoScene.cpp.in "${CMAKE_CURRENT_BINARY_DIR}/DemoScene.cpp" @ONLY)

# The command-line code is a static library so that tests can call it directly.
add_library(ridgeline_cli STATIC
  cli/BenchCommand.cpp
  cli/CheckCommand.cpp
  cli/Cli.cpp
  cli/GridCommand.cpp
  cli/Limits.cpp
  cli/MapInput.cpp
  cli/MovingAiCommand.cpp
  cli/PlanCommand.cpp
  cli/RenderCommand.cpp
  cli/ReportCommand.cpp
  cli/SearchOptions.cpp
  cli/RunCommand.cpp
  ${CMAKE_CURRENT_BINARY_DIR}/DemoScene.cpp
  cli/TerrainGenCommand.cpp
  cli/TerrainProgress.cpp
  cli/VehicleConfig.cpp)
target_include_directories(ridgeline_cli PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_features(ridgeline_cli PUBLIC cxx_std_17)
target_link_libraries(ridgeline_cli
  PUBLIC ridgeline::pipeline ridgeline::report ridgeline::planning ridgeline::terrain ridgeline::render CLI11::CLI11
         nlohmann_json::nlohmann_json
  PRIVATE ridgeline_warnings yaml-cpp)

add_executable(ridgeline main.cpp)
target_link_libraries(ridgeline PRIVATE ridgeline_cli ridgeline_warnings)
add_dependencies(ridgeline ridgeline_import)  # the import helper of threaded commands
install(TARGETS ridgeline RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
