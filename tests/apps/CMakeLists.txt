# Tests of ridgeline::apps (the command-line code, called in-process).
find_package(nlohmann_json 3 REQUIRED)
ridgeline_add_test(test_render_command
  SOURCES test_render_command.cpp
  LIBS ridgeline_cli nlohmann_json::nlohmann_json)
