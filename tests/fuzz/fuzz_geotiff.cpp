// GeoTIFF rasters through GDAL, with a small cell limit.
#include "FuzzFile.hpp"
#include "FuzzLimits.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const ridgeline::fuzz::FuzzFile file(data, size, ".tif");
  (void)ridgeline::terrain::read_geotiff(file.path(), ridgeline::fuzz::kMaxCells);
  return 0;
}
