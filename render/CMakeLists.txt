# ridgeline::render: figures and (later) the off-screen OSMesa replay renderer.
ridgeline_add_library(render SOURCES
  src/Canvas.cpp
  src/Font.cpp
  src/GridFigure.cpp)
target_link_libraries(ridgeline_render PUBLIC ridgeline::terrain)
