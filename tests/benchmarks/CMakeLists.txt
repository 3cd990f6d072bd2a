# Benchmarks: programs that print tables with ratios against a peer measured in the same run.
find_package(Boost 1.74 REQUIRED COMPONENTS graph)
add_executable(bench_planner bench_planner.cpp)
target_link_libraries(bench_planner PRIVATE ridgeline::planning Boost::graph ridgeline_warnings)
# A small run of every benchmark is a test, so they keep working; the real figures come from
# running them by hand with their default sizes (see README).
add_test(NAME bench_planner_small COMMAND bench_planner --size 256 --queries 5)
