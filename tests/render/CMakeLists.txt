# Tests of ridgeline::render are added here.
