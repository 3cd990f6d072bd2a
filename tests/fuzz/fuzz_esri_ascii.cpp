// ESRI ASCII grid reader, with a small cell limit.
#include "FuzzFile.hpp"
#include "ridgeline/terrain/EsriAscii.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const ridgeline::fuzz::FuzzFile file(data, size, ".asc");
  (void)ridgeline::terrain::read_esri_ascii(file.path(), std::size_t{1} << 20);
  return 0;
}
