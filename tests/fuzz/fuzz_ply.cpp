// PLY, both ways ridgeline reads it: as a point cloud (PCL) and as a mesh (assimp).
// The first byte chooses the reader; the rest is the file.
#include "FuzzFile.hpp"
#include "FuzzLimits.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) {
    return 0;
  }
  const ridgeline::fuzz::FuzzFile file(data + 1, size - 1, ".ply");
  if ((data[0] & 1) != 0) {
    (void)ridgeline::terrain::read_mesh(file.path(), ridgeline::fuzz::small_load_options());
  } else {
    (void)ridgeline::terrain::read_ply_cloud(file.path(), ridgeline::fuzz::small_load_options());
  }
  return 0;
}
