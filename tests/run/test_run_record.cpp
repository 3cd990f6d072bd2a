#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>
#include <vector>

#include "../common/SyntheticRun.hpp"
#include "ridgeline/run/RunJson.hpp"
#include "ridgeline/run/RunRecord.hpp"

namespace ridgeline::run {
namespace {

std::string fresh_dir(const std::string& name) {
  const std::string dir = (std::filesystem::temp_directory_path() / ("ridgeline_" + name)).string();
  std::filesystem::remove_all(dir);
  return dir;
}

// A small synthetic run (20 x 20 cells, 10 steps) in a fresh directory.
std::string small_run(const std::string& name, bool elevation = true) {
  const std::string dir = fresh_dir(name);
  testing::SyntheticRunSpec spec;
  spec.cells = 20;
  spec.steps = 10;
  spec.elevation = elevation;
  testing::write_synthetic_run(dir, spec);
  return dir;
}

TEST(RunRecord, ReadsEveryFileOfTheRunDirectory) {
  const std::string dir = fresh_dir("run_data");
  testing::SyntheticRunSpec spec;
  spec.cells = 40;
  spec.steps = 50;
  spec.moving_obstacles = 3;
  const testing::SyntheticRun written = testing::write_synthetic_run(dir, spec);
  const Expected<RunRecord> run = read_run_record(dir);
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
TEST(RunRecord, FlatMapHasNoElevationAndTheSceneFileIsNotRead) {
  const std::string dir = small_run("run_flat", false);
  std::ofstream(dir + "/scene.yaml") << "camera:\n  eye: [1, 2, 30]\n  target: [4, 5, 0]\n  fov_deg: 40\n";
  const Expected<RunRecord> run = read_run_record(dir);
  ASSERT_TRUE(run) << run.error().message;
  EXPECT_TRUE(run->elevation.values.empty());
  EXPECT_EQ(run->scene_path, "scene.yaml");
  EXPECT_FALSE(run->fixed_camera);
}

TEST(RunRecord, NullMetricsOfAnUnfinishedRunAreAccepted) {
  const std::string dir = small_run("run_null");
  nlohmann::json run_json;
  std::ifstream(dir + "/run.json") >> run_json;
  run_json["status"] = "timeout";
  run_json["time_to_goal_s"] = nullptr;
  run_json["min_clearance_moving_m"] = nullptr;
  std::ofstream(dir + "/run.json") << run_json.dump();
  std::ofstream(dir + "/obstacles.csv") << "t,id,x,y,radius\n";
  const Expected<RunRecord> run = read_run_record(dir);
  ASSERT_TRUE(run) << run.error().message;
  EXPECT_EQ(run->status, "timeout");
  EXPECT_LT(run->time_to_goal_s, 0.0);
  EXPECT_TRUE(run->obstacles[3].empty());
}

TEST(RunRecord, ErrorsNameTheFileAndTheProblem) {
  const std::string dir = small_run("run_bad");
  std::filesystem::remove(dir + "/trajectory.csv");
  Expected<RunRecord> run = read_run_record(dir);
  ASSERT_FALSE(run);
  EXPECT_NE(run.error().message.find("trajectory.csv"), std::string::npos);

  std::ofstream(dir + "/trajectory.csv") << "t,x,y,z,heading,speed,subgoal,dist_static,dist_moving,mode\n"
                                         << "0,1,2,0,0,1,0,1,1,tracking\n0.1,abc,2,0,0,1,0,1,1,tracking\n";
  run = read_run_record(dir);
  ASSERT_FALSE(run);
  EXPECT_EQ(run.error().code, ErrorCode::kParse);
  EXPECT_NE(run.error().message.find("line 3"), std::string::npos) << run.error().message;

  std::ofstream(dir + "/trajectory.csv") << "t,x,y\n0,1,2\n";
  run = read_run_record(dir);
  ASSERT_FALSE(run);
  EXPECT_NE(run.error().message.find("missing column"), std::string::npos) << run.error().message;
}

void write_text(const std::string& path, const std::string& text) { std::ofstream(path, std::ios::binary) << text; }

// A run that stopped before its first step has run.json alone: the report still shows it, so
// read_run_json needs nothing else, while read_run_record refuses it.
TEST(RunJson, APartialRunIsReadInTheFilesKeyOrder) {
  const std::string dir = fresh_dir("run_json_partial");
  std::filesystem::create_directories(dir);
  write_text(dir + "/run.json",
             "{\"status\": \"error\", \"reason\": \"start in a lethal cell\",\n"
             " \"timings\": {\"load_s\": 0.5, \"plan_s\": 0.25, \"grid_s\": 1},\n"
             " \"files\": [\"run.json\", \"plan.json\"]}\n");
  const Expected<RunJson> run = read_run_json(dir + "/run.json");
  ASSERT_TRUE(run) << run.error().message;
  EXPECT_EQ(run->document.at("status"), "error");
  std::vector<std::string> stages;
  for (const auto& item : run->document.at("timings").items()) {
    stages.push_back(item.key());
  }
  EXPECT_EQ(stages, (std::vector<std::string>{"load_s", "plan_s", "grid_s"}));  // stage order, not sorted
  ASSERT_TRUE(run->files);
  EXPECT_EQ(*run->files, (std::vector<std::string>{"plan.json", "run.json"}));

  const Expected<RunRecord> record = read_run_record(dir);
  ASSERT_FALSE(record);
  EXPECT_NE(record.error().message.find("trajectory.csv"), std::string::npos) << record.error().message;
}

TEST(RunJson, ARunWithoutAFileListHasNone) {
  const std::string dir = fresh_dir("run_json_no_files");
  std::filesystem::create_directories(dir);
  write_text(dir + "/run.json", "{\"status\": \"reached\"}");
  const Expected<RunJson> run = read_run_json(dir + "/run.json");
  ASSERT_TRUE(run) << run.error().message;
  EXPECT_FALSE(run->files);
}

TEST(RunJson, ErrorsNameTheFileAndTheLine) {
  const std::string dir = fresh_dir("run_json_bad");
  std::filesystem::create_directories(dir);
  const std::string path = dir + "/run.json";
  const auto error_of = [&](const std::string& text) {
    write_text(path, text);
    const Expected<RunJson> run = read_run_json(path);
    return run ? std::string("accepted") : run.error().message;
  };
  EXPECT_NE(error_of("{\n\"status\": \"reached\",\n\"dt_s\": 0.1,,\n}").find(path + ": line 3: not valid JSON"),
            std::string::npos)
      << error_of("{\n\"status\": \"reached\",\n\"dt_s\": 0.1,,\n}");
  EXPECT_NE(error_of("[1, 2]").find("expected a JSON object"), std::string::npos);
  EXPECT_NE(error_of("{\"files\": \"run.json\"}").find("files must be a list"), std::string::npos);
  EXPECT_NE(error_of("{\"files\": [\"run.json\", 3]}").find("files must be a list"), std::string::npos);
  std::filesystem::remove(path);
  const Expected<RunJson> missing = read_run_json(path);
  ASSERT_FALSE(missing);
  EXPECT_EQ(missing.error().code, ErrorCode::kIo);
  EXPECT_NE(missing.error().message.find(path), std::string::npos);
}

// Written to 6 decimals: equal to half a unit of the last (5e-7), or the same infinity. The 1e-9
// relative term covers the double rounding of large values (an easting of 5e5 m has a 1e-10 m ulp).
void expect_written(double read, double wrote, const char* what) {
  if (std::isinf(wrote)) {
    EXPECT_EQ(read, wrote) << what;
  } else if (std::isnan(wrote)) {
    EXPECT_TRUE(std::isnan(read)) << what;
  } else {
    EXPECT_NEAR(read, wrote, 5e-7 * (1.0 + 1e-9 * std::abs(wrote))) << what << " " << wrote;
  }
}

TEST(RunRecord, TrajectoryRowsRoundTripThroughTheWriterAndTheReader) {
  const double inf = std::numeric_limits<double>::infinity();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  std::vector<TrajectorySample> rows(4);
  const char* modes[] = {"tracking", "avoiding", "replanning", "tracking"};
  for (std::size_t i = 0; i < rows.size(); ++i) {
    TrajectorySample& r = rows[i];
    r.t_s = 0.1 * static_cast<double>(i);
    r.x_m = 512345.1234567 + static_cast<double>(i);  // UTM eastings keep their 6 decimals
    r.y_m = -5.25e-7 * static_cast<double>(i);
    r.z_m = 1834.5;
    r.heading_rad = -3.14159265 + static_cast<double>(i);
    r.speed_mps = 0.999999949;
    r.subgoal = static_cast<int>(i);
    r.dist_static_m = i == 0 ? inf : 0.4999996;  // +inf: no static obstacle anywhere
    r.dist_moving_m = i == 1 ? -inf : 12.0;
    r.mode = modes[i];
    r.pitch_deg = i == 2 ? nan : 4.5;
    r.roll_deg = -2.25;
  }
  const std::string dir = fresh_dir("run_roundtrip");
  std::filesystem::create_directories(dir);
  for (const bool attitude : {true, false}) {
    write_text(dir + "/trajectory.csv", trajectory_csv(rows, attitude));
    const Expected<TrajectoryTable> table =
        read_trajectory_csv(dir + "/trajectory.csv", {"t", "x", "y", "z", "heading", "speed", "subgoal", "mode"});
    ASSERT_TRUE(table) << table.error().message;
    EXPECT_EQ(table->has("pitch"), attitude);
    EXPECT_TRUE(table->has("dist_moving"));
    ASSERT_EQ(table->rows.size(), rows.size());
    for (std::size_t i = 0; i < rows.size(); ++i) {
      const TrajectorySample& a = table->rows[i];
      const TrajectorySample& b = rows[i];
      expect_written(a.t_s, b.t_s, "t");
      expect_written(a.x_m, b.x_m, "x");
      expect_written(a.y_m, b.y_m, "y");
      expect_written(a.z_m, b.z_m, "z");
      expect_written(a.heading_rad, b.heading_rad, "heading");
      expect_written(a.speed_mps, b.speed_mps, "speed");
      expect_written(a.dist_static_m, b.dist_static_m, "dist_static");
      expect_written(a.dist_moving_m, b.dist_moving_m, "dist_moving");
      EXPECT_EQ(a.subgoal, b.subgoal);
      EXPECT_EQ(a.mode, b.mode);
      if (attitude) {
        expect_written(a.pitch_deg, b.pitch_deg, "pitch");
        expect_written(a.roll_deg, b.roll_deg, "roll");
      } else {
        EXPECT_TRUE(std::isnan(a.pitch_deg) && std::isnan(a.roll_deg));
      }
    }
  }
  // A required column must be finite; the same value in a column not asked for is read as it is.
  rows[1].x_m = nan;
  write_text(dir + "/trajectory.csv", trajectory_csv(rows, false));
  Expected<TrajectoryTable> table = read_trajectory_csv(dir + "/trajectory.csv", {"x"});
  ASSERT_FALSE(table);
  EXPECT_NE(table.error().message.find("trajectory.csv: line 3: column 'x': "), std::string::npos)
      << table.error().message;
  EXPECT_NE(table.error().message.find("is not a finite number"), std::string::npos) << table.error().message;
  table = read_trajectory_csv(dir + "/trajectory.csv", {"y"});
  ASSERT_TRUE(table) << table.error().message;
  EXPECT_TRUE(std::isnan(table->rows[1].x_m));
}

// The whole run directory: its trajectory and obstacles, rewritten by the writers from the record,
// read back to the same record.
TEST(RunRecord, ARunsTrajectoryAndObstaclesRewrittenReadBackTheSame) {
  const std::string dir = fresh_dir("run_rewrite");
  testing::SyntheticRunSpec spec;
  spec.cells = 30;
  spec.steps = 40;
  spec.moving_obstacles = 2;
  testing::write_synthetic_run(dir, spec);
  const Expected<RunRecord> first = read_run_record(dir);
  ASSERT_TRUE(first) << first.error().message;
  std::vector<ObstacleSample> flat;
  for (const auto& step : first->obstacles) {
    flat.insert(flat.end(), step.begin(), step.end());
  }
  ASSERT_FALSE(flat.empty());
  write_text(dir + "/trajectory.csv", trajectory_csv(first->trajectory, false));
  write_text(dir + "/obstacles.csv", obstacles_csv(flat));
  const Expected<RunRecord> again = read_run_record(dir);
  ASSERT_TRUE(again) << again.error().message;
  ASSERT_EQ(again->trajectory.size(), first->trajectory.size());
  for (std::size_t i = 0; i < first->trajectory.size(); ++i) {
    expect_written(again->trajectory[i].t_s, first->trajectory[i].t_s, "t");
    expect_written(again->trajectory[i].x_m, first->trajectory[i].x_m, "x");
    expect_written(again->trajectory[i].heading_rad, first->trajectory[i].heading_rad, "heading");
    EXPECT_EQ(again->trajectory[i].mode, first->trajectory[i].mode);
  }
  ASSERT_EQ(again->obstacles.size(), first->obstacles.size());
  for (std::size_t i = 0; i < first->obstacles.size(); ++i) {
    ASSERT_EQ(again->obstacles[i].size(), first->obstacles[i].size()) << "step " << i;
    for (std::size_t k = 0; k < first->obstacles[i].size(); ++k) {
      EXPECT_EQ(again->obstacles[i][k].id, first->obstacles[i][k].id);
      expect_written(again->obstacles[i][k].t_s, first->obstacles[i][k].t_s, "obstacle t");
      expect_written(again->obstacles[i][k].x_m, first->obstacles[i][k].x_m, "obstacle x");
      expect_written(again->obstacles[i][k].radius_m, first->obstacles[i][k].radius_m, "obstacle radius");
    }
  }
}

TEST(RunRecord, EventsRoundTripThroughTheWriterAndTheReader) {
  std::vector<RunEvent> events(3);
  events[0].t_s = 1.5;
  events[0].type = "subgoal_reached";
  events[0].fields = {{"position", std::vector<double>{512000.25, -3.5}}, {"subgoal", std::int64_t{2}}};
  events[1].t_s = 3.25;
  events[1].type = "margin_violation";
  events[1].fields = {{"clearance_m", 0.475}, {"kind", std::string("moving")}, {"obstacle", std::int64_t{0}}};
  events[2].t_s = 9.0;
  events[2].type = "replan";
  events[2].fields = {{"blocked", true}, {"note", nullptr}, {"status", std::string("found")}};
  const std::string dir = fresh_dir("run_events");
  std::filesystem::create_directories(dir);
  const std::string text = events_json(events);
  write_text(dir + "/events.json", text);
  const Expected<std::vector<RunEvent>> read = read_events_json(dir + "/events.json");
  ASSERT_TRUE(read) << read.error().message;
  ASSERT_EQ(read->size(), events.size());
  for (std::size_t i = 0; i < events.size(); ++i) {
    EXPECT_EQ((*read)[i].t_s, events[i].t_s);
    EXPECT_EQ((*read)[i].type, events[i].type);
    EXPECT_EQ((*read)[i].fields, events[i].fields) << i;  // written in key order, as given here
  }
  EXPECT_EQ(events_json(*read), text);  // and the text again, byte for byte
  ASSERT_NE((*read)[1].field("clearance_m"), nullptr);
  EXPECT_EQ(std::get<double>(*(*read)[1].field("clearance_m")), 0.475);
  EXPECT_EQ((*read)[1].field("subgoal"), nullptr);

  // Errors name the file and the line or the entry; another program's key order is kept.
  write_text(dir + "/events.json", "[\n{\"t\": 1,\n \"type\": }\n]");
  Expected<std::vector<RunEvent>> bad = read_events_json(dir + "/events.json");
  ASSERT_FALSE(bad);
  EXPECT_NE(bad.error().message.find("events.json: line 3: not valid JSON"), std::string::npos) << bad.error().message;
  write_text(dir + "/events.json", "[{\"t\": 1, \"type\": \"x\"}, 7]");
  bad = read_events_json(dir + "/events.json");
  ASSERT_FALSE(bad);
  EXPECT_NE(bad.error().message.find("event 1 is not a JSON object"), std::string::npos) << bad.error().message;
  write_text(dir + "/events.json", "[{\"type\": \"x\", \"zeta\": 1, \"alpha\": {\"a\": 1}}]");
  const Expected<std::vector<RunEvent>> other = read_events_json(dir + "/events.json");
  ASSERT_TRUE(other) << other.error().message;
  EXPECT_TRUE(std::isnan((*other)[0].t_s));
  ASSERT_EQ((*other)[0].fields.size(), 2U);
  EXPECT_EQ((*other)[0].fields[0].first, "zeta");
  EXPECT_EQ(std::get<std::string>((*other)[0].fields[1].second), "{\"a\":1}");  // kept as its JSON text
}

// run.json's record keys: written by run_json_record_keys, read back by read_run_record.
TEST(RunRecord, RunJsonRecordKeysRoundTrip) {
  const std::string dir = small_run("run_json_keys");
  RunRecord record;
  record.status = "timeout";
  record.time_to_goal_s = -1.0;  // not reached: null in run.json
  record.path_length_m = 123.456789012345;
  record.replan_count = 3;
  record.dt_s = 0.05;
  record.start_m = {512001.125, 5400002.75};
  record.goal_m = {512090.5, 5400100.25};
  record.vehicle = {1.2, 0.8, 0.75, 1.5, 0.9, 45.0};
  record.scene_path = "scenes/\xc3\xa9t\xc3\xa9.yaml";
  record.fixed_camera = CameraPose{{1.0, 2.0, 30.0}, {4.0, 5.0, 0.0}, 40.0};
  record.files = {"grid/cost.asc", "plan.json", "run.json", "trajectory.csv"};
  write_text(dir + "/run.json", run_json_record_keys(record));
  Expected<RunRecord> read = read_run_record(dir);
  ASSERT_TRUE(read) << read.error().message;
  EXPECT_EQ(read->status, record.status);
  EXPECT_EQ(read->time_to_goal_s, -1.0);
  EXPECT_EQ(read->path_length_m, record.path_length_m);  // JSON keeps every digit
  EXPECT_EQ(read->replan_count, 3);
  EXPECT_EQ(read->dt_s, 0.05);
  EXPECT_EQ(read->start_m, record.start_m);
  EXPECT_EQ(read->goal_m, record.goal_m);
  EXPECT_EQ(read->vehicle.length_m, 1.2);
  EXPECT_EQ(read->vehicle.footprint_radius_m, 0.75);
  EXPECT_EQ(read->vehicle.max_accel_mps2, 0.9);
  EXPECT_EQ(read->vehicle.max_turn_rate_degps, 45.0);
  EXPECT_EQ(read->scene_path, record.scene_path);
  ASSERT_TRUE(read->fixed_camera);
  EXPECT_EQ(read->fixed_camera->eye_m, record.fixed_camera->eye_m);
  EXPECT_EQ(read->fixed_camera->fov_deg, 40.0);
  EXPECT_EQ(read->files, record.files);
  EXPECT_TRUE(read->lists("plan.json"));
  EXPECT_FALSE(read->lists("obstacles.csv"));  // not listed: not read

  // A reached run keeps its time; no camera and no list write no key.
  record.time_to_goal_s = 42.5;
  record.fixed_camera.reset();
  record.files.clear();
  const std::string text = run_json_record_keys(record);
  EXPECT_EQ(text.find("\"camera\""), std::string::npos);
  EXPECT_EQ(text.find("\"files\""), std::string::npos);
  write_text(dir + "/run.json", text);
  read = read_run_record(dir);
  ASSERT_TRUE(read) << read.error().message;
  EXPECT_EQ(read->time_to_goal_s, 42.5);
  EXPECT_FALSE(read->fixed_camera);
}

}  // namespace
}  // namespace ridgeline::run
