// LAS 1.2-1.4 point clouds (hand-written binary reader).
#include "FuzzFile.hpp"
#include "FuzzLimits.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const ridgeline::fuzz::FuzzFile file(data, size, ".las");
  (void)ridgeline::terrain::read_las(file.path(), ridgeline::fuzz::small_load_options());
  return 0;
}
