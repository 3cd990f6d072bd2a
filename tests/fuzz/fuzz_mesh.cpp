// Mesh import through assimp. The first byte chooses the file name's extension (assimp picks its
// importer by extension first, then by content); the rest is the file.
#include "FuzzFile.hpp"
#include "FuzzLimits.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const char* const kExtensions[] = {".obj", ".stl", ".gltf", ".glb", ".off", ".dae", ".ply", ".mesh"};
  if (size == 0) {
    return 0;
  }
  const ridgeline::fuzz::FuzzFile file(data + 1, size - 1, kExtensions[data[0] % 8]);
  (void)ridgeline::terrain::read_mesh(file.path(), ridgeline::fuzz::small_load_options());
  return 0;
}
