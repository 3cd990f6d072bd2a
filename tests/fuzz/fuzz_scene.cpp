// Scene YAML: a thin wrapper around the CLI's scene reader (it only parses; it loads no map).
// Bad input must come back as an Error: any exception escaping is a finding.
#include "FuzzFile.hpp"
#include "cli/SceneFile.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const ridgeline::fuzz::FuzzFile file(data, size, ".yaml");
  (void)ridgeline::cli::read_scene_file(file.path());
  return 0;
}
