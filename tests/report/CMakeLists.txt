# Tests of ridgeline::report (report.html of a run directory built in a temporary folder).
ridgeline_add_test(test_run_report
  SOURCES test_run_report.cpp
  LIBS ridgeline::report ridgeline::terrain
  LABELS report)
