# Tests of ridgeline::render. They need an OSMesa context (llvmpipe): no display.
find_package(nlohmann_json 3 REQUIRED)
ridgeline_add_test(test_render
  SOURCES test_camera.cpp test_font.cpp test_overlays.cpp test_replay_renderer.cpp
  LIBS ridgeline::render ridgeline::terrain nlohmann_json::nlohmann_json
  LABELS render)
# test_overlays draws the private overlays (render/src/Overlays.hpp) without a GL context.
target_include_directories(test_render PRIVATE ${PROJECT_SOURCE_DIR}/render/src)
