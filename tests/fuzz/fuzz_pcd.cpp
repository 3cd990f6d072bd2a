// PCD (ascii, binary, binary_compressed) through ridgeline's header check and PCL.
#include "FuzzFile.hpp"
#include "FuzzLimits.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const ridgeline::fuzz::FuzzFile file(data, size, ".pcd");
  (void)ridgeline::terrain::read_pcd(file.path(), ridgeline::fuzz::small_load_options());
  return 0;
}
