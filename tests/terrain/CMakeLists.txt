# Tests of ridgeline::terrain are added here.
