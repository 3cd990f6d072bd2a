// pipeline::read_run_for_replay: a run directory for `ridgeline render`, with the scene file's camera
// for runs whose run.json does not record one (render itself reads no scene YAML).
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>
#include <string>

#include "../common/SyntheticRun.hpp"
#include "ridgeline/pipeline/ReplayRun.hpp"

namespace ridgeline::pipeline {
namespace {

std::string synthetic_run(const std::string& name) {
  const std::string dir = (std::filesystem::temp_directory_path() / ("ridgeline_replay_run_" + name)).string();
  std::filesystem::remove_all(dir);
  testing::SyntheticRunSpec spec;
  spec.cells = 20;
  spec.steps = 10;
  testing::write_synthetic_run(dir, spec);  // run.json: "scene": "scene.yaml", no "camera"
  return dir;
}

TEST(ReplayRun, TakesTheSceneCameraWhenRunJsonHasNone) {
  const std::string dir = synthetic_run("scene_camera");
  std::ofstream(dir + "/scene.yaml") << "camera:\n  eye: [1, 2, 30]\n  target: [4, 5, 0]\n  fov_deg: 40\n";
  Expected<run::RunRecord> run = read_run_for_replay(dir);
  ASSERT_TRUE(run) << run.error().message;
  ASSERT_TRUE(run->fixed_camera);
  EXPECT_DOUBLE_EQ(run->fixed_camera->eye_m.z(), 30.0);
  EXPECT_DOUBLE_EQ(run->fixed_camera->target_m.x(), 4.0);
  EXPECT_DOUBLE_EQ(run->fixed_camera->fov_deg, 40.0);
  // Under `render:` too.
  std::ofstream(dir + "/scene.yaml") << "render:\n  camera:\n    eye: [0, 0, 12]\n    target: [1, 1, 0]\n";
  run = read_run_for_replay(dir);
  ASSERT_TRUE(run) << run.error().message;
  ASSERT_TRUE(run->fixed_camera);
  EXPECT_DOUBLE_EQ(run->fixed_camera->eye_m.z(), 12.0);
  EXPECT_DOUBLE_EQ(run->fixed_camera->fov_deg, 45.0);
}

TEST(ReplayRun, RunJsonCameraWinsAndAMissingSceneIsNoCamera) {
  const std::string dir = synthetic_run("json_camera");
  std::ofstream(dir + "/scene.yaml") << "camera:\n  eye: [1, 2, 30]\n  target: [4, 5, 0]\n";
  std::ifstream in(dir + "/run.json");
  nlohmann::json j = nlohmann::json::parse(in);
  in.close();
  j["camera"] = {{"eye", {7, 8, 9}}, {"target", {0, 0, 0}}, {"fov_deg", 60}};
  std::ofstream(dir + "/run.json") << j.dump();
  Expected<run::RunRecord> run = read_run_for_replay(dir);
  ASSERT_TRUE(run) << run.error().message;
  ASSERT_TRUE(run->fixed_camera);
  EXPECT_DOUBLE_EQ(run->fixed_camera->eye_m.z(), 9.0);

  const std::string gone = synthetic_run("no_scene");  // run.json names scene.yaml; it is not there
  run = read_run_for_replay(gone);
  ASSERT_TRUE(run) << run.error().message;
  EXPECT_FALSE(run->fixed_camera);
}

TEST(ReplayRun, ABrokenSceneCameraIsAParseErrorNamingTheFile) {
  const std::string dir = synthetic_run("bad_camera");
  std::ofstream(dir + "/scene.yaml") << "camera:\n  eye: [1, 2]\n  target: [4, 5, 0]\n";
  const Expected<run::RunRecord> run = read_run_for_replay(dir);
  ASSERT_FALSE(run);
  EXPECT_EQ(run.error().code, ErrorCode::kParse);
  EXPECT_NE(run.error().message.find("scene.yaml"), std::string::npos) << run.error().message;
  EXPECT_NE(run.error().message.find("eye: [x, y, z]"), std::string::npos) << run.error().message;
}

}  // namespace
}  // namespace ridgeline::pipeline
