// map_server YAML: the input is the YAML; `image: map.pgm` names a small valid PGM beside it.
#include <cstdio>

#include "FuzzFile.hpp"
#include "ridgeline/terrain/OccupancyMap.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const std::string image = [] {
    const std::string path = ridgeline::fuzz::fuzz_dir() + "/map.pgm";
    if (std::FILE* f = std::fopen(path.c_str(), "wb")) {
      std::fputs("P2\n3 2\n255\n0 128 254\n254 205 0\n", f);
      std::fclose(f);
    }
    return path;
  }();
  (void)image;
  const ridgeline::fuzz::FuzzFile file(data, size, ".yaml");
  (void)ridgeline::terrain::load_map_server(file.path());
  return 0;
}
