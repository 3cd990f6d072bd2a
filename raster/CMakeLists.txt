# ridgeline::raster: the light raster files a run directory holds (ESRI ASCII grids as text, PNG),
# for render and report: libpng only, no GDAL, PROJ, PCL or assimp. Namespace ridgeline::raster.
find_package(PNG REQUIRED)
ridgeline_add_library(raster SOURCES
  src/EsriAscii.cpp
  src/Image.cpp)
target_link_libraries(ridgeline_raster PUBLIC ridgeline::grid PRIVATE PNG::PNG)
