# Benchmarks: programs that print a table (and ratios against a peer in the same run). Not tests.
add_executable(bench_local_planning bench_local_planning.cpp)
target_link_libraries(bench_local_planning PRIVATE ridgeline::planning ridgeline_warnings)
