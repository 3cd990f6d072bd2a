// OctoMap files (.bt binary and .ot full OcTree) to a ground grid. The first byte chooses the
// extension; the rest is the file.
#include "FuzzFile.hpp"
#include "FuzzLimits.hpp"
#include "ridgeline/terrain/OctreeGround.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) {
    return 0;
  }
  const ridgeline::fuzz::FuzzFile file(data + 1, size - 1, (data[0] & 1) != 0 ? ".ot" : ".bt");
  ridgeline::terrain::OctreeGroundParams params;
  params.max_cells = std::size_t{1} << 16;  // small: each run allocates the whole ground grid
  (void)ridgeline::terrain::read_octree_ground(file.path(), params);
  return 0;
}
