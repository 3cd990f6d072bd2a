# Tests of ridgeline::render are added here.
ridgeline_add_test(test_font
  SOURCES test_font.cpp
  LIBS ridgeline::render
  LABELS render)
