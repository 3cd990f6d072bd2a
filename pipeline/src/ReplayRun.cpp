#include "ridgeline/pipeline/ReplayRun.hpp"

#include <yaml-cpp/yaml.h>

#include <filesystem>
#include <optional>

namespace ridgeline::pipeline {
namespace {

Error parse_error(const std::string& message) { return Error{ErrorCode::kParse, message}; }

// The scene file's `camera:` (or `render: camera:`) mapping, if there is one.
Expected<std::optional<run::CameraPose>> camera_from_scene(const std::string& path) {
  try {
    const YAML::Node root = YAML::LoadFile(path);
    // (Assigning to a YAML::Node that came from a missing key throws: pick the node first.)
    const bool top_level = static_cast<bool>(root["camera"]);
    const bool in_render = !top_level && root["render"] && root["render"].IsMap() && root["render"]["camera"];
    if (!top_level && !in_render) {
      return std::optional<run::CameraPose>{};
    }
    const YAML::Node cam = top_level ? root["camera"] : root["render"]["camera"];
    run::CameraPose pose;
    const YAML::Node eye = cam["eye"];
    const YAML::Node target = cam["target"];
    if (!eye || !target || eye.size() != 3 || target.size() != 3) {
      return parse_error(path + ": camera: needs eye: [x, y, z] and target: [x, y, z]");
    }
    pose.eye_m = {eye[0].as<double>(), eye[1].as<double>(), eye[2].as<double>()};
    pose.target_m = {target[0].as<double>(), target[1].as<double>(), target[2].as<double>()};
    if (cam["fov_deg"]) {
      pose.fov_deg = cam["fov_deg"].as<double>();
    }
    return std::optional<run::CameraPose>{pose};
  } catch (const YAML::Exception& e) {
    return parse_error(path + ": " + e.what());
  }
}

bool is_file(const std::string& path) {
  std::error_code ec;
  return std::filesystem::is_regular_file(path, ec);
}

}  // namespace

Expected<run::RunRecord> read_run_for_replay(const std::string& directory) {
  Expected<run::RunRecord> run = run::read_run_record(directory);
  if (!run || run->fixed_camera || run->scene_path.empty()) {
    return run;
  }
  std::string scene = run->scene_path;
  if (!is_file(scene) && scene.front() != '/') {
    scene = directory + "/" + run->scene_path;
  }
  if (is_file(scene)) {
    Expected<std::optional<run::CameraPose>> pose = camera_from_scene(scene);
    if (!pose) {
      return pose.error();
    }
    run->fixed_camera = *pose;
  }
  return run;
}

}  // namespace ridgeline::pipeline
