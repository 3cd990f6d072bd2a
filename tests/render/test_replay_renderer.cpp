#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <memory>
#include <set>

#include "../common/SyntheticRun.hpp"
#include "ridgeline/render/FrameWriter.hpp"
#include "ridgeline/render/Replay.hpp"
#include "ridgeline/render/ReplayRenderer.hpp"
#include "ridgeline/run/RunRecord.hpp"
#include "ridgeline/terrain/TerrainIo.hpp"

namespace ridgeline::render {
namespace {

std::string fresh_dir(const std::string& name) {
  const std::string dir = (std::filesystem::temp_directory_path() / ("ridgeline_" + name)).string();
  std::filesystem::remove_all(dir);
  return dir;
}

struct Scene {
  testing::SyntheticRun written;
  run::RunRecord run;
};

Scene make_scene(const std::string& name, testing::SyntheticRunSpec spec) {
  Scene s;
  const std::string dir = fresh_dir(name);
  s.written = testing::write_synthetic_run(dir, spec);
  Expected<run::RunRecord> run = run::read_run_record(dir);
  if (!run) {
    ADD_FAILURE() << run.error().message;
    return s;
  }
  s.run = std::move(*run);
  return s;
}

// The repository's rover (what `ridgeline render` draws by default), read once.
std::shared_ptr<const TriangleMesh> rover() {
  static const std::shared_ptr<const TriangleMesh> mesh = [] {
    Expected<TriangleMesh> m = terrain::read_mesh(RIDGELINE_SOURCE_DIR "/data/models/rover.obj");
    EXPECT_TRUE(m) << m.error().message;
    return m ? std::make_shared<const TriangleMesh>(std::move(*m)) : nullptr;
  }();
  return mesh;
}

// A renderer with `params`, drawing the rover unless params names another model.
std::unique_ptr<ReplayRenderer> make_renderer(const run::RunRecord& run, RenderParams params) {
  if (!params.vehicle_model) {
    params.vehicle_model = rover();
  }
  Expected<std::unique_ptr<ReplayRenderer>> r = ReplayRenderer::create(run, params);
  if (!r) {
    ADD_FAILURE() << "cannot create the renderer: " << r.error().message;
    return nullptr;
  }
  return std::move(*r);
}

// Where a map-frame point lands in the image (pixel column, row from the top), by the renderer's
// camera matrix: the projection is done here, independently of the drawing.
Eigen::Vector2d project(const ReplayRenderer& r, std::size_t step, const CameraParams& cam, const Eigen::Vector3d& p,
                        const RenderParams& params) {
  const Eigen::Matrix4d vp = *r.view_projection(step, cam);
  const Eigen::Vector4d clip = vp * Eigen::Vector4d(p.x(), p.y(), p.z(), 1.0);
  const Eigen::Vector3d ndc = clip.head<3>() / clip.w();
  return {(ndc.x() + 1.0) * 0.5 * params.width_px, (1.0 - ndc.y()) * 0.5 * params.height_px};
}

Rgb pixel(const raster::Image& image, const Eigen::Vector2d& px) {
  const int x = std::clamp(static_cast<int>(std::floor(px.x())), 0, image.width - 1);
  const int y = std::clamp(static_cast<int>(std::floor(px.y())), 0, image.height - 1);
  const std::uint8_t* p = image.at(x, y);
  return {p[0], p[1], p[2]};
}

std::string str(const Rgb& c) {
  return "(" + std::to_string(c[0]) + ", " + std::to_string(c[1]) + ", " + std::to_string(c[2]) + ")";
}

bool is_red(const Rgb& c) { return c[0] > 150 && c[1] < 90 && c[2] < 90; }
bool is_blue(const Rgb& c) { return c[2] > 150 && c[0] < 110 && c[1] < 150; }
bool is_orange(const Rgb& c) { return c[0] > 80 && c[0] > 1.5 * c[1] && c[1] > 2 * c[2] && c[1] > 30; }
bool is_white(const Rgb& c) {
  return std::min({c[0], c[1], c[2]}) > 165 && std::max({c[0], c[1], c[2]}) - std::min({c[0], c[1], c[2]}) < 30;
}
bool is_dark(const Rgb& c) { return std::max({c[0], c[1], c[2]}) < 70; }

testing::SyntheticRunSpec small_spec() {
  testing::SyntheticRunSpec spec;
  spec.cells = 96;
  spec.steps = 120;
  spec.relief_m = 12.0;
  return spec;
}

TEST(CameraMode, NamesRoundTrip) {
  EXPECT_EQ(camera_mode_names().size(), std::size(kCameraModes));
  for (CameraMode mode : kCameraModes) {
    const auto parsed = camera_mode_from_string(to_string(mode));
    ASSERT_TRUE(parsed) << to_string(mode);
    EXPECT_EQ(*parsed, mode) << to_string(mode);
  }
  const auto drone = camera_mode_from_string("drone");
  ASSERT_FALSE(drone);
  EXPECT_EQ(drone.error().message, "camera must be chase|fixed|orbit|top, got 'drone'");
  EXPECT_FALSE(camera_mode_from_string("?"));
}

TEST(ReplayRenderer, FramesAreNotBlank) {
  const Scene scene = make_scene("render_blank", small_spec());
  RenderParams params;
  params.width_px = 320;
  params.height_px = 240;
  auto r = make_renderer(scene.run, params);
  ASSERT_TRUE(r);
  for (CameraMode mode : {CameraMode::kTop, CameraMode::kOrbit, CameraMode::kChase}) {
    CameraParams cam;
    cam.mode = mode;
    const Expected<raster::Image> image = r->render_frame(60, cam);
    ASSERT_TRUE(image) << image.error().message;
    ASSERT_EQ(image->width, 320);
    ASSERT_EQ(image->height, 240);
    std::set<std::uint32_t> colors;
    for (std::size_t i = 0; i < image->pixels.size(); i += 3) {
      colors.insert(image->pixels[i] << 16U | image->pixels[i + 1] << 8U | image->pixels[i + 2]);
    }
    EXPECT_GT(colors.size(), 500U) << to_string(mode) << " frame has too few colours";
  }
  const Expected<raster::Image> summary = r->render_summary(CameraParams{});
  ASSERT_TRUE(summary);
  EXPECT_EQ(summary->width, 320);
}

TEST(ReplayRenderer, TopViewShowsPathVehicleAndObstacleWhereTheyProject) {
  const Scene scene = make_scene("render_pixels", small_spec());
  RenderParams params;
  params.width_px = 640;
  params.height_px = 480;
  auto r = make_renderer(scene.run, params);
  ASSERT_TRUE(r);
  CameraParams cam;  // top-down
  const std::size_t step = 40;
  const raster::Image image = *r->render_frame(step, cam);
  const auto ground = [&](const Eigen::Vector2d& p) {
    return Eigen::Vector3d(p.x(), p.y(), r->ground_z(p.x(), p.y()));
  };

  // The planned path, far ahead of the vehicle: red.
  const Eigen::Vector2d ahead = scene.written.path[scene.written.path.size() * 3 / 4 + 3];
  const Rgb path = pixel(image, project(*r, step, cam, ground(ahead), params));
  EXPECT_TRUE(is_red(path)) << "path pixel " << str(path);

  // The driven trajectory, behind the vehicle: blue.
  const Eigen::Vector3d behind = scene.written.trajectory[step / 2];
  const Rgb driven = pixel(image, project(*r, step, cam, ground(behind.head<2>()), params));
  EXPECT_TRUE(is_blue(driven)) << "trajectory pixel " << str(driven);

  // The vehicle: the deck beside the heading arrow is white, the arrow is dark, and the deck's
  // rear (behind the arrow) is white again; this also checks the heading.
  const Eigen::Vector3d v = scene.written.trajectory[step];
  const Eigen::Vector2d fwd(std::cos(v.z()), std::sin(v.z()));
  const Eigen::Vector2d left(-fwd.y(), fwd.x());
  const double length = scene.run.vehicle.length_m;
  const double width = scene.run.vehicle.width_m;
  const Eigen::Vector2d c = v.head<2>();
  const Rgb side = pixel(image, project(*r, step, cam, ground(c + 0.22 * width * left), params));
  const Rgb arrow = pixel(image, project(*r, step, cam, ground(c + 0.25 * length * fwd), params));
  const Rgb rear = pixel(image, project(*r, step, cam, ground(c - 0.42 * length * fwd), params));
  EXPECT_TRUE(is_white(side)) << "vehicle deck " << str(side);
  EXPECT_TRUE(is_dark(arrow)) << "vehicle heading arrow " << str(arrow);
  EXPECT_TRUE(is_white(rear)) << "vehicle rear deck " << str(rear);

  // A moving obstacle: orange at its centre.
  ASSERT_FALSE(scene.run.obstacles[step].empty());
  const run::ObstacleSample& o = scene.run.obstacles[step][0];
  const Rgb obstacle = pixel(image, project(*r, step, cam, ground({o.x_m, o.y_m}), params));
  EXPECT_TRUE(is_orange(obstacle)) << "obstacle pixel " << str(obstacle);
}

TEST(ReplayRenderer, PerspectiveViewsShowTheVehicleAndObstacles) {
  const Scene scene = make_scene("render_persp", small_spec());
  RenderParams params;
  params.width_px = 480;
  params.height_px = 360;
  auto r = make_renderer(scene.run, params);
  ASSERT_TRUE(r);
  const std::size_t step = 70;
  CameraParams chase;
  chase.mode = CameraMode::kChase;
  const raster::Image image = *r->render_frame(step, chase);
  const Eigen::Vector3d v = scene.written.trajectory[step];
  const Eigen::Vector2d fwd(std::cos(v.z()), std::sin(v.z()));
  const Eigen::Vector2d left(-fwd.y(), fwd.x());
  // The vehicle stands on the ground: pitch and roll from the surface under its footprint.
  const double length = scene.run.vehicle.length_m;
  const double width = scene.run.vehicle.width_m;
  const Eigen::Vector2d c = v.head<2>();
  const auto z = [&](const Eigen::Vector2d& p) { return r->ground_z(p.x(), p.y()); };
  const Eigen::Vector3d f =
      Eigen::Vector3d(fwd.x() * length, fwd.y() * length, z(c + 0.5 * length * fwd) - z(c - 0.5 * length * fwd))
          .normalized();
  const Eigen::Vector3d l0 =
      Eigen::Vector3d(left.x() * width, left.y() * width, z(c + 0.5 * width * left) - z(c - 0.5 * width * left))
          .normalized();
  const Eigen::Vector3d up = f.cross(l0).normalized();
  const Eigen::Vector3d l = up.cross(f);
  // the deck's top (z = 0.43 of the model's 0.85 m mean footprint), beside the heading arrow
  const Eigen::Vector3d deck = Eigen::Vector3d(c.x(), c.y(), z(c)) - 0.1 * length * f + 0.22 * width * l +
                               (0.43 / 0.85) * 0.5 * (length + width) * up;
  const Eigen::Vector2d px = project(*r, step, chase, deck, params);
  if (std::getenv("RIDGELINE_KEEP_IMAGES") != nullptr) {
    EXPECT_TRUE(raster::write_png("/tmp/chase_test.png", image));
  }
  EXPECT_NEAR(px.x(), 240.0, 120.0);  // the chase camera keeps the vehicle near the middle
  EXPECT_TRUE(is_white(pixel(image, px))) << "vehicle deck in the chase view " << str(pixel(image, px));

  CameraParams orbit;
  orbit.mode = CameraMode::kOrbit;
  const raster::Image o_image = *r->render_frame(step, orbit);
  int orange = 0;
  for (const run::ObstacleSample& o : scene.run.obstacles[step]) {
    const double oz = r->ground_z(o.x_m, o.y_m) + 0.5 * o.radius_m;
    const Rgb oc = pixel(o_image, project(*r, step, orbit, {o.x_m, o.y_m, oz}, params));
    orange += is_orange(oc) ? 1 : 0;
  }
  EXPECT_GE(orange, 1) << "no moving obstacle is orange where it projects in the orbit view";
}

TEST(ReplayRenderer, FlatMapDrawsGroundAtZeroWithTheClassLayer) {
  testing::SyntheticRunSpec spec = small_spec();
  spec.elevation = false;
  spec.steps = 30;
  const Scene scene = make_scene("render_flat", spec);
  RenderParams params;
  params.width_px = 320;
  params.height_px = 240;
  params.layer = ColorLayer::kClass;
  auto r = make_renderer(scene.run, params);
  ASSERT_TRUE(r);
  const grid::GridGeometry& g = scene.run.cost.geometry;
  const Eigen::Vector2d centre = g.origin_m + 0.5 * g.extent_m();
  EXPECT_EQ(r->ground_z(centre.x(), centre.y()), 0.0);
  const CameraParams top;
  const raster::Image image = *r->render_frame(10, top);
  // A lethal cell far from everything drawn on top of the ground is charcoal, a free one light.
  int lethal_checked = 0;
  int free_checked = 0;
  for (int y = 4; y < g.height - 4 && (lethal_checked < 3 || free_checked < 3); y += 7) {
    for (int x = 4; x < g.width - 4; x += 7) {
      const Eigen::Vector2d p = g.center(grid::Index(x, y));
      bool near_drawing = false;
      for (const Eigen::Vector2d& q : scene.written.path) {
        near_drawing = near_drawing || (q - p).norm() < 8.0;
      }
      for (const Eigen::Vector3d& q : scene.written.trajectory) {
        near_drawing = near_drawing || (q.head<2>() - p).norm() < 8.0;
      }
      for (const auto& step : scene.run.obstacles) {
        for (const run::ObstacleSample& o : step) {
          near_drawing = near_drawing || (Eigen::Vector2d(o.x_m, o.y_m) - p).norm() < 8.0;
        }
      }
      // the cell and its neighbours share its class, so texture filtering cannot blur it
      const float cost = scene.run.cost.cost[g.linear(grid::Index(x, y))];
      bool uniform = true;
      for (int dy = -2; dy <= 2; ++dy) {
        for (int dx = -2; dx <= 2; ++dx) {
          const float n = scene.run.cost.cost[g.linear(grid::Index(x + dx, y + dy))];
          uniform = uniform && grid::CostGrid::is_lethal(n) == grid::CostGrid::is_lethal(cost) &&
                    grid::CostGrid::is_unknown(n) == grid::CostGrid::is_unknown(cost);
        }
      }
      const Eigen::Vector2d px = project(*r, 10, top, {p.x(), p.y(), 0.0}, params);
      if (near_drawing || !uniform || px.x() < 100 || px.y() < 60) {
        continue;  // away from the overlays and the text panel
      }
      const Rgb c = pixel(image, px);
      if (grid::CostGrid::is_lethal(cost)) {
        EXPECT_TRUE(is_dark(c)) << "lethal cell " << x << "," << y << " " << str(c);
        ++lethal_checked;
      } else if (!grid::CostGrid::is_unknown(cost)) {
        EXPECT_GT(std::min({c[0], c[1], c[2]}), 170) << "free cell " << x << "," << y << " " << str(c);
        ++free_checked;
      }
    }
  }
  EXPECT_GT(lethal_checked, 0);
  EXPECT_GT(free_checked, 0);
}

TEST(ReplayRenderer, LevelOfDetailBoundsTheTriangles) {
  testing::SyntheticRunSpec spec;
  spec.cells = 300;
  spec.steps = 5;
  spec.moving_obstacles = 0;
  const Scene scene = make_scene("render_lod", spec);
  RenderParams params;
  params.width_px = 320;
  params.height_px = 240;
  auto lod = make_renderer(scene.run, params);
  ASSERT_TRUE(lod);
  EXPECT_GT(lod->terrain_lod_stride(), 1);
  EXPECT_LE(static_cast<double>(lod->terrain_triangle_count()), 320.0 * 240.0 / params.pixels_per_triangle);
  // the ground under the vehicle follows the drawn (decimated) mesh: between the LOD vertices it
  // stays within the terrain's local relief
  const grid::GridGeometry& g = scene.run.cost.geometry;
  const Eigen::Vector2d p = g.center(grid::Index(150, 150));
  EXPECT_NEAR(lod->ground_z(p.x(), p.y()), scene.run.elevation.values[150 * 300 + 150], 1.0);

  params.level_of_detail = false;
  auto full = make_renderer(scene.run, params);
  ASSERT_TRUE(full);
  EXPECT_EQ(full->terrain_lod_stride(), 1);
  EXPECT_EQ(full->terrain_triangle_count(), 2U * 299U * 299U);
  EXPECT_NEAR(full->ground_z(p.x(), p.y()), scene.run.elevation.values[150 * 300 + 150], 1e-4);
}

TEST(ReplayRenderer, ReportsBadRequestsAsErrors) {
  testing::SyntheticRunSpec spec = small_spec();
  spec.cells = 32;
  spec.steps = 10;
  const Scene scene = make_scene("render_errors", spec);
  RenderParams params;
  params.width_px = 64;
  params.height_px = 48;
  auto r = make_renderer(scene.run, params);
  ASSERT_TRUE(r);
  CameraParams fixed;
  fixed.mode = CameraMode::kFixed;
  const Expected<raster::Image> no_pose = r->render_frame(0, fixed);
  ASSERT_FALSE(no_pose);
  EXPECT_EQ(no_pose.error().code, ErrorCode::kInvalidArgument);
  EXPECT_FALSE(r->render_frame(10, CameraParams{}));  // past the last step

  run::CameraPose pose;
  pose.eye_m = {1000.0, 2000.0, 40.0};
  pose.target_m = {1016.0, 2016.0, 0.0};
  fixed.fixed = pose;
  EXPECT_TRUE(r->render_frame(0, fixed));

  // A model mesh that does not hold together is an error, not a crash.
  auto broken = std::make_shared<TriangleMesh>();
  broken->vertices = {Eigen::Vector3f(0, 0, 0), Eigen::Vector3f(1, 0, 0), Eigen::Vector3f(0, 1, 0)};
  broken->triangles = {{0, 1, 3}};
  params.vehicle_model = broken;
  const auto bad_model = ReplayRenderer::create(scene.run, params);
  ASSERT_FALSE(bad_model);
  EXPECT_EQ(bad_model.error().code, ErrorCode::kInvalidArgument);
  EXPECT_NE(bad_model.error().message.find("vertex index out of range"), std::string::npos);
  broken->triangles = {{0, 1, 2}};
  broken->parts = {{0, 2, Eigen::Vector3f(1, 0, 0)}};
  EXPECT_FALSE(ReplayRenderer::create(scene.run, params));
  params.vehicle_model = std::make_shared<TriangleMesh>();
  EXPECT_FALSE(ReplayRenderer::create(scene.run, params));
  params.vehicle_model = nullptr;  // a plain box
  EXPECT_TRUE(ReplayRenderer::create(scene.run, params));
  params.width_px = 4;
  EXPECT_FALSE(ReplayRenderer::create(scene.run, params));
}

// The top-down view of a fixed scene against a committed image. llvmpipe is deterministic for a
// given build; the tolerance absorbs differences between Mesa versions. Regenerate with
// RIDGELINE_UPDATE_GOLDEN=1 after a deliberate change, and look at the image before committing.
TEST(ReplayRenderer, TopViewMatchesTheGoldenImage) {
  testing::SyntheticRunSpec spec;
  spec.cells = 64;
  spec.steps = 60;
  spec.relief_m = 10.0;
  const Scene scene = make_scene("render_golden", spec);
  RenderParams params;
  params.width_px = 400;
  params.height_px = 300;
  auto r = make_renderer(scene.run, params);
  ASSERT_TRUE(r);
  const raster::Image image = *r->render_frame(30, CameraParams{});
  const std::string golden_path = std::string(RIDGELINE_SOURCE_DIR) + "/tests/render/golden/top_small.png";
  if (std::getenv("RIDGELINE_UPDATE_GOLDEN") != nullptr) {
    ASSERT_TRUE(raster::write_png(golden_path, image));
  }
  const Expected<raster::Image> golden = raster::read_image(golden_path);
  ASSERT_TRUE(golden) << golden.error().message;
  ASSERT_EQ(golden->width, image.width);
  ASSERT_EQ(golden->height, image.height);
  ASSERT_EQ(golden->channels, 3);
  double total = 0.0;
  std::size_t far_off = 0;
  for (std::size_t i = 0; i < image.pixels.size(); i += 3) {
    int worst = 0;
    for (int c = 0; c < 3; ++c) {
      const int d = std::abs(int{image.pixels[i + c]} - int{golden->pixels[i + c]});
      total += d;
      worst = std::max(worst, d);
    }
    far_off += worst > 40 ? 1 : 0;
  }
  const double mean = total / static_cast<double>(image.pixels.size());
  EXPECT_LT(mean, 1.5) << "mean difference per channel";
  EXPECT_LT(static_cast<double>(far_off) / (image.width * image.height), 0.005) << "pixels far from the golden image";
}

// RenderParams::fxaa against no anti-aliasing and 4x MSAA, frames of the same step and camera.
// The edge smoothing is new with issue 13; the default (4x MSAA) images, golden one included, are
// unchanged by it.
struct AntiAliasedFrames {
  raster::Image aliased;
  raster::Image fxaa;
  raster::Image msaa4;
};

RenderParams sized(int width_px, int height_px) {
  RenderParams params;
  params.width_px = width_px;
  params.height_px = height_px;
  return params;
}

// Each renders the step before first, as in a replay (static cameras then reuse the terrain).
AntiAliasedFrames render_three_ways(const run::RunRecord& run, RenderParams params, std::size_t step,
                                    const CameraParams& cam) {
  AntiAliasedFrames out;
  const auto second_frame = [&] {
    auto r = make_renderer(run, params);
    EXPECT_TRUE(r->render_frame(step - 1, cam));
    return *r->render_frame(step, cam);
  };
  params.msaa_samples = 1;
  out.aliased = second_frame();
  params.fxaa = true;
  out.fxaa = second_frame();
  params.fxaa = false;
  params.msaa_samples = 4;
  out.msaa4 = second_frame();
  if (std::getenv("RIDGELINE_KEEP_IMAGES") != nullptr) {  // to look at them: /tmp/<camera>_<aa>.png
    const std::string stem = std::string("/tmp/") + to_string(cam.mode);
    EXPECT_TRUE(raster::write_png(stem + "_aliased.png", out.aliased));
    EXPECT_TRUE(raster::write_png(stem + "_fxaa.png", out.fxaa));
    EXPECT_TRUE(raster::write_png(stem + "_msaa4.png", out.msaa4));
  }
  return out;
}

int channel_difference(const raster::Image& a, const raster::Image& b, int x, int y) {
  int d = 0;
  for (int c = 0; c < 3; ++c) {
    d += std::abs(int{a.at(x, y)[c]} - int{b.at(x, y)[c]});
  }
  return d;
}

// Top-down, the edge smoothing changes the solids' outlines only: the crisp cells, the lines and
// the markers are the aliased frame's, pixel for pixel, away from the vehicle and the obstacles.
TEST(ReplayRenderer, FxaaTopViewSmoothsOnlyTheSolids) {
  const Scene scene = make_scene("render_fxaa_top", small_spec());
  const RenderParams params = sized(640, 480);
  const std::size_t step = 40;
  const CameraParams top;
  const AntiAliasedFrames f = render_three_ways(scene.run, params, step, top);
  auto r = make_renderer(scene.run, params);
  ASSERT_TRUE(r);
  std::vector<Eigen::Vector2d> solids;  // pixel centres and radii of the vehicle and obstacles
  std::vector<double> radii;
  const Eigen::Vector3d v = scene.written.trajectory[step];
  const auto px_per_m = [&](const Eigen::Vector2d& p) {
    const Eigen::Vector3d a(p.x(), p.y(), r->ground_z(p.x(), p.y()));
    return (project(*r, step, top, a + Eigen::Vector3d(1.0, 0.0, 0.0), params) - project(*r, step, top, a, params))
        .norm();
  };
  solids.push_back(project(*r, step, top, {v.x(), v.y(), r->ground_z(v.x(), v.y())}, params));
  radii.push_back(px_per_m(v.head<2>()) * 0.6 * (scene.run.vehicle.length_m + scene.run.vehicle.width_m) + 3.0);
  for (const run::ObstacleSample& o : scene.run.obstacles[step]) {
    solids.push_back(project(*r, step, top, {o.x_m, o.y_m, r->ground_z(o.x_m, o.y_m)}, params));
    radii.push_back(px_per_m({o.x_m, o.y_m}) * o.radius_m * 1.5 + 3.0);
  }
  int changed_near = 0;
  int changed_far = 0;
  for (int y = 0; y < params.height_px; ++y) {
    for (int x = 0; x < params.width_px; ++x) {
      if (channel_difference(f.fxaa, f.aliased, x, y) == 0) {
        continue;
      }
      bool near = false;
      for (std::size_t i = 0; i < solids.size(); ++i) {
        near = near || (Eigen::Vector2d(x + 0.5, y + 0.5) - solids[i]).norm() < radii[i];
      }
      ++(near ? changed_near : changed_far);
    }
  }
  EXPECT_GT(changed_near, 20) << "the solids' outlines are not smoothed";
  EXPECT_EQ(changed_far, 0) << "pixels changed away from the solids (crisp cells, lines or markers)";
}

// In the chase view the vehicle's outline is close to 4x MSAA's: nearer to it than the aliased one.
TEST(ReplayRenderer, FxaaChaseViewIsCloseToMsaa) {
  const Scene scene = make_scene("render_fxaa_chase", small_spec());
  const RenderParams params = sized(480, 360);
  const std::size_t step = 70;
  CameraParams chase;
  chase.mode = CameraMode::kChase;
  const AntiAliasedFrames f = render_three_ways(scene.run, params, step, chase);
  long aliased_to_msaa = 0;
  long fxaa_to_msaa = 0;
  int edge_pixels = 0;
  for (int y = 1; y + 1 < params.height_px; ++y) {
    for (int x = 1; x + 1 < params.width_px; ++x) {
      const int d = channel_difference(f.aliased, f.msaa4, x, y);
      if (d > 0) {  // where multisampling made a difference: the solids' edges
        aliased_to_msaa += d;
        fxaa_to_msaa += channel_difference(f.fxaa, f.msaa4, x, y);
        ++edge_pixels;
      }
    }
  }
  ASSERT_GT(edge_pixels, 100);
  EXPECT_LT(fxaa_to_msaa, 0.75 * aliased_to_msaa) << "over " << edge_pixels << " pixels that 4x MSAA changes";
}

TEST(Replay, WritesEveryKthStepAndListsWhatItWrote) {
  const Scene scene = make_scene("replay_loop", {});
  RenderParams params;
  params.width_px = 160;
  params.height_px = 96;
  params.msaa_samples = 1;
  auto renderer = make_renderer(scene.run, params);
  ASSERT_TRUE(renderer);
  const std::string dir = fresh_dir("replay_loop_frames");
  std::filesystem::create_directories(dir);
  ReplayFramesParams frames;
  frames.dir = dir;
  frames.every = 7;
  std::size_t asked = 0;
  const Expected<ReplayFrames> all =
      render_replay_frames(*renderer, scene.run, CameraParams{}, frames, [&](std::size_t done, std::size_t total) {
        EXPECT_EQ(done, ++asked);
        EXPECT_EQ(total, replay_frame_count(renderer->step_count(), 7));
        return true;
      });
  ASSERT_TRUE(all) << all.error().message;
  const std::size_t expected = (renderer->step_count() + 6) / 7;
  EXPECT_EQ(all->frames, expected);
  EXPECT_FALSE(all->stopped);
  EXPECT_EQ(asked, expected);
  std::ifstream csv(dir + "/frames.csv");
  std::string line;
  std::getline(csv, line);
  EXPECT_EQ(line, "frame,step,t");
  std::size_t rows = 0;
  while (std::getline(csv, line)) {
    EXPECT_EQ(line.substr(0, line.find(',', line.find(',') + 1)),
              std::to_string(rows) + "," + std::to_string(7 * rows));
    ++rows;
  }
  EXPECT_EQ(rows, expected);
  char last[32];
  std::snprintf(last, sizeof last, "/frame_%06zu.png", expected - 1);
  EXPECT_TRUE(raster::read_image(dir + last));

  // Stopped after the third frame: three frames, all three listed, nothing after them.
  const std::string stopped_dir = fresh_dir("replay_loop_stopped");
  std::filesystem::create_directories(stopped_dir);
  frames.dir = stopped_dir;
  frames.every = 1;
  const Expected<ReplayFrames> part = render_replay_frames(*renderer, scene.run, CameraParams{}, frames,
                                                           [](std::size_t done, std::size_t) { return done < 3; });
  ASSERT_TRUE(part) << part.error().message;
  EXPECT_TRUE(part->stopped);
  EXPECT_EQ(part->frames, 3U);
  EXPECT_TRUE(std::filesystem::exists(stopped_dir + "/frame_000002.png"));
  EXPECT_FALSE(std::filesystem::exists(stopped_dir + "/frame_000003.png"));
  std::ifstream part_csv(stopped_dir + "/frames.csv");
  rows = 0;
  while (std::getline(part_csv, line)) {
    ++rows;
  }
  EXPECT_EQ(rows, 4U);  // header + 3
  frames.every = 0;
  EXPECT_FALSE(render_replay_frames(*renderer, scene.run, CameraParams{}, frames));
}

TEST(FrameWriter, WritesEveryFrameAndReportsTheFirstError) {
  const std::string dir = fresh_dir("frame_writer");
  std::filesystem::create_directories(dir);
  {
    FrameWriter writer(2, 2);
    for (int i = 0; i < 6; ++i) {
      raster::Image image(32, 16, 3, static_cast<std::uint8_t>(i * 40));
      ASSERT_TRUE(writer.submit(std::move(image), dir + "/f" + std::to_string(i) + ".png"));
    }
    ASSERT_TRUE(writer.finish());
    EXPECT_EQ(writer.written(), 6U);
  }
  const Expected<raster::Image> back = raster::read_image(dir + "/f5.png");
  ASSERT_TRUE(back);
  EXPECT_EQ(back->pixels[0], 200);
  FrameWriter writer(1, 1);
  ASSERT_TRUE(writer.submit(raster::Image(8, 8, 3), dir + "/no/such/dir/f.png"));
  const Status s = writer.finish();
  ASSERT_FALSE(s);
  EXPECT_NE(s.error().message.find("no/such/dir"), std::string::npos);
  EXPECT_FALSE(writer.submit(raster::Image(8, 8, 3), dir + "/g.png"));
}

}  // namespace
}  // namespace ridgeline::render
