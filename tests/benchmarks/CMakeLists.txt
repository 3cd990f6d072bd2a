# Tests of ridgeline::benchmarks are added here.
