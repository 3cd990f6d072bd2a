#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "SyntheticRun.hpp"
#include "ridgeline/render/RunData.hpp"

namespace ridgeline::render {
namespace {

std::string fresh_dir(const std::string& name) {
  const std::string dir = (std::filesystem::temp_directory_path() / ("ridgeline_" + name)).string();
  std::filesystem::remove_all(dir);
  return dir;
}

TEST(RunData, ReadsEveryFileOfTheRunDirectory) {
  const std::string dir = fresh_dir("run_data");
  testing::SyntheticRunSpec spec;
  spec.cells = 40;
  spec.steps = 50;
  spec.moving_obstacles = 3;
  const testing::SyntheticRun written = testing::write_synthetic_run(dir, spec);
  const Expected<RunData> run = read_run(dir);
  ASSERT_TRUE(run) << run.error().message;
  EXPECT_EQ(run->status, "reached");
  ASSERT_EQ(run->trajectory.size(), 50U);
  ASSERT_EQ(run->obstacles.size(), 50U);
  for (const auto& step : run->obstacles) {
    EXPECT_EQ(step.size(), 3U);  // grouped with the trajectory row of the same t
  }
  EXPECT_NEAR(run->trajectory[10].x_m, written.trajectory[10].x(), 1e-3);
  EXPECT_NEAR(run->trajectory[10].heading_rad, written.trajectory[10].z(), 1e-4);
  ASSERT_EQ(run->plans.size(), 2U);  // the initial plan and one replan
  EXPECT_EQ(run->plans[0].path.size(), written.path.size());
  EXPECT_EQ(run->plans[0].waypoints.size(), written.waypoints.size());
  EXPECT_EQ(&run->plan_at(0.0), &run->plans[0]);
  EXPECT_EQ(&run->plan_at(written.replan_t_s + 0.01), &run->plans[1]);
  EXPECT_EQ(run->cost.geometry.width, 40);
  EXPECT_EQ(run->elevation.values.size(), 40U * 40U);
  EXPECT_EQ(run->events.size(), 2U);
  // lethal (-1) and unknown (NODATA) cells come back as the cost grid's markers
  bool lethal = false;
  bool unknown = false;
  for (float c : run->cost.cost) {
    lethal = lethal || grid::CostGrid::is_lethal(c);
    unknown = unknown || grid::CostGrid::is_unknown(c);
  }
  EXPECT_TRUE(lethal);
  EXPECT_TRUE(unknown);
  EXPECT_FALSE(run->fixed_camera);
}

// render parses no scene YAML: a scene file's camera reaches a replay through run.json (or
// pipeline::read_run_for_replay, tested in tests/apps/test_replay_run.cpp).
TEST(RunData, FlatMapHasNoElevationAndTheSceneFileIsNotRead) {
  const std::string dir = fresh_dir("run_flat");
  testing::SyntheticRunSpec spec;
  spec.cells = 20;
  spec.steps = 10;
  spec.elevation = false;
  testing::write_synthetic_run(dir, spec);
  std::ofstream(dir + "/scene.yaml") << "camera:\n  eye: [1, 2, 30]\n  target: [4, 5, 0]\n  fov_deg: 40\n";
  const Expected<RunData> run = read_run(dir);
  ASSERT_TRUE(run) << run.error().message;
  EXPECT_TRUE(run->elevation.values.empty());
  EXPECT_EQ(run->scene_path, "scene.yaml");
  EXPECT_FALSE(run->fixed_camera);
}

TEST(RunData, NullMetricsOfAnUnfinishedRunAreAccepted) {
  const std::string dir = fresh_dir("run_null");
  testing::SyntheticRunSpec spec;
  spec.cells = 20;
  spec.steps = 10;
  testing::write_synthetic_run(dir, spec);
  nlohmann::json run_json;
  std::ifstream(dir + "/run.json") >> run_json;
  run_json["status"] = "timeout";
  run_json["time_to_goal_s"] = nullptr;
  run_json["min_clearance_moving_m"] = nullptr;
  std::ofstream(dir + "/run.json") << run_json.dump();
  std::ofstream(dir + "/obstacles.csv") << "t,id,x,y,radius\n";
  const Expected<RunData> run = read_run(dir);
  ASSERT_TRUE(run) << run.error().message;
  EXPECT_EQ(run->status, "timeout");
  EXPECT_LT(run->time_to_goal_s, 0.0);
  EXPECT_TRUE(run->obstacles[3].empty());
}

TEST(RunData, ErrorsNameTheFileAndTheProblem) {
  const std::string dir = fresh_dir("run_bad");
  testing::SyntheticRunSpec spec;
  spec.cells = 20;
  spec.steps = 10;
  testing::write_synthetic_run(dir, spec);
  std::filesystem::remove(dir + "/trajectory.csv");
  Expected<RunData> run = read_run(dir);
  ASSERT_FALSE(run);
  EXPECT_NE(run.error().message.find("trajectory.csv"), std::string::npos);

  std::ofstream(dir + "/trajectory.csv") << "t,x,y,z,heading,speed,subgoal,dist_static,dist_moving,mode\n"
                                         << "0,1,2,0,0,1,0,1,1,tracking\n0.1,abc,2,0,0,1,0,1,1,tracking\n";
  run = read_run(dir);
  ASSERT_FALSE(run);
  EXPECT_EQ(run.error().code, ErrorCode::kParse);
  EXPECT_NE(run.error().message.find("line 3"), std::string::npos) << run.error().message;

  std::ofstream(dir + "/trajectory.csv") << "t,x,y\n0,1,2\n";
  run = read_run(dir);
  ASSERT_FALSE(run);
  EXPECT_NE(run.error().message.find("missing column"), std::string::npos) << run.error().message;
}

}  // namespace
}  // namespace ridgeline::render
