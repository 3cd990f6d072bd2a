find_package(GTest REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
include(GoogleTest)

# ridgeline_add_test(<name> SOURCES ... LIBS ...): a GoogleTest executable registered with CTest.
# Tests run from the build directory; RIDGELINE_SOURCE_DIR points at the repository for tests that
# read shipped files (tests/data/, data/). Their scratch files (::testing::TempDir()) go under the
# build directory, so that two builds' test runs on one machine never share them.
set(RIDGELINE_TEST_TMPDIR "${CMAKE_BINARY_DIR}/test-tmp/")
file(MAKE_DIRECTORY "${RIDGELINE_TEST_TMPDIR}")
function(ridgeline_add_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS;LABELS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_compile_features(${name} PRIVATE cxx_std_17)  # also for tests that link no ridgeline library
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} GTest::gtest GTest::gtest_main ridgeline_warnings)
  target_compile_definitions(${name} PRIVATE RIDGELINE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS "${ARG_LABELS}" ENVIRONMENT
                       "TEST_TMPDIR=${RIDGELINE_TEST_TMPDIR}")
  add_dependencies(${name} ridgeline_import)  # threaded tests import through it
endfunction()

add_subdirectory(grid)
add_subdirectory(planning)
add_subdirectory(terrain)
add_subdirectory(run)
add_subdirectory(render)
add_subdirectory(report)
add_subdirectory(apps)
if(RIDGELINE_BUILD_BENCHMARKS)
  add_subdirectory(benchmarks)
endif()
if(RIDGELINE_BUILD_FUZZERS)
  add_subdirectory(fuzz)
endif()

# `cmake --install` + find_package(ridgeline) from a separate project (tests/consumer).
add_test(NAME install_and_consume
         COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${PROJECT_BINARY_DIR} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
                 -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/consumer_work -P ${CMAKE_CURRENT_SOURCE_DIR}/consumer/run_consumer_test.cmake)
set_tests_properties(install_and_consume PROPERTIES LABELS install)

# Module boundaries (issue 15): render and report read a run directory through the light raster
# library, so loading them maps no point-cloud, mesh, OcTree, GDAL or YAML library; planning needs Eigen
# and the grid core only; the grid core needs the C++ runtime alone, and raster adds libpng.
if(BUILD_SHARED_LIBS)
  set(heavy "pcl|vtk|octomap|octomath|gdal|proj|assimp|ridgeline_terrain")
  set(above_raster "ridgeline_(planning|render|report|pipeline)|yaml")
  set(forbidden_render "${heavy}|yaml")
  set(forbidden_report "${heavy}|yaml")
  set(forbidden_planning "${heavy}|ridgeline_raster|png")
  set(forbidden_raster "${heavy}|${above_raster}")
  set(forbidden_run "${heavy}|${above_raster}|osmesa|libGL|LLVM")
  set(forbidden_grid "${heavy}|${above_raster}|ridgeline_raster|png|json")
  foreach(lib render report planning raster grid run)
    add_test(NAME boundary_${lib}
             COMMAND ${CMAKE_COMMAND} -DLIB=$<TARGET_FILE:ridgeline_${lib}> "-DFORBIDDEN=${forbidden_${lib}}"
                     -P ${CMAKE_CURRENT_SOURCE_DIR}/boundaries/check_links.cmake)
    set_tests_properties(boundary_${lib} PROPERTIES LABELS boundaries)
  endforeach()
endif()
