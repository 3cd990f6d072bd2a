// Moving AI map and scenario parsers. The first byte chooses which one reads the rest.
#include "FuzzFile.hpp"
#include "ridgeline/terrain/OccupancyMap.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) {
    return 0;
  }
  const ridgeline::fuzz::FuzzFile file(data + 1, size - 1, (data[0] & 1) != 0 ? ".map" : ".scen");
  if ((data[0] & 1) != 0) {
    (void)ridgeline::terrain::load_movingai_map(file.path());
  } else {
    (void)ridgeline::terrain::load_movingai_scenario(file.path());
  }
  return 0;
}
