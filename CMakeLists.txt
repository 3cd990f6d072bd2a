cmake_minimum_required(VERSION 3.22)
# C is needed because PCL's config pulls in VTK, whose targets reference MPI::MPI_C.
project(ridgeline VERSION 0.1.0 DESCRIPTION "Route planning for ground vehicles over mountainous terrain"
        LANGUAGES C CXX)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(BUILD_SHARED_LIBS "Build ridgeline's libraries as shared libraries" ON)
option(RIDGELINE_BUILD_TESTS "Build the GoogleTest suite" ON)
option(RIDGELINE_BUILD_BENCHMARKS "Build the benchmarks" ON)
option(RIDGELINE_BUILD_FUZZERS "Build the libFuzzer harnesses (clang; instruments everything)" OFF)
set(RIDGELINE_SANITIZE "" CACHE STRING "Sanitizers for a checking build, e.g. address,undefined")

set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)

include(GNUInstallDirs)
set(CMAKE_INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")

# Warnings travel through this target, never through global flags. It is linked as
# $<BUILD_INTERFACE:...> so it is not part of the exported package.
add_library(ridgeline_warnings INTERFACE)
target_compile_options(ridgeline_warnings INTERFACE
  $<$<CXX_COMPILER_ID:GNU,Clang>:-Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor>)

list(APPEND CMAKE_MODULE_PATH "${CMAKE_CURRENT_SOURCE_DIR}/cmake")
include(RidgelineModule)

# A checking build instruments every target of this project the same way, so these flags are
# directory-wide on purpose (a sanitizer build is a separate build directory).
if(RIDGELINE_BUILD_FUZZERS)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "RIDGELINE_BUILD_FUZZERS needs clang (CC=clang CXX=clang++)")
  endif()
  if(NOT RIDGELINE_SANITIZE)
    set(RIDGELINE_SANITIZE "address,undefined")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()
if(RIDGELINE_SANITIZE)
  add_compile_options(-fsanitize=${RIDGELINE_SANITIZE} -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=${RIDGELINE_SANITIZE})
endif()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)

add_subdirectory(grid)
add_subdirectory(raster)
add_subdirectory(run)
add_subdirectory(terrain)
add_subdirectory(planning)
add_subdirectory(render)
add_subdirectory(report)
add_subdirectory(pipeline)
add_subdirectory(apps)

if(RIDGELINE_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

# ---- Installation and the exported CMake package ----------------------------------------------
include(CMakePackageConfigHelpers)
set(RIDGELINE_CMAKE_DIR "${CMAKE_INSTALL_LIBDIR}/cmake/ridgeline")
install(EXPORT ridgelineTargets NAMESPACE ridgeline:: DESTINATION "${RIDGELINE_CMAKE_DIR}")
configure_package_config_file(cmake/ridgelineConfig.cmake.in
  "${CMAKE_CURRENT_BINARY_DIR}/ridgelineConfig.cmake" INSTALL_DESTINATION "${RIDGELINE_CMAKE_DIR}")
write_basic_package_version_file("${CMAKE_CURRENT_BINARY_DIR}/ridgelineConfigVersion.cmake"
  COMPATIBILITY SameMinorVersion)
install(FILES "${CMAKE_CURRENT_BINARY_DIR}/ridgelineConfig.cmake"
              "${CMAKE_CURRENT_BINARY_DIR}/ridgelineConfigVersion.cmake"
        DESTINATION "${RIDGELINE_CMAKE_DIR}")
