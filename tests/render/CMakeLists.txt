# Tests of ridgeline::render. They need an OSMesa context (llvmpipe): no display.
find_package(nlohmann_json 3 REQUIRED)
ridgeline_add_test(test_render
  SOURCES test_camera.cpp test_font.cpp test_run_data.cpp test_replay_renderer.cpp
  LIBS ridgeline::render ridgeline::terrain nlohmann_json::nlohmann_json
  LABELS render)
