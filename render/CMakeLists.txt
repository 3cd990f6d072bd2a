# ridgeline::render: figures and the off-screen OSMesa replay renderer. OpenGL and OSMesa stay
# private: the public headers include none of them. It reads a run directory through the light
# ridgeline::run (RunRecord) and ridgeline::raster (ESRI ASCII text, PNG), so no PCL, VTK, OctoMap, GDAL or assimp is linked;
# the caller loads the vehicle model (pipeline::load_vehicle_model).
find_package(PkgConfig REQUIRED)
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
find_package(Threads REQUIRED)

ridgeline_add_library(render SOURCES
  src/Camera.cpp
  src/Canvas.cpp
  src/ColorMap.cpp
  src/EdgeSmoothing.cpp
  src/Font.cpp
  src/FrameWriter.cpp
  src/GlBuffers.cpp
  src/GlContext.cpp
  src/GridFigure.cpp
  src/Overlays.cpp
  src/Replay.cpp
  src/ReplayRenderer.cpp
  src/TerrainFigures.cpp
  src/TerrainSurface.cpp
  src/VehicleModel.cpp)
target_link_libraries(ridgeline_render PUBLIC ridgeline::grid ridgeline::raster ridgeline::run
                                       PRIVATE Threads::Threads PkgConfig::OSMESA)
install(DIRECTORY "${PROJECT_SOURCE_DIR}/data/models" DESTINATION "${CMAKE_INSTALL_DATADIR}/ridgeline")
