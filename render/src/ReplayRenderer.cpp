#include "ridgeline/render/ReplayRenderer.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>

#include "EdgeSmoothing.hpp"
#include "GlBuffers.hpp"
#include "GlContext.hpp"
#include "Overlays.hpp"
#include "TerrainSurface.hpp"
#include "VehicleModel.hpp"
#include "ridgeline/grid/Units.hpp"
#include "ridgeline/render/Font.hpp"

namespace ridgeline::render {

const char* to_string(ColorLayer layer) {
  switch (layer) {
    case ColorLayer::kElevation:
      return "elevation";
    case ColorLayer::kSlope:
      return "slope";
    case ColorLayer::kCost:
      return "cost";
    case ColorLayer::kClass:
      return "class";
  }
  return "?";
}

const EnumNames<ColorLayer>& color_layer_names() {
  static const auto table =
      enum_names({ColorLayer::kElevation, ColorLayer::kSlope, ColorLayer::kCost, ColorLayer::kClass});
  return table;
}

Expected<ColorLayer> color_layer_from_string(const std::string& word) {
  return parse_enum(color_layer_names(), word, "layer");
}

namespace {

using detail::Buffer;
using detail::GlContext;
using detail::push_line_vertex;
using detail::push_marker;
using detail::push_segments;
using detail::release;
using detail::upload;
using Vec3 = Eigen::Vector3d;
using Vec4f = Eigen::Vector4f;

const Vec4f kPathColor(0.84F, 0.10F, 0.11F, 1.0F);
const Vec4f kOldPathColor(0.84F, 0.10F, 0.11F, 0.45F);
const Vec4f kTrajectoryColor(0.12F, 0.40F, 0.95F, 1.0F);
const Vec4f kWaypointColor(1.0F, 0.85F, 0.10F, 1.0F);
const Vec4f kSubgoalColor(1.0F, 0.25F, 0.95F, 1.0F);
const Vec4f kStartColor(0.20F, 0.80F, 0.30F, 1.0F);
const Vec4f kGoalColor(1.0F, 1.0F, 1.0F, 1.0F);
const Vec4f kObstacleColor(0.98F, 0.50F, 0.05F, 1.0F);
const Vec4f kCollisionColor(0.95F, 0.1F, 0.1F, 1.0F);
const Vec4f kReplanColor(0.55F, 0.30F, 0.85F, 1.0F);
const Vec4f kMinimumColor(0.10F, 0.85F, 0.85F, 1.0F);

Rgb to_rgb(const Vec4f& c) {
  return {static_cast<std::uint8_t>(c.x() * 255.0F), static_cast<std::uint8_t>(c.y() * 255.0F),
          static_cast<std::uint8_t>(c.z() * 255.0F)};
}

std::string format(const char* fmt, double a) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, fmt, a);
  return buffer;
}

}  // namespace

struct ReplayRenderer::Impl {
  run::RunRecord run;
  RenderParams params;
  std::unique_ptr<GlContext> gl;
  std::unique_ptr<detail::TerrainSurface> surface;
  detail::VehicleModel vehicle_model;
  detail::LayerLegend layer_legend;
  Eigen::Vector2d offset{0.0, 0.0};  //!< map frame -> scene frame (floats stay precise)
  double lift_m{0.1};
  double ui_scale{1.0};
  int legend_width_px{0};
  raster::Image legend;

  detail::GlPainter painter;
  detail::TerrainMesh terrain;
  std::vector<Buffer> vehicle_parts;
  Buffer cylinder;
  Buffer skirt;
  Buffer trajectory;
  std::vector<std::size_t> trajectory_end;  //!< line vertices up to each step
  std::vector<Vec3> trajectory_points;      //!< draped, scene frame
  std::vector<Buffer> plan_paths;
  std::vector<Buffer> plan_markers;
  Buffer dynamic_lines;
  Buffer dynamic_markers;
  CameraScene camera_scene;
  bool background_valid{false};
  Eigen::Matrix4d background_vp{Eigen::Matrix4d::Zero()};

  ~Impl() {
    if (gl && gl->make_current()) {
      for (Buffer* b : {&cylinder, &skirt, &trajectory, &dynamic_lines, &dynamic_markers}) {
        release(*b);
      }
      for (auto* list : {&vehicle_parts, &plan_paths, &plan_markers}) {
        for (Buffer& b : *list) {
          release(b);
        }
      }
      terrain.release();
      painter.release();
    }
  }

  Vec3 scene_point(double x, double y, double height_above_ground) const {
    return {x - offset.x(), y - offset.y(), surface->ground_z(x, y) + height_above_ground};
  }

  // The polyline through map points, resampled every `step_m` and draped just above the ground.
  std::vector<Vec3> drape(const std::vector<Eigen::Vector2d>& points) const {
    std::vector<Vec3> out;
    const double step_m = 0.5 * run.cost.geometry.resolution_m;
    for (std::size_t i = 0; i < points.size(); ++i) {
      if (i > 0) {
        const Eigen::Vector2d a = points[i - 1];
        const Eigen::Vector2d d = points[i] - a;
        const int pieces = static_cast<int>(std::ceil(d.norm() / step_m));
        for (int k = 1; k < pieces; ++k) {
          const Eigen::Vector2d p = a + d * (static_cast<double>(k) / pieces);
          out.push_back(scene_point(p.x(), p.y(), lift_m));
        }
      }
      out.push_back(scene_point(points[i].x(), points[i].y(), lift_m));
    }
    return out;
  }

  double vehicle_scale_z() const { return 0.5 * (run.vehicle.length_m + run.vehicle.width_m); }

  // Pose of the vehicle on the ground: heading from the run, pitch and roll from the surface.
  Eigen::Matrix4d vehicle_transform(std::size_t step) const {
    const run::TrajectorySample& s = run.trajectory[step];
    const double l = run.vehicle.length_m;
    const double w = run.vehicle.width_m;
    const Eigen::Vector2d fwd(std::cos(s.heading_rad), std::sin(s.heading_rad));
    const Eigen::Vector2d left(-fwd.y(), fwd.x());
    const auto z = [&](const Eigen::Vector2d& p) { return surface->ground_z(p.x(), p.y()); };
    const Eigen::Vector2d c(s.x_m, s.y_m);
    const Vec3 f = Vec3(fwd.x() * l, fwd.y() * l, z(c + 0.5 * l * fwd) - z(c - 0.5 * l * fwd)).normalized();
    const Vec3 lft0 = Vec3(left.x() * w, left.y() * w, z(c + 0.5 * w * left) - z(c - 0.5 * w * left)).normalized();
    const Vec3 up = f.cross(lft0).normalized();
    const Vec3 lft = up.cross(f);
    Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
    m.block<3, 1>(0, 0) = f * l;
    m.block<3, 1>(0, 1) = lft * w;
    m.block<3, 1>(0, 2) = up * vehicle_scale_z();
    m.block<3, 1>(0, 3) = scene_point(s.x_m, s.y_m, 0.0);
    return m;
  }

  double vehicle_height_m() const { return vehicle_model.height * vehicle_scale_z(); }
  double obstacle_height_m(double radius_m) const { return std::max(1.4 * vehicle_height_m(), 0.8 * radius_m); }

  double top_pixels_per_metre() const { return render::top_pixels_per_metre(camera_scene); }

  // The overlays (Overlays.hpp), when params.overlay asks for them.
  void paste_overlays(raster::Image& image, bool top_view, const std::string& caption) const {
    if (!params.overlay) {
      return;
    }
    if (legend.width > 0) {
      detail::paste_legend(image, legend, ui_scale);
    }
    if (top_view) {
      detail::paste_scale_bar(image, top_pixels_per_metre(), params.width_px - legend_width_px);
    }
    detail::paste_caption(image, caption, ui_scale);
  }

  // The camera of a step in the scene frame.
  Expected<Eigen::Matrix4d> camera_matrix(std::size_t step, const CameraParams& cam) const {
    return camera_view_projection(camera_scene, step, cam);
  }

  // What the cameras need to know of the scene, once the surface, vehicle and legend are built.
  void build_camera_scene() {
    camera_scene.width_px = params.width_px;
    camera_scene.height_px = params.height_px;
    camera_scene.legend_width_px = legend_width_px;
    camera_scene.ui_scale = ui_scale;
    camera_scene.extent_m = run.cost.geometry.extent_m();
    camera_scene.offset_m = offset;
    camera_scene.z_min_m = surface->z_min();
    camera_scene.z_max_m = surface->z_max();
    camera_scene.vehicle_length_m = run.vehicle.length_m;
    camera_scene.vehicle_height_m = vehicle_height_m();
    camera_scene.dt_s = run.dt_s;
    camera_scene.trajectory = run.trajectory;
    camera_scene.scene_camera = run.fixed_camera;
    const detail::TerrainSurface* ground = surface.get();
    camera_scene.ground_z = [ground](double x_m, double y_m) { return ground->ground_z(x_m, y_m); };
  }

  Status build() {
    const grid::GridGeometry& g = run.cost.geometry;
    offset = g.origin_m + 0.5 * g.extent_m();
    ui_scale = std::max(1.0, params.height_px / 720.0);
    const double max_triangles =
        params.level_of_detail ? static_cast<double>(params.width_px) * params.height_px / params.pixels_per_triangle
                               : 0.0;
    surface = std::make_unique<detail::TerrainSurface>(run, params.z_scale,
                                                       detail::choose_lod_stride(g.width, g.height, max_triangles));
    lift_m = std::max(0.03, 0.2 * g.resolution_m);

    if (params.vehicle_model) {
      Expected<detail::VehicleModel> model = detail::vehicle_model_from_mesh(*params.vehicle_model);
      if (!model) {
        return model.error();
      }
      vehicle_model = std::move(*model);
    } else {
      vehicle_model = detail::box_vehicle_model();
    }

    if (Status s = painter.build(params.width_px, params.height_px, ui_scale); !s) {
      return s;
    }

    // Terrain mesh and texture.
    if (Status s = terrain.upload_mesh(*surface, offset, g.width, g.height); !s) {
      return s;
    }
    // A flat map has no elevation or slope to show: it shows its classes instead.
    const bool flat = run.elevation.values.empty();
    const ColorLayer layer = flat && (params.layer == ColorLayer::kElevation || params.layer == ColorLayer::kSlope)
                                 ? ColorLayer::kClass
                                 : params.layer;
    terrain.upload_texture(detail::build_terrain_texture(run, *surface, layer, params.colormap, layer_legend), g.width,
                           g.height);

    const double relief = surface->z_max() - surface->z_min();
    const double base_z = surface->z_min() - std::max(0.15 * relief, 0.02 * g.extent_m().maxCoeff());
    upload(skirt, surface->skirt(offset, base_z), {3, 3});

    // Vehicle parts and the obstacle cylinder.
    for (const detail::ModelPart& part : vehicle_model.parts) {
      Buffer b;
      upload(b, part.vertices, {3, 3});
      vehicle_parts.push_back(b);
    }
    std::vector<float> cyl;
    const int segments = 32;
    for (int i = 0; i < segments; ++i) {
      const double a0 = 2.0 * kPi * i / segments;
      const double a1 = 2.0 * kPi * (i + 1) / segments;
      const float c0 = static_cast<float>(std::cos(a0));
      const float s0 = static_cast<float>(std::sin(a0));
      const float c1 = static_cast<float>(std::cos(a1));
      const float s1 = static_cast<float>(std::sin(a1));
      cyl.insert(cyl.end(),
                 {c0, s0, 0, c0, s0, 0, c1, s1, 0, c1, s1, 0, c1, s1, 1, c1, s1, 0, c0, s0, 0, c0, s0, 0, c1, s1, 1,
                  c1, s1, 0, c0, s0, 1, c0, s0, 0, 0,  0,  1, 0,  0,  1, c0, s0, 1, 0,  0,  1, c1, s1, 1, 0,  0,  1});
    }
    upload(cylinder, cyl, {3, 3});

    // The trajectory, draped, with the line vertex count at each step.
    std::vector<Eigen::Vector2d> xy;
    for (const run::TrajectorySample& s : run.trajectory) {
      xy.emplace_back(s.x_m, s.y_m);
    }
    std::vector<float> traj;
    trajectory_end.assign(run.trajectory.size(), 0);
    trajectory_points.clear();
    for (std::size_t i = 0; i < xy.size(); ++i) {
      std::vector<Vec3> piece = i == 0 ? std::vector<Vec3>{} : drape({xy[i - 1], xy[i]});
      push_segments(traj, piece, kTrajectoryColor);
      trajectory_end[i] = traj.size() / 7;
      trajectory_points.push_back(scene_point(xy[i].x(), xy[i].y(), lift_m));
    }
    upload(trajectory, traj, {3, 4});

    // Plans: path lines and waypoint markers.
    for (const run::PlanRecord& plan : run.plans) {
      std::vector<float> lines;
      push_segments(lines, drape(plan.path), kPathColor);
      Buffer path;
      upload(path, lines, {3, 4});
      plan_paths.push_back(path);
      std::vector<float> markers;
      for (const Eigen::Vector2d& w : plan.waypoints) {
        push_marker(markers, scene_point(w.x(), w.y(), lift_m), kWaypointColor, static_cast<float>(5.0 * ui_scale),
                    0.0F);
      }
      Buffer m;
      upload(m, markers, {3, 4, 2});
      plan_markers.push_back(m);
    }
    if (params.overlay) {
      const std::vector<LegendEntry> symbols = {
          {to_rgb(kPathColor), "planned path"},     {to_rgb(kWaypointColor), "waypoints"},
          {to_rgb(kSubgoalColor), "sub-goal"},      {to_rgb(kTrajectoryColor), "driven"},
          {to_rgb(kObstacleColor), "moving obst."}, {to_rgb(kStartColor), "start"}};
      detail::Legend built = detail::build_legend(layer_legend, params.colormap, symbols, params.height_px);
      legend = std::move(built.image);
      legend_width_px = built.reserved_width_px;
    }
    build_camera_scene();
    return {};
  }

  void draw_obstacle(const run::ObstacleSample& o, const Eigen::Matrix4d& vp) const {
    Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
    m(0, 0) = o.radius_m;
    m(1, 1) = o.radius_m;
    m(2, 2) = obstacle_height_m(o.radius_m);
    m.block<3, 1>(0, 3) = scene_point(o.x_m, o.y_m, 0.0) - Vec3(0, 0, 0.2 * o.radius_m);
    m(2, 2) += 0.2 * o.radius_m;
    painter.solid(cylinder, vp, m, kObstacleColor.head<3>());
  }

  // Alpha tells the edge smoothing (RenderParams::fxaa) what it may change: 1 what it smooths
  // (everything in perspective, the solids top-down), 0.5 what it changes only next to that (the
  // top view's crisp cells and the background), 0 nothing (overlays clear alpha where drawn).
  void begin_frame(bool perspective_camera) const {
    glDisable(GL_BLEND);  // the overlays' blending, from the frame before, must not reach the solids' alpha
    if (perspective_camera) {
      glClearColor(0.80F, 0.86F, 0.92F, 1.0F);
    } else {
      glClearColor(0.97F, 0.97F, 0.96F, 0.5F);
    }
    glDepthMask(GL_TRUE);  // glClear honours the depth mask, which the overlays turn off
  }

  void draw_terrain(const Eigen::Matrix4d& vp, bool crisp_cells) const {
    const grid::GridGeometry& g = run.cost.geometry;
    terrain.draw(painter, vp, crisp_cells, g.origin_m - offset,
                 Eigen::Vector2d(1.0 / g.extent_m().x(), 1.0 / g.extent_m().y()), gl->samples() > 1);
  }

  // Clears and draws the terrain, or, for a camera that has not moved since the last frame of a
  // static camera, copies the stored terrain image and depth back (most of a frame's cost).
  void draw_background(const Eigen::Matrix4d& vp, const CameraParams& cam) {
    const bool perspective_camera = cam.mode != CameraMode::kTop;
    const bool cacheable = cam.mode == CameraMode::kTop || cam.mode == CameraMode::kFixed;
    begin_frame(perspective_camera);
    if (cacheable && background_valid && vp == background_vp) {
      gl->restore_background();
      return;
    }
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    draw_terrain(vp, !perspective_camera);
    if (perspective_camera) {
      painter.solid(skirt, vp, Eigen::Matrix4d::Identity(), Eigen::Vector3f(0.50F, 0.46F, 0.41F));
    }
    if (cacheable) {
      gl->store_background();
      background_valid = true;
      background_vp = vp;
    }
  }

  void draw_vehicle(std::size_t step, const Eigen::Matrix4d& vp) const {
    const Eigen::Matrix4d m = vehicle_transform(step);
    for (std::size_t i = 0; i < vehicle_parts.size(); ++i) {
      painter.solid(vehicle_parts[i], vp, m, vehicle_model.parts[i].color);
    }
  }

  void begin_overlays() const {
    glEnable(GL_BLEND);
    // Alpha: cleared by coverage, so that the edge smoothing leaves the overlays alone.
    glBlendFuncSeparate(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA, GL_ZERO, GL_ONE_MINUS_SRC_ALPHA);
    glDepthMask(GL_FALSE);
  }

  std::size_t plan_index_at(double t_s) const {
    const run::PlanRecord& plan = run.plan_at(t_s);
    return static_cast<std::size_t>(&plan - run.plans.data());
  }

  void read_image(raster::Image& image) const {
    if (params.fxaa) {
      detail::smooth_edges(gl->read_rgba(), params.width_px, params.height_px, image);
    } else {
      gl->read_rgb(image);
    }
  }

  Expected<raster::Image> frame(std::size_t step, const CameraParams& cam) {
    if (!gl->make_current()) {
      return Error{ErrorCode::kUnsupported, "cannot bind the OSMesa context to this thread"};
    }
    Expected<Eigen::Matrix4d> vp_or = camera_matrix(step, cam);
    if (!vp_or) {
      return vp_or.error();
    }
    const Eigen::Matrix4d& vp = *vp_or;
    const bool persp = cam.mode != CameraMode::kTop;
    draw_background(vp, cam);
    const run::TrajectorySample& s = run.trajectory[step];
    for (const run::ObstacleSample& o : run.obstacles[step]) {
      draw_obstacle(o, vp);
    }
    draw_vehicle(step, vp);

    begin_overlays();
    const double bias = persp ? 2e-5 : 1e-3;
    const std::size_t plan = plan_index_at(s.t_s);
    const double line_r = 2.2 * ui_scale;
    painter.lines(plan_paths[plan], 0, plan_paths[plan].count, vp, line_r, true, bias);
    painter.lines(trajectory, 0, static_cast<GLsizei>(trajectory_end[step]), vp, line_r * 1.1, true, bias * 1.5);

    // motion trails of the moving obstacles
    std::vector<float> lines;
    const std::size_t trail_steps = static_cast<std::size_t>(std::round(params.trail_s / std::max(run.dt_s, 1e-3)));
    for (const run::ObstacleSample& o : run.obstacles[step]) {
      std::vector<Vec3> points;
      std::vector<float> alphas;
      const std::size_t first = step >= trail_steps ? step - trail_steps : 0;
      for (std::size_t k = first; k <= step; ++k) {
        for (const run::ObstacleSample& q : run.obstacles[k]) {
          if (q.id == o.id) {
            points.push_back(scene_point(q.x_m, q.y_m, lift_m));
            alphas.push_back(static_cast<float>(0.9 * (static_cast<double>(k - first) + 1.0) / (step - first + 1.0)));
          }
        }
      }
      for (std::size_t i = 0; i + 1 < points.size(); ++i) {
        Vec4f c = kObstacleColor;
        c[3] = alphas[i];
        push_line_vertex(lines, points[i], c);
        c[3] = alphas[i + 1];
        push_line_vertex(lines, points[i + 1], c);
      }
    }
    upload(dynamic_lines, lines, {3, 4}, true);
    painter.lines(dynamic_lines, 0, dynamic_lines.count, vp, 1.8 * ui_scale, false, bias);

    painter.markers(plan_markers[plan], vp, bias * 2);
    std::vector<float> markers;
    const run::PlanRecord& active = run.plans[plan];
    push_marker(markers, scene_point(run.start_m.x(), run.start_m.y(), lift_m), kStartColor,
                static_cast<float>(6.0 * ui_scale), 0.0F);
    push_marker(markers, scene_point(run.goal_m.x(), run.goal_m.y(), lift_m), kGoalColor,
                static_cast<float>(7.0 * ui_scale), 2.0F);
    if (s.subgoal >= 0 && static_cast<std::size_t>(s.subgoal) < active.waypoints.size()) {
      const Eigen::Vector2d& g = active.waypoints[static_cast<std::size_t>(s.subgoal)];
      push_marker(markers, scene_point(g.x(), g.y(), lift_m), kSubgoalColor, static_cast<float>(11.0 * ui_scale), 1.0F);
    }
    upload(dynamic_markers, markers, {3, 4, 2}, true);
    painter.markers(dynamic_markers, vp, bias * 3);

    raster::Image image;
    read_image(image);
    std::string text =
        "t    " + format("%.1f s", s.t_s) + "\nv    " + format("%.2f m/s", s.speed_mps) + "\nmode " + s.mode;
    if (!active.waypoints.empty()) {
      text += "\nwp   " + std::to_string(std::min<int>(s.subgoal + 1, static_cast<int>(active.waypoints.size()))) +
              "/" + std::to_string(active.waypoints.size());
    }
    paste_overlays(image, cam.mode == CameraMode::kTop, text);
    return image;
  }

  Expected<raster::Image> summary(const CameraParams& cam) {
    if (!gl->make_current()) {
      return Error{ErrorCode::kUnsupported, "cannot bind the OSMesa context to this thread"};
    }
    const std::size_t last = run.trajectory.size() - 1;
    Expected<Eigen::Matrix4d> vp_or = camera_matrix(last, cam);
    if (!vp_or) {
      return vp_or.error();
    }
    const Eigen::Matrix4d& vp = *vp_or;
    const bool persp = cam.mode != CameraMode::kTop;
    draw_background(vp, cam);
    for (const run::ObstacleSample& o : run.obstacles[last]) {
      draw_obstacle(o, vp);
    }
    draw_vehicle(last, vp);
    begin_overlays();
    const double bias = persp ? 2e-5 : 1e-3;
    // earlier plans faded, the last plan in full
    for (std::size_t p = 0; p + 1 < plan_paths.size(); ++p) {
      painter.lines(plan_paths[p], 0, plan_paths[p].count, vp, 1.4 * ui_scale, false, bias, &kOldPathColor);
    }
    const std::size_t final_plan = plan_paths.size() - 1;
    painter.lines(plan_paths[final_plan], 0, plan_paths[final_plan].count, vp, 2.2 * ui_scale, true, bias);
    painter.lines(trajectory, 0, static_cast<GLsizei>(trajectory_end[last]), vp, 2.4 * ui_scale, true, bias * 1.5);
    // the full tracks of the moving obstacles
    std::vector<float> lines;
    std::map<int, Vec3> previous;
    for (std::size_t k = 0; k <= last; ++k) {
      for (const run::ObstacleSample& o : run.obstacles[k]) {
        const Vec3 p = scene_point(o.x_m, o.y_m, lift_m);
        const auto it = previous.find(o.id);
        if (it != previous.end()) {
          Vec4f c = kObstacleColor;
          c[3] = 0.55F;
          push_line_vertex(lines, it->second, c);
          push_line_vertex(lines, p, c);
        }
        previous[o.id] = p;
      }
    }
    upload(dynamic_lines, lines, {3, 4}, true);
    painter.lines(dynamic_lines, 0, dynamic_lines.count, vp, 1.2 * ui_scale, false, bias);
    painter.markers(plan_markers[final_plan], vp, bias * 2);
    std::vector<float> markers;
    push_marker(markers, scene_point(run.start_m.x(), run.start_m.y(), lift_m), kStartColor,
                static_cast<float>(6.0 * ui_scale), 0.0F);
    push_marker(markers, scene_point(run.goal_m.x(), run.goal_m.y(), lift_m), kGoalColor,
                static_cast<float>(7.0 * ui_scale), 2.0F);
    for (const run::RunEvent& e : run.events) {
      Vec4f color;
      float style = 0.0F;
      if (e.type == "collision") {
        color = kCollisionColor;
        style = 2.0F;
      } else if (e.type == "replan") {
        color = kReplanColor;
      } else if (e.type == "local_minimum") {
        color = kMinimumColor;
      } else {
        continue;
      }
      const auto it = std::lower_bound(run.trajectory.begin(), run.trajectory.end(), e.t_s,
                                       [](const run::TrajectorySample& s, double t) { return s.t_s < t; });
      const run::TrajectorySample& s = it == run.trajectory.end() ? run.trajectory.back() : *it;
      push_marker(markers, scene_point(s.x_m, s.y_m, lift_m), color, static_cast<float>(6.0 * ui_scale), style);
    }
    upload(dynamic_markers, markers, {3, 4, 2}, true);
    painter.markers(dynamic_markers, vp, bias * 3);

    raster::Image image;
    read_image(image);
    const run::TrajectorySample& end = run.trajectory[last];
    std::string text = "run  " + run.status + "\ntime " + format("%.1f s", end.t_s) + "\npath " +
                       format("%.1f m", run.path_length_m) + "\nreplans " + std::to_string(run.replan_count);
    paste_overlays(image, cam.mode == CameraMode::kTop, text);
    return image;
  }
};

ReplayRenderer::ReplayRenderer(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
ReplayRenderer::~ReplayRenderer() = default;

Expected<std::unique_ptr<ReplayRenderer>> ReplayRenderer::create(const run::RunRecord& run,
                                                                 const RenderParams& params) {
  if (run.trajectory.empty() || run.plans.empty() || run.cost.geometry.empty()) {
    return Error{ErrorCode::kInvalidArgument, "the run has no trajectory, plan or grid to render"};
  }
  if (run.obstacles.size() != run.trajectory.size()) {
    return Error{ErrorCode::kInvalidArgument, "the run's obstacles are not grouped per trajectory step"};
  }
  if (!(params.z_scale > 0.0) || !(params.pixels_per_triangle > 0.0) || !(params.trail_s >= 0.0)) {
    return Error{ErrorCode::kInvalidArgument, "z_scale and pixels_per_triangle must be positive, trail_s >= 0"};
  }
  auto impl = std::make_unique<Impl>();
  impl->run = run;
  impl->params = params;
  Expected<std::unique_ptr<GlContext>> gl =
      GlContext::create(params.width_px, params.height_px, params.fxaa ? 1 : params.msaa_samples);
  if (!gl) {
    return gl.error();
  }
  impl->gl = std::move(*gl);
  const Status built = impl->build();
  if (!built) {
    return built.error();
  }
  return std::unique_ptr<ReplayRenderer>(new ReplayRenderer(std::move(impl)));
}

std::size_t ReplayRenderer::step_count() const { return impl_->run.trajectory.size(); }

Expected<raster::Image> ReplayRenderer::render_frame(std::size_t step, const CameraParams& camera) {
  if (step >= step_count()) {
    return Error{ErrorCode::kInvalidArgument, "step " + std::to_string(step) + " is past the trajectory's " +
                                                  std::to_string(step_count()) + " steps"};
  }
  return impl_->frame(step, camera);
}

Expected<raster::Image> ReplayRenderer::render_summary(const CameraParams& camera) { return impl_->summary(camera); }

Expected<Eigen::Matrix4d> ReplayRenderer::view_projection(std::size_t step, const CameraParams& camera) const {
  if (step >= step_count()) {
    return Error{ErrorCode::kInvalidArgument, "step " + std::to_string(step) + " is past the trajectory"};
  }
  Expected<Eigen::Matrix4d> vp = impl_->camera_matrix(step, camera);
  if (!vp) {
    return vp.error();
  }
  Eigen::Matrix4d to_scene = Eigen::Matrix4d::Identity();
  to_scene(0, 3) = -impl_->offset.x();
  to_scene(1, 3) = -impl_->offset.y();
  return Eigen::Matrix4d(*vp * to_scene);
}

double ReplayRenderer::ground_z(double x_m, double y_m) const { return impl_->surface->ground_z(x_m, y_m); }
std::size_t ReplayRenderer::terrain_triangle_count() const { return impl_->surface->triangle_count(); }
int ReplayRenderer::terrain_lod_stride() const { return impl_->surface->stride(); }

}  // namespace ridgeline::render
