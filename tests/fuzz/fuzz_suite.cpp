// Suite files (ridgeline::pipeline::load_suite): any text must give a Suite or an Error. A valid
// scene `s.yaml` (generated terrain) lies beside the input so that cases, overrides, seeds and
// routes are merged into a real scene.
#include <cstdio>
#include <string>

#include "FuzzFile.hpp"
#include "ridgeline/pipeline/Suite.hpp"

namespace {
void write_scene_once() {
  static const bool written = [] {
    if (std::FILE* f = std::fopen((ridgeline::fuzz::fuzz_dir() + "/s.yaml").c_str(), "wb")) {
      std::fputs(
          "terrain:\n  generator: {seed: 1, size_m: 20}\nstart: [2, 2]\ngoal: [15, 15]\n"
          "vehicle: {max_speed_mps: 1.5}\nrender: {cameras: [top]}\n",
          f);
      std::fclose(f);
    }
    return true;
  }();
  (void)written;
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  write_scene_once();
  const ridgeline::fuzz::FuzzFile file(data, size, ".yaml");
  (void)ridgeline::pipeline::load_suite(file.path());
  return 0;
}
