# ridgeline::terrain: everything that reads terrain and maps from files, and the traversability
# pipeline. Heavy dependencies are PRIVATE and each is included by one .cpp file only.
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(Threads REQUIRED)
# PCL's config pulls in VTK, whose targets reference MPI::MPI_C (Debian 12): find MPI first.
find_package(MPI COMPONENTS C)
find_package(PCL 1.10 REQUIRED COMPONENTS common io filters segmentation)
find_package(octomap REQUIRED)
find_package(assimp REQUIRED)
find_package(GDAL REQUIRED)
# The import child's code (terrain/src/ChildProcess.hpp), compiled once for the library and the
# import helper: assimp and PCL's I/O only, so that the helper starts fast.
add_library(ridgeline_import_work OBJECT src/ChildProcess.cpp src/ImportWork.cpp)
target_include_directories(ridgeline_import_work PRIVATE include ${PROJECT_SOURCE_DIR}/grid/include)
target_include_directories(ridgeline_import_work SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
target_link_libraries(ridgeline_import_work PRIVATE Eigen3::Eigen assimp::assimp ridgeline_warnings)
target_compile_features(ridgeline_import_work PRIVATE cxx_std_17)
ridgeline_add_library(terrain SOURCES
  $<TARGET_OBJECTS:ridgeline_import_work>
  src/CloudFilter.cpp
  src/EsriAsciiPrj.cpp
  src/Features.cpp
  src/GdalIo.cpp
  src/Georeference.cpp
  src/GridDirectory.cpp
  src/LasIo.cpp
  src/MeshIo.cpp
  src/OccupancyMap.cpp
  src/OctreeGround.cpp
  src/PcdIo.cpp
  src/PclIo.cpp
  src/PlyBody.cpp
  src/PlyHeader.cpp
  src/PointCloud.cpp
  src/Rasterize.cpp
  src/RouteIo.cpp
  src/SyntheticTerrain.cpp
  src/TerrainIo.cpp
  src/TerrainPipeline.cpp
  src/Traversability.cpp
  src/XyzIo.cpp)
target_link_libraries(ridgeline_terrain PUBLIC ridgeline::grid ridgeline::raster
  PRIVATE yaml-cpp nlohmann_json::nlohmann_json Threads::Threads ${PCL_COMMON_LIBRARIES} ${PCL_IO_LIBRARIES}
          ${PCL_FILTERS_LIBRARIES} ${PCL_SEGMENTATION_LIBRARIES}
          ${OCTOMAP_LIBRARIES} assimp::assimp GDAL::GDAL)
target_include_directories(ridgeline_terrain SYSTEM PRIVATE ${PCL_INCLUDE_DIRS} ${OCTOMAP_INCLUDE_DIRS})
target_link_libraries(ridgeline_terrain PRIVATE ${CMAKE_DL_LIBS})

# ridgeline-import: the process a threaded caller runs its imports in (terrain/src/ChildProcess.hpp).
# The library finds it beside itself (this build tree) or in libexec/ridgeline/ (an installed tree).
file(RELATIVE_PATH helper_from_libdir "${CMAKE_INSTALL_FULL_LIBDIR}" "${CMAKE_INSTALL_FULL_LIBEXECDIR}/ridgeline")
file(RELATIVE_PATH libdir_from_helper "${CMAKE_INSTALL_FULL_LIBEXECDIR}/ridgeline" "${CMAKE_INSTALL_FULL_LIBDIR}")
target_compile_definitions(ridgeline_import_work PRIVATE RIDGELINE_HELPER_FROM_LIBDIR="${helper_from_libdir}")
add_executable(ridgeline_import tools/ridgeline_import.cpp $<TARGET_OBJECTS:ridgeline_import_work>)
target_include_directories(ridgeline_import PRIVATE src include ${PROJECT_SOURCE_DIR}/grid/include)
target_compile_features(ridgeline_import PRIVATE cxx_std_17)
target_link_libraries(ridgeline_import PRIVATE Eigen3::Eigen assimp::assimp ${PCL_IO_LIBRARIES} ${CMAKE_DL_LIBS}
                                               ridgeline_warnings)
set_target_properties(ridgeline_import PROPERTIES OUTPUT_NAME ridgeline-import
  RUNTIME_OUTPUT_DIRECTORY "${CMAKE_CURRENT_BINARY_DIR}" INSTALL_RPATH "$ORIGIN/${libdir_from_helper}")
target_link_options(ridgeline_import PRIVATE "LINKER:--as-needed")  # of PCL's long link list, what it uses
install(TARGETS ridgeline_import RUNTIME DESTINATION "${CMAKE_INSTALL_LIBEXECDIR}/ridgeline")
