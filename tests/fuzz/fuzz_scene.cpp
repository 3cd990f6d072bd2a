// Scene files (ridgeline::pipeline::parse_scene): any text must give a Scene or an Error, never a
// crash, a hang or an exception. Relative paths resolve into the fuzzer's private folder.
#include <string>

#include "FuzzFile.hpp"
#include "ridgeline/pipeline/Scene.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  (void)ridgeline::pipeline::parse_scene(text, "fuzz.yaml", ridgeline::fuzz::fuzz_dir());
  return 0;
}
