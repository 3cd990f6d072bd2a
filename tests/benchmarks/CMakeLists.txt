# Benchmarks: programs that print a table and ratios against a peer measured in the same run.
find_package(MPI COMPONENTS C)
find_package(PCL 1.10 REQUIRED COMPONENTS common filters)
add_executable(bench_terrain bench_terrain.cpp)
target_link_libraries(bench_terrain PRIVATE ridgeline::terrain ${PCL_COMMON_LIBRARIES} ${PCL_FILTERS_LIBRARIES} ridgeline_warnings)
target_include_directories(bench_terrain SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
