# Tests of ridgeline::apps are added here.
