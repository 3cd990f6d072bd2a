// PNG (libpng) and PGM readers, with a small pixel limit so that lying headers cannot exhaust memory.
#include "FuzzFile.hpp"
#include "ridgeline/raster/Image.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const ridgeline::fuzz::FuzzFile file(data, size, ".img");
  (void)ridgeline::raster::read_image(file.path(), std::size_t{1} << 22);
  return 0;
}
