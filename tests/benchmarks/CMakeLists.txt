# Benchmarks: programs that print tables with ratios against a peer measured in the same run.
find_package(Boost 1.74 REQUIRED COMPONENTS graph)
add_executable(bench_planner bench_planner.cpp)
target_link_libraries(bench_planner PRIVATE ridgeline::planning Boost::graph ridgeline_warnings)
# A small run of every benchmark is a test, so they keep working; the real figures come from
# running them by hand with their default sizes (see docs/testing.md).
add_test(NAME bench_planner_small COMMAND bench_planner --size 256 --queries 5)


# Terrain: 10-million-point cloud read from binary PLY against PCL loadPLYFile, then to cost grid,
# binning against PCL VoxelGrid.
find_package(MPI COMPONENTS C)
find_package(PCL 1.10 REQUIRED COMPONENTS common filters io)
add_executable(bench_terrain bench_terrain.cpp)
target_link_libraries(bench_terrain PRIVATE ridgeline::terrain ridgeline::pipeline ${PCL_COMMON_LIBRARIES} ${PCL_FILTERS_LIBRARIES}
                      ${PCL_IO_LIBRARIES} ridgeline_warnings)
target_include_directories(bench_terrain SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
# Every section at CI-smoke size (a tenth of the points, one run): the figures are not checked.
add_test(NAME bench_terrain_quick COMMAND bench_terrain --quick --dir ${CMAKE_CURRENT_BINARY_DIR})
# Benchmarks: programs that print a table (and ratios against a peer in the same run). Not tests.
add_executable(bench_local_planning bench_local_planning.cpp)
target_link_libraries(bench_local_planning PRIVATE ridgeline::planning ridgeline_warnings)
# Benchmarks: programs that print a table with ratios against a peer measured in the same run.
find_package(nlohmann_json 3 REQUIRED)
add_executable(bench_render bench_render.cpp)
target_link_libraries(bench_render PRIVATE ridgeline::render ridgeline::pipeline nlohmann_json::nlohmann_json ridgeline_warnings)
