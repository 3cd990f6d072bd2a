// XYZ text point clouds (hand-written parser).
#include "FuzzFile.hpp"
#include "FuzzLimits.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const ridgeline::fuzz::FuzzFile file(data, size, ".xyz");
  (void)ridgeline::terrain::read_xyz(file.path(), ridgeline::fuzz::small_load_options());
  return 0;
}
