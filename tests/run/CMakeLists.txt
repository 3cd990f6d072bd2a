# Tests of ridgeline::run: the run directory's reader (and nothing heavier linked).
find_package(nlohmann_json 3 REQUIRED)
ridgeline_add_test(test_run
  SOURCES test_run_record.cpp
  LIBS ridgeline::run nlohmann_json::nlohmann_json
  LABELS run)
