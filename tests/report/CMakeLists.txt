# Tests of ridgeline::report (report.html of a run directory built in a temporary folder).
ridgeline_add_test(test_run_report
  SOURCES test_run_report.cpp
  LIBS ridgeline::report ridgeline::terrain
  LABELS report)

# `ridgeline report` on a run written by `ridgeline simulate`.
ridgeline_add_test(test_report_cli
  SOURCES test_report_cli.cpp
  LABELS report cli)
target_compile_definitions(test_report_cli PRIVATE RIDGELINE_EXE="$<TARGET_FILE:ridgeline>")
add_dependencies(test_report_cli ridgeline)
