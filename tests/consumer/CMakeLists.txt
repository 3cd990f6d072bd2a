# A separate project that uses an installed ridgeline through find_package(), as a user would.
cmake_minimum_required(VERSION 3.22)
project(ridgeline_consumer LANGUAGES CXX)
find_package(ridgeline 0.1 REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE ridgeline::planning ridgeline::report ridgeline::run ridgeline::pipeline)
