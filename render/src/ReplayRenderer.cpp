#include "ridgeline/render/ReplayRenderer.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>

#include "EdgeSmoothing.hpp"
#include "GlContext.hpp"
#include "Shaders.hpp"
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

using detail::GlContext;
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
const Vec4f kCasingColor(0.05F, 0.05F, 0.07F, 0.85F);
const Vec4f kCollisionColor(0.95F, 0.1F, 0.1F, 1.0F);
const Vec4f kReplanColor(0.55F, 0.30F, 0.85F, 1.0F);
const Vec4f kMinimumColor(0.10F, 0.85F, 0.85F, 1.0F);

Rgb to_rgb(const Vec4f& c) {
  return {static_cast<std::uint8_t>(c.x() * 255.0F), static_cast<std::uint8_t>(c.y() * 255.0F),
          static_cast<std::uint8_t>(c.z() * 255.0F)};
}

struct Buffer {
  GLuint vao{0};
  GLuint vbo{0};
  GLsizei count{0};  //!< vertices
};

// Uploads interleaved floats; `layout` lists the component count of each attribute.
void upload(Buffer& b, const std::vector<float>& data, std::initializer_list<int> layout, bool dynamic = false) {
  if (b.vao == 0) {
    glGenVertexArrays(1, &b.vao);
    glGenBuffers(1, &b.vbo);
    glBindVertexArray(b.vao);
    glBindBuffer(GL_ARRAY_BUFFER, b.vbo);
    int stride = 0;
    for (int n : layout) {
      stride += n;
    }
    int offset = 0;
    GLuint index = 0;
    for (int n : layout) {
      glEnableVertexAttribArray(index);
      glVertexAttribPointer(index, n, GL_FLOAT, GL_FALSE, stride * static_cast<GLsizei>(sizeof(float)),
                            reinterpret_cast<const void*>(static_cast<std::uintptr_t>(offset) * sizeof(float)));
      offset += n;
      ++index;
    }
    b.count = 0;
  }
  glBindBuffer(GL_ARRAY_BUFFER, b.vbo);
  glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(data.size() * sizeof(float)),
               data.empty() ? nullptr : data.data(), dynamic ? GL_STREAM_DRAW : GL_STATIC_DRAW);
  int stride = 0;
  for (int n : layout) {
    stride += n;
  }
  b.count = static_cast<GLsizei>(data.size() / static_cast<std::size_t>(stride));
}

void release(Buffer& b) {
  if (b.vao != 0) {
    glDeleteVertexArrays(1, &b.vao);
    glDeleteBuffers(1, &b.vbo);
    b = Buffer{};
  }
}

void push_line_vertex(std::vector<float>& out, const Vec3& p, const Vec4f& c) {
  out.insert(out.end(),
             {static_cast<float>(p.x()), static_cast<float>(p.y()), static_cast<float>(p.z()), c[0], c[1], c[2], c[3]});
}

void push_segments(std::vector<float>& out, const std::vector<Vec3>& points, const Vec4f& color) {
  for (std::size_t i = 0; i + 1 < points.size(); ++i) {
    push_line_vertex(out, points[i], color);
    push_line_vertex(out, points[i + 1], color);
  }
}

void push_marker(std::vector<float>& out, const Vec3& p, const Vec4f& c, float radius_px, float style) {
  out.insert(out.end(), {static_cast<float>(p.x()), static_cast<float>(p.y()), static_cast<float>(p.z()), c[0], c[1],
                         c[2], c[3], radius_px, style});
}

std::string format(const char* fmt, double a) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, fmt, a);
  return buffer;
}

}  // namespace

struct ReplayRenderer::Impl {
  RunData run;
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

  GLuint terrain_program{0};
  GLuint depth_program{0};
  GLuint lit_program{0};
  GLuint line_program{0};
  GLuint marker_program{0};
  GLuint terrain_vao{0};
  GLuint terrain_vbo{0};
  GLuint terrain_ibo{0};
  GLuint terrain_texture{0};
  std::vector<detail::TerrainSurface::Chunk> terrain_chunks;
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
      glDeleteVertexArrays(1, &terrain_vao);
      glDeleteBuffers(1, &terrain_vbo);
      glDeleteBuffers(1, &terrain_ibo);
      glDeleteTextures(1, &terrain_texture);
      for (GLuint p : {terrain_program, depth_program, lit_program, line_program, marker_program}) {
        glDeleteProgram(p);
      }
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
    const TrajectorySample& s = run.trajectory[step];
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

  // A scale bar of a round length (1, 2 or 5 times a power of ten) at the bottom left, top view.
  void paste_scale_bar(raster::Image& image) const {
    if (!params.overlay) {
      return;
    }
    const double ppm = top_pixels_per_metre();
    const double target_m = 0.18 * (params.width_px - legend_width_px) / ppm;
    const double decade = std::pow(10.0, std::floor(std::log10(target_m)));
    double length_m = decade;
    for (double f : {2.0, 5.0, 10.0}) {
      if (f * decade <= target_m) {
        length_m = f * decade;
      }
    }
    const int scale = text_scale();
    const int bar = static_cast<int>(std::lround(length_m * ppm));
    const std::string label = length_m >= 1.0 ? format("%.0f m", length_m) : format("%.1f m", length_m);
    const int x0 = 8 * scale;
    const int y1 = image.height - 8 * scale;
    const int panel_w = std::max(bar, Font::text_width_px(label, scale)) + 16 * scale;
    const int panel_h = Font::text_height_px(label, scale) + 22 * scale;
    blend_rect(image, x0, y1 - panel_h, x0 + panel_w, y1, {15, 18, 24}, 0.72);
    const int bx = x0 + 8 * scale;
    const int by = y1 - 9 * scale;
    blend_rect(image, bx, by, bx + bar, by + 3 * scale, {255, 255, 255}, 1.0);
    blend_rect(image, bx, by - 4 * scale, bx + scale, by + 3 * scale, {255, 255, 255}, 1.0);
    blend_rect(image, bx + bar - scale, by - 4 * scale, bx + bar, by + 3 * scale, {255, 255, 255}, 1.0);
    draw_text(image, bx, y1 - panel_h + 6 * scale, label, {255, 255, 255}, scale);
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

    using namespace detail::shaders;
    const std::pair<GLuint*, std::array<const char*, 3>> programs[] = {
        {&terrain_program, {kTerrainVertex, "", kTerrainFragment}},
        {&depth_program, {kDepthVertex, "", kDepthFragment}},
        {&lit_program, {kLitVertex, "", kLitFragment}},
        {&line_program, {kLineVertex, kLineGeometry, kLineFragment}},
        {&marker_program, {kMarkerVertex, kMarkerGeometry, kMarkerFragment}}};
    for (const auto& [target, sources] : programs) {
      Expected<GLuint> p = detail::build_program(sources[0], sources[1], sources[2]);
      if (!p) {
        return p.error();
      }
      *target = *p;
    }

    // Terrain mesh and texture.
    const std::vector<float> vertices = surface->vertices(offset);
    const std::vector<std::uint32_t> indices = surface->indices();
    glGenVertexArrays(1, &terrain_vao);
    glBindVertexArray(terrain_vao);
    glGenBuffers(1, &terrain_vbo);
    glBindBuffer(GL_ARRAY_BUFFER, terrain_vbo);
    glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(vertices.size() * sizeof(float)), vertices.data(),
                 GL_STATIC_DRAW);
    glEnableVertexAttribArray(0);
    glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, 3 * sizeof(float), nullptr);
    glGenBuffers(1, &terrain_ibo);
    glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, terrain_ibo);
    glBufferData(GL_ELEMENT_ARRAY_BUFFER, static_cast<GLsizeiptr>(indices.size() * sizeof(std::uint32_t)),
                 indices.data(), GL_STATIC_DRAW);
    terrain_chunks = surface->chunks(offset);
    GLint max_texture = 0;
    glGetIntegerv(GL_MAX_TEXTURE_SIZE, &max_texture);
    if (g.width > max_texture || g.height > max_texture) {
      return Error{ErrorCode::kLimitExceeded, "the grid (" + std::to_string(g.width) + "x" + std::to_string(g.height) +
                                                  " cells) exceeds this OpenGL's texture limit of " +
                                                  std::to_string(max_texture)};
    }
    // A flat map has no elevation or slope to show: it shows its classes instead.
    const bool flat = run.elevation.values.empty();
    const ColorLayer layer = flat && (params.layer == ColorLayer::kElevation || params.layer == ColorLayer::kSlope)
                                 ? ColorLayer::kClass
                                 : params.layer;
    const std::vector<std::uint8_t> texels =
        detail::build_terrain_texture(run, *surface, layer, params.colormap, layer_legend);
    glGenTextures(1, &terrain_texture);
    glBindTexture(GL_TEXTURE_2D, terrain_texture);
    glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
    glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA8, g.width, g.height, 0, GL_RGBA, GL_UNSIGNED_BYTE, texels.data());
    glGenerateMipmap(GL_TEXTURE_2D);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR_MIPMAP_NEAREST);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);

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
    for (const TrajectorySample& s : run.trajectory) {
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
    for (const PlanRecord& plan : run.plans) {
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
    build_legend();
    build_camera_scene();
    return {};
  }

  // Scale of the legend's and scale bar's text: 2 at 720 rows, 1 below 540.
  int text_scale() const { return std::max(1, static_cast<int>(std::lround(params.height_px / 360.0))); }

  void build_legend() {
    if (!params.overlay) {
      legend_width_px = 0;
      return;
    }
    const int scale = text_scale();
    raster::Image scratch(400 * scale, params.height_px, 3, 255);
    int widest = 0;
    int y = 10 * scale;
    const int x = 10 * scale;
    if (layer_legend.colorbar) {
      const int bar = std::min(200 * scale, params.height_px / 3);
      widest = std::max(widest, draw_colorbar(scratch, x, y, bar, params.colormap, layer_legend.min_value,
                                              layer_legend.max_value, layer_legend.title, scale));
      y += Font::text_height_px(layer_legend.title, scale) + bar + 16 * scale;
    }
    if (!layer_legend.entries.empty()) {
      const std::string title = layer_legend.colorbar ? "" : layer_legend.title;
      widest = std::max(widest, draw_categorical_legend(scratch, x, y, layer_legend.entries, title, scale));
      y += (title.empty() ? 0 : Font::text_height_px(title, scale) + 6 * scale) +
           static_cast<int>(layer_legend.entries.size()) * 15 * scale + 8 * scale;
    }
    const std::vector<LegendEntry> symbols = {
        {to_rgb(kPathColor), "planned path"},     {to_rgb(kWaypointColor), "waypoints"},
        {to_rgb(kSubgoalColor), "sub-goal"},      {to_rgb(kTrajectoryColor), "driven"},
        {to_rgb(kObstacleColor), "moving obst."}, {to_rgb(kStartColor), "start"}};
    widest = std::max(widest, draw_categorical_legend(scratch, x, y, symbols, "", scale));
    y += static_cast<int>(symbols.size()) * 15 * scale;
    // Clipped to the scratch image: on small frames the legend is taller than the frame (the
    // sanitizer build found the copy below reading past the scratch image).
    const int w = std::min(widest + 20 * scale, scratch.width);
    const int h = std::min(y + 6 * scale, scratch.height);
    legend = raster::Image(w, h, 3);
    for (int row = 0; row < h; ++row) {
      std::copy_n(scratch.at(0, row), static_cast<std::size_t>(w) * 3, legend.at(0, row));
    }
    legend_width_px = w + 14 * scale;
  }

  void set_mvp(GLuint program, const Eigen::Matrix4d& mvp) const {
    const Eigen::Matrix4f m = mvp.cast<float>();
    glUniformMatrix4fv(glGetUniformLocation(program, "u_mvp"), 1, GL_FALSE, m.data());
  }

  void draw_lines(const Buffer& b, GLint first, GLsizei count, const Eigen::Matrix4d& vp, double radius_px, bool casing,
                  double bias, const Vec4f* color = nullptr) const {
    if (count < 2) {
      return;
    }
    glUseProgram(line_program);
    set_mvp(line_program, vp);
    glUniform2f(glGetUniformLocation(line_program, "u_viewport"), static_cast<float>(params.width_px),
                static_cast<float>(params.height_px));
    glUniform1f(glGetUniformLocation(line_program, "u_depth_bias"), static_cast<float>(bias));
    glBindVertexArray(b.vao);
    if (casing) {
      glUniform1i(glGetUniformLocation(line_program, "u_use_override"), 1);
      glUniform4fv(glGetUniformLocation(line_program, "u_override"), 1, kCasingColor.data());
      glUniform1f(glGetUniformLocation(line_program, "u_radius_px"), static_cast<float>(radius_px + 1.3 * ui_scale));
      glDrawArrays(GL_LINES, first, count);
    }
    glUniform1i(glGetUniformLocation(line_program, "u_use_override"), color != nullptr ? 1 : 0);
    if (color != nullptr) {
      glUniform4fv(glGetUniformLocation(line_program, "u_override"), 1, color->data());
    }
    glUniform1f(glGetUniformLocation(line_program, "u_radius_px"), static_cast<float>(radius_px));
    glDrawArrays(GL_LINES, first, count);
  }

  void draw_markers(const Buffer& b, const Eigen::Matrix4d& vp, double bias) const {
    if (b.count == 0) {
      return;
    }
    glUseProgram(marker_program);
    set_mvp(marker_program, vp);
    glUniform2f(glGetUniformLocation(marker_program, "u_viewport"), static_cast<float>(params.width_px),
                static_cast<float>(params.height_px));
    glUniform1f(glGetUniformLocation(marker_program, "u_depth_bias"), static_cast<float>(bias));
    glBindVertexArray(b.vao);
    glDrawArrays(GL_POINTS, 0, b.count);
  }

  void draw_solid(const Buffer& b, const Eigen::Matrix4d& vp, const Eigen::Matrix4d& model,
                  const Eigen::Vector3f& color) const {
    glUseProgram(lit_program);
    set_mvp(lit_program, vp * model);
    const Eigen::Matrix3f normal = model.block<3, 3>(0, 0).inverse().transpose().cast<float>();
    glUniformMatrix3fv(glGetUniformLocation(lit_program, "u_normal_matrix"), 1, GL_FALSE, normal.data());
    const Eigen::Vector3f light = Eigen::Vector3f(-0.45F, 0.55F, 0.70F).normalized();
    glUniform3fv(glGetUniformLocation(lit_program, "u_light"), 1, light.data());
    const Eigen::Vector4f c(color.x(), color.y(), color.z(), 1.0F);
    glUniform4fv(glGetUniformLocation(lit_program, "u_color"), 1, c.data());
    glBindVertexArray(b.vao);
    glDrawArrays(GL_TRIANGLES, 0, b.count);
  }

  void draw_obstacle(const ObstacleSample& o, const Eigen::Matrix4d& vp) const {
    Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
    m(0, 0) = o.radius_m;
    m(1, 1) = o.radius_m;
    m(2, 2) = obstacle_height_m(o.radius_m);
    m.block<3, 1>(0, 3) = scene_point(o.x_m, o.y_m, 0.0) - Vec3(0, 0, 0.2 * o.radius_m);
    m(2, 2) += 0.2 * o.radius_m;
    draw_solid(cylinder, vp, m, kObstacleColor.head<3>());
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

  struct VisibleChunks {
    std::vector<GLsizei> counts;
    std::vector<const void*> offsets;  //!< into the index buffer [bytes]
  };

  // The terrain chunks whose bounding boxes the camera may see, nearest first (depth-tested
  // fragments behind drawn ground are not shaded, so near-to-far saves shading on hills).
  VisibleChunks visible_chunks(const Eigen::Matrix4d& vp) const {
    std::vector<std::pair<double, const detail::TerrainSurface::Chunk*>> order;
    for (const detail::TerrainSurface::Chunk& c : terrain_chunks) {
      int outside[6] = {0, 0, 0, 0, 0, 0};
      for (int corner = 0; corner < 8; ++corner) {
        const Eigen::Vector4d p =
            vp * Eigen::Vector4d((corner & 1) ? c.hi.x() : c.lo.x(), (corner & 2) ? c.hi.y() : c.lo.y(),
                                 (corner & 4) ? c.hi.z() : c.lo.z(), 1.0);
        for (int axis = 0; axis < 3; ++axis) {
          outside[2 * axis] += p[axis] < -p.w() ? 1 : 0;
          outside[2 * axis + 1] += p[axis] > p.w() ? 1 : 0;
        }
      }
      if (std::find(std::begin(outside), std::end(outside), 8) == std::end(outside)) {
        const Eigen::Vector3f centre = 0.5F * (c.lo + c.hi);
        order.emplace_back((vp.row(3) * Eigen::Vector4d(centre.x(), centre.y(), centre.z(), 1.0))(0), &c);
      }
    }
    std::sort(order.begin(), order.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
    VisibleChunks out;
    for (const auto& [depth, c] : order) {
      out.counts.push_back(static_cast<GLsizei>(c->index_count));
      out.offsets.push_back(
          reinterpret_cast<const void*>(static_cast<std::uintptr_t>(c->first_index) * sizeof(std::uint32_t)));
    }
    return out;
  }

  void draw_terrain(const Eigen::Matrix4d& vp, bool crisp_cells) const {
    glEnable(GL_DEPTH_TEST);
    glDepthFunc(GL_LEQUAL);
    glDepthMask(GL_TRUE);
    glDisable(GL_BLEND);
    glDisable(GL_CULL_FACE);
    glUseProgram(terrain_program);
    set_mvp(terrain_program, vp);
    const grid::GridGeometry& g = run.cost.geometry;
    const Eigen::Vector2d origin = g.origin_m - offset;
    glUniform2f(glGetUniformLocation(terrain_program, "u_uv_origin"), static_cast<float>(origin.x()),
                static_cast<float>(origin.y()));
    glUniform2f(glGetUniformLocation(terrain_program, "u_uv_scale"), static_cast<float>(1.0 / g.extent_m().x()),
                static_cast<float>(1.0 / g.extent_m().y()));
    glActiveTexture(GL_TEXTURE0);
    glBindTexture(GL_TEXTURE_2D, terrain_texture);
    // Top-down, cells are drawn as the crisp squares they are; in perspective, smoothly.
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, crisp_cells ? GL_NEAREST : GL_LINEAR);
    glUniform1i(glGetUniformLocation(terrain_program, "u_texture"), 0);
    glUniform1f(glGetUniformLocation(terrain_program, "u_edge_alpha"), crisp_cells ? 0.5F : 1.0F);
    glBindVertexArray(terrain_vao);
    const VisibleChunks visible = visible_chunks(vp);
    const auto draw = [&] {
      glMultiDrawElements(GL_TRIANGLES, visible.counts.data(), GL_UNSIGNED_INT, visible.offsets.data(),
                          static_cast<GLsizei>(visible.counts.size()));
    };
    // The terrain is the bulk of the fragments and has no edges worth smoothing but its outline:
    // its colour is shaded once per pixel (a fraction of multisampled shading). Without
    // multisampling llvmpipe leaves the other samples' depth untouched, so a depth-only
    // multisampled pass follows; the solids drawn later are then hidden by hills correctly.
    glDisable(GL_MULTISAMPLE);
    draw();
    glEnable(GL_MULTISAMPLE);
    if (gl->samples() > 1) {
      glUseProgram(depth_program);
      set_mvp(depth_program, vp);
      glColorMask(GL_FALSE, GL_FALSE, GL_FALSE, GL_FALSE);
      draw();
      glColorMask(GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);
    }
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
      draw_solid(skirt, vp, Eigen::Matrix4d::Identity(), Eigen::Vector3f(0.50F, 0.46F, 0.41F));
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
      draw_solid(vehicle_parts[i], vp, m, vehicle_model.parts[i].color);
    }
  }

  void begin_overlays() const {
    glEnable(GL_BLEND);
    // Alpha: cleared by coverage, so that the edge smoothing leaves the overlays alone.
    glBlendFuncSeparate(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA, GL_ZERO, GL_ONE_MINUS_SRC_ALPHA);
    glDepthMask(GL_FALSE);
  }

  std::size_t plan_index_at(double t_s) const {
    const PlanRecord& plan = run.plan_at(t_s);
    return static_cast<std::size_t>(&plan - run.plans.data());
  }

  void read_image(raster::Image& image) const {
    if (params.fxaa) {
      detail::smooth_edges(gl->read_rgba(), params.width_px, params.height_px, image);
    } else {
      gl->read_rgb(image);
    }
  }

  void paste_legend(raster::Image& image) const {
    if (!params.overlay || legend.width == 0) {
      return;
    }
    const int scale = static_cast<int>(ui_scale + 0.5);
    const int x0 = image.width - legend.width - 8 * scale;
    const int y0 = 8 * scale;
    blend_rect(image, x0 - 2, y0 - 2, x0 + legend.width + 2, y0 + legend.height + 2, {40, 40, 40}, 0.5);
    for (int y = 0; y < legend.height && y0 + y < image.height; ++y) {
      for (int x = 0; x < legend.width && x0 + x < image.width; ++x) {
        const std::uint8_t* s = legend.at(x, y);
        std::uint8_t* d = image.at(x0 + x, y0 + y);
        for (int c = 0; c < 3; ++c) {
          d[c] = static_cast<std::uint8_t>((s[c] * 9 + d[c]) / 10);
        }
      }
    }
  }

  void paste_text(raster::Image& image, const std::string& text) const {
    if (!params.overlay) {
      return;
    }
    const int scale = static_cast<int>(ui_scale + 0.5) * (params.height_px >= 480 ? 2 : 1);
    const int pad = 6 * scale;
    const int x0 = 8 * static_cast<int>(ui_scale + 0.5);
    const int y0 = x0;
    blend_rect(image, x0, y0, x0 + Font::text_width_px(text, scale) + 2 * pad,
               y0 + Font::text_height_px(text, scale) + 2 * pad, {15, 18, 24}, 0.72);
    draw_text(image, x0 + pad, y0 + pad, text, {255, 255, 255}, scale);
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
    const TrajectorySample& s = run.trajectory[step];
    for (const ObstacleSample& o : run.obstacles[step]) {
      draw_obstacle(o, vp);
    }
    draw_vehicle(step, vp);

    begin_overlays();
    const double bias = persp ? 2e-5 : 1e-3;
    const std::size_t plan = plan_index_at(s.t_s);
    const double line_r = 2.2 * ui_scale;
    draw_lines(plan_paths[plan], 0, plan_paths[plan].count, vp, line_r, true, bias);
    draw_lines(trajectory, 0, static_cast<GLsizei>(trajectory_end[step]), vp, line_r * 1.1, true, bias * 1.5);

    // motion trails of the moving obstacles
    std::vector<float> lines;
    const std::size_t trail_steps = static_cast<std::size_t>(std::round(params.trail_s / std::max(run.dt_s, 1e-3)));
    for (const ObstacleSample& o : run.obstacles[step]) {
      std::vector<Vec3> points;
      std::vector<float> alphas;
      const std::size_t first = step >= trail_steps ? step - trail_steps : 0;
      for (std::size_t k = first; k <= step; ++k) {
        for (const ObstacleSample& q : run.obstacles[k]) {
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
    draw_lines(dynamic_lines, 0, dynamic_lines.count, vp, 1.8 * ui_scale, false, bias);

    draw_markers(plan_markers[plan], vp, bias * 2);
    std::vector<float> markers;
    const PlanRecord& active = run.plans[plan];
    push_marker(markers, scene_point(run.start_m.x(), run.start_m.y(), lift_m), kStartColor,
                static_cast<float>(6.0 * ui_scale), 0.0F);
    push_marker(markers, scene_point(run.goal_m.x(), run.goal_m.y(), lift_m), kGoalColor,
                static_cast<float>(7.0 * ui_scale), 2.0F);
    if (s.subgoal >= 0 && static_cast<std::size_t>(s.subgoal) < active.waypoints.size()) {
      const Eigen::Vector2d& g = active.waypoints[static_cast<std::size_t>(s.subgoal)];
      push_marker(markers, scene_point(g.x(), g.y(), lift_m), kSubgoalColor, static_cast<float>(11.0 * ui_scale), 1.0F);
    }
    upload(dynamic_markers, markers, {3, 4, 2}, true);
    draw_markers(dynamic_markers, vp, bias * 3);

    raster::Image image;
    read_image(image);
    paste_legend(image);
    if (cam.mode == CameraMode::kTop) {
      paste_scale_bar(image);
    }
    std::string text =
        "t    " + format("%.1f s", s.t_s) + "\nv    " + format("%.2f m/s", s.speed_mps) + "\nmode " + s.mode;
    if (!active.waypoints.empty()) {
      text += "\nwp   " + std::to_string(std::min<int>(s.subgoal + 1, static_cast<int>(active.waypoints.size()))) +
              "/" + std::to_string(active.waypoints.size());
    }
    paste_text(image, text);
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
    for (const ObstacleSample& o : run.obstacles[last]) {
      draw_obstacle(o, vp);
    }
    draw_vehicle(last, vp);
    begin_overlays();
    const double bias = persp ? 2e-5 : 1e-3;
    // earlier plans faded, the last plan in full
    for (std::size_t p = 0; p + 1 < plan_paths.size(); ++p) {
      draw_lines(plan_paths[p], 0, plan_paths[p].count, vp, 1.4 * ui_scale, false, bias, &kOldPathColor);
    }
    const std::size_t final_plan = plan_paths.size() - 1;
    draw_lines(plan_paths[final_plan], 0, plan_paths[final_plan].count, vp, 2.2 * ui_scale, true, bias);
    draw_lines(trajectory, 0, static_cast<GLsizei>(trajectory_end[last]), vp, 2.4 * ui_scale, true, bias * 1.5);
    // the full tracks of the moving obstacles
    std::vector<float> lines;
    std::map<int, Vec3> previous;
    for (std::size_t k = 0; k <= last; ++k) {
      for (const ObstacleSample& o : run.obstacles[k]) {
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
    draw_lines(dynamic_lines, 0, dynamic_lines.count, vp, 1.2 * ui_scale, false, bias);
    draw_markers(plan_markers[final_plan], vp, bias * 2);
    std::vector<float> markers;
    push_marker(markers, scene_point(run.start_m.x(), run.start_m.y(), lift_m), kStartColor,
                static_cast<float>(6.0 * ui_scale), 0.0F);
    push_marker(markers, scene_point(run.goal_m.x(), run.goal_m.y(), lift_m), kGoalColor,
                static_cast<float>(7.0 * ui_scale), 2.0F);
    for (const RunEvent& e : run.events) {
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
                                       [](const TrajectorySample& s, double t) { return s.t_s < t; });
      const TrajectorySample& s = it == run.trajectory.end() ? run.trajectory.back() : *it;
      push_marker(markers, scene_point(s.x_m, s.y_m, lift_m), color, static_cast<float>(6.0 * ui_scale), style);
    }
    upload(dynamic_markers, markers, {3, 4, 2}, true);
    draw_markers(dynamic_markers, vp, bias * 3);

    raster::Image image;
    read_image(image);
    paste_legend(image);
    if (cam.mode == CameraMode::kTop) {
      paste_scale_bar(image);
    }
    const TrajectorySample& end = run.trajectory[last];
    std::string text = "run  " + run.status + "\ntime " + format("%.1f s", end.t_s) + "\npath " +
                       format("%.1f m", run.path_length_m) + "\nreplans " + std::to_string(run.replan_count);
    paste_text(image, text);
    return image;
  }
};

ReplayRenderer::ReplayRenderer(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
ReplayRenderer::~ReplayRenderer() = default;

Expected<std::unique_ptr<ReplayRenderer>> ReplayRenderer::create(const RunData& run, const RenderParams& params) {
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
