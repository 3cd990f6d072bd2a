// plan.json round trip: pipeline::plan_json_text is its one writer, run::read_plans_json the one
// reader of its paths (read_run_record, render and the report read plans through it).
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "ridgeline/pipeline/PlanOutput.hpp"
#include "ridgeline/run/RunRecord.hpp"

namespace ridgeline::pipeline {
namespace {

terrain::RoutePoint point(double x, double y, double z = std::nan("")) {
  terrain::RoutePoint p;
  p.xy_m = {x, y};
  p.z_m = z;
  return p;
}

void expect_same_points(const std::vector<Eigen::Vector2d>& read, const std::vector<terrain::RoutePoint>& wrote,
                        const char* what) {
  ASSERT_EQ(read.size(), wrote.size()) << what;
  for (std::size_t i = 0; i < read.size(); ++i) {
    // nlohmann writes doubles in their shortest round-trip form: the values come back exactly.
    EXPECT_EQ(read[i].x(), wrote[i].xy_m.x()) << what << " " << i;
    EXPECT_EQ(read[i].y(), wrote[i].xy_m.y()) << what << " " << i;
  }
}

TEST(PlanJson, ThePlanAndItsReplansRoundTripThroughTheWriterAndTheReader) {
  PlanDocument doc;
  doc.geometry.width = 40;
  doc.geometry.height = 30;
  doc.geometry.resolution_m = 0.5;
  doc.geometry.origin_m = {500000.25, 4100000.75};  // a UTM origin: large values keep their digits
  doc.path = {point(500000.5, 4100001.0, 12.5), point(500001.0, 4100001.5, 12.75), point(500003.1, 4100002.2)};
  doc.waypoints = {doc.path.front(), doc.path.back()};
  ReplanRecord late;
  late.t_s = 7.5;
  late.path = {point(500002.0, 4100001.9), point(500004.0, 4100003.0)};
  late.waypoints = late.path;
  ReplanRecord early;
  early.t_s = 2.25;
  early.path = {point(500001.0, 4100001.5), point(500001.5, 4100002.0), point(500004.0, 4100003.0)};
  early.waypoints = {early.path.front(), early.path.back()};
  early.mark = {500001.25, 4100001.75};
  doc.replans = std::vector<ReplanRecord>{late, early};  // written as given, read in time order

  const std::string path = (std::filesystem::temp_directory_path() / "ridgeline_plan_round_trip.json").string();
  std::ofstream(path, std::ios::binary) << plan_json_text(doc);
  const Expected<std::vector<run::PlanRecord>> plans = run::read_plans_json(path);
  ASSERT_TRUE(plans) << plans.error().message;
  ASSERT_EQ(plans->size(), 3U);
  EXPECT_EQ((*plans)[0].t_s, 0.0);
  expect_same_points((*plans)[0].path, doc.path, "path");
  expect_same_points((*plans)[0].waypoints, doc.waypoints, "waypoints");
  EXPECT_EQ((*plans)[1].t_s, 2.25);
  expect_same_points((*plans)[1].path, early.path, "early replan");
  expect_same_points((*plans)[1].waypoints, early.waypoints, "early replan waypoints");
  EXPECT_EQ((*plans)[2].t_s, 7.5);
  expect_same_points((*plans)[2].path, late.path, "late replan");
}

TEST(PlanJson, APlanWithoutAPathIsRefusedWithTheFileName) {
  const std::string path = (std::filesystem::temp_directory_path() / "ridgeline_plan_no_path.json").string();
  std::ofstream(path, std::ios::binary) << "{\"status\": \"found\"}\n";
  const Expected<std::vector<run::PlanRecord>> plans = run::read_plans_json(path);
  ASSERT_FALSE(plans);
  EXPECT_NE(plans.error().message.find(path), std::string::npos) << plans.error().message;
  EXPECT_NE(plans.error().message.find("'path'"), std::string::npos) << plans.error().message;
}

}  // namespace
}  // namespace ridgeline::pipeline
