# ridgeline::render: figures and the off-screen OSMesa replay renderer. OpenGL and OSMesa stay
# private: the public headers include none of them. The vehicle model is read through
# terrain::read_mesh (assimp in a child process), so assimp is not linked here.
find_package(PkgConfig REQUIRED)
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
find_package(nlohmann_json 3 REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(Threads REQUIRED)

ridgeline_add_library(render SOURCES
  src/Camera.cpp
  src/Canvas.cpp
  src/ColorMap.cpp
  src/EdgeSmoothing.cpp
  src/Font.cpp
  src/FrameWriter.cpp
  src/GlContext.cpp
  src/GridFigure.cpp
  src/Replay.cpp
  src/ReplayRenderer.cpp
  src/RunData.cpp
  src/TerrainSurface.cpp
  src/VehicleModel.cpp)
target_link_libraries(ridgeline_render PUBLIC ridgeline::terrain
                                       PRIVATE Threads::Threads PkgConfig::OSMESA nlohmann_json::nlohmann_json yaml-cpp)
# The default vehicle model when RenderParams::vehicle_model_path is empty.
target_compile_definitions(ridgeline_render PRIVATE
  RIDGELINE_DEFAULT_VEHICLE_MODEL="${PROJECT_SOURCE_DIR}/data/models/rover.obj"
  RIDGELINE_INSTALLED_VEHICLE_MODEL="${CMAKE_INSTALL_FULL_DATADIR}/ridgeline/models/rover.obj")
install(DIRECTORY "${PROJECT_SOURCE_DIR}/data/models" DESTINATION "${CMAKE_INSTALL_DATADIR}/ridgeline")
