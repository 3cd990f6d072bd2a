#pragma once

namespace ridgeline::cli {

//! data/scenes/demo.yaml as it was when the executable was built (so `ridgeline demo` needs no files).
const char* demo_scene_yaml();

}  // namespace ridgeline::cli
