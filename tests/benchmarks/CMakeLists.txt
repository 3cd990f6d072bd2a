# Benchmarks: programs that print a table with ratios against a peer measured in the same run.
find_package(nlohmann_json 3 REQUIRED)
add_executable(bench_render bench_render.cpp)
target_link_libraries(bench_render PRIVATE ridgeline::render nlohmann_json::nlohmann_json ridgeline_warnings)
