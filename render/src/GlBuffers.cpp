#include "GlBuffers.hpp"

#include <algorithm>
#include <array>
#include <cstdint>
#include <string>
#include <utility>

#include <Eigen/LU>

#include "Shaders.hpp"

namespace ridgeline::render::detail {
namespace {

const Eigen::Vector4f kCasingColor(0.05F, 0.05F, 0.07F, 0.85F);

}  // namespace

void upload(Buffer& b, const std::vector<float>& data, std::initializer_list<int> layout, bool dynamic) {
  int stride = 0;
  for (int n : layout) {
    stride += n;
  }
  if (b.vao == 0) {
    glGenVertexArrays(1, &b.vao);
    glGenBuffers(1, &b.vbo);
    glBindVertexArray(b.vao);
    glBindBuffer(GL_ARRAY_BUFFER, b.vbo);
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
  b.count = static_cast<GLsizei>(data.size() / static_cast<std::size_t>(stride));
}

void release(Buffer& b) {
  if (b.vao != 0) {
    glDeleteVertexArrays(1, &b.vao);
    glDeleteBuffers(1, &b.vbo);
    b = Buffer{};
  }
}

void push_line_vertex(std::vector<float>& out, const Eigen::Vector3d& p, const Eigen::Vector4f& c) {
  out.insert(out.end(),
             {static_cast<float>(p.x()), static_cast<float>(p.y()), static_cast<float>(p.z()), c[0], c[1], c[2], c[3]});
}

void push_segments(std::vector<float>& out, const std::vector<Eigen::Vector3d>& points, const Eigen::Vector4f& color) {
  for (std::size_t i = 0; i + 1 < points.size(); ++i) {
    push_line_vertex(out, points[i], color);
    push_line_vertex(out, points[i + 1], color);
  }
}

void push_marker(std::vector<float>& out, const Eigen::Vector3d& p, const Eigen::Vector4f& c, float radius_px,
                 float style) {
  out.insert(out.end(), {static_cast<float>(p.x()), static_cast<float>(p.y()), static_cast<float>(p.z()), c[0], c[1],
                         c[2], c[3], radius_px, style});
}

Status GlPainter::build(int width_px, int height_px, double ui_scale) {
  width_px_ = width_px;
  height_px_ = height_px;
  ui_scale_ = ui_scale;
  using namespace shaders;
  const std::pair<GLuint*, std::array<const char*, 3>> programs[] = {
      {&terrain_, {kTerrainVertex, "", kTerrainFragment}},
      {&depth_, {kDepthVertex, "", kDepthFragment}},
      {&lit_, {kLitVertex, "", kLitFragment}},
      {&line_, {kLineVertex, kLineGeometry, kLineFragment}},
      {&marker_, {kMarkerVertex, kMarkerGeometry, kMarkerFragment}}};
  for (const auto& [target, sources] : programs) {
    Expected<GLuint> p = build_program(sources[0], sources[1], sources[2]);
    if (!p) {
      return p.error();
    }
    *target = *p;
  }
  return {};
}

void GlPainter::release() {
  for (GLuint* p : {&terrain_, &depth_, &lit_, &line_, &marker_}) {
    glDeleteProgram(*p);
    *p = 0;
  }
}

void GlPainter::set_mvp(GLuint program, const Eigen::Matrix4d& mvp) {
  const Eigen::Matrix4f m = mvp.cast<float>();
  glUniformMatrix4fv(glGetUniformLocation(program, "u_mvp"), 1, GL_FALSE, m.data());
}

void GlPainter::lines(const Buffer& b, GLint first, GLsizei count, const Eigen::Matrix4d& vp, double radius_px,
                      bool casing, double bias, const Eigen::Vector4f* color) const {
  if (count < 2) {
    return;
  }
  glUseProgram(line_);
  set_mvp(line_, vp);
  glUniform2f(glGetUniformLocation(line_, "u_viewport"), static_cast<float>(width_px_), static_cast<float>(height_px_));
  glUniform1f(glGetUniformLocation(line_, "u_depth_bias"), static_cast<float>(bias));
  glBindVertexArray(b.vao);
  if (casing) {
    glUniform1i(glGetUniformLocation(line_, "u_use_override"), 1);
    glUniform4fv(glGetUniformLocation(line_, "u_override"), 1, kCasingColor.data());
    glUniform1f(glGetUniformLocation(line_, "u_radius_px"), static_cast<float>(radius_px + 1.3 * ui_scale_));
    glDrawArrays(GL_LINES, first, count);
  }
  glUniform1i(glGetUniformLocation(line_, "u_use_override"), color != nullptr ? 1 : 0);
  if (color != nullptr) {
    glUniform4fv(glGetUniformLocation(line_, "u_override"), 1, color->data());
  }
  glUniform1f(glGetUniformLocation(line_, "u_radius_px"), static_cast<float>(radius_px));
  glDrawArrays(GL_LINES, first, count);
}

void GlPainter::markers(const Buffer& b, const Eigen::Matrix4d& vp, double bias) const {
  if (b.count == 0) {
    return;
  }
  glUseProgram(marker_);
  set_mvp(marker_, vp);
  glUniform2f(glGetUniformLocation(marker_, "u_viewport"), static_cast<float>(width_px_),
              static_cast<float>(height_px_));
  glUniform1f(glGetUniformLocation(marker_, "u_depth_bias"), static_cast<float>(bias));
  glBindVertexArray(b.vao);
  glDrawArrays(GL_POINTS, 0, b.count);
}

void GlPainter::solid(const Buffer& b, const Eigen::Matrix4d& vp, const Eigen::Matrix4d& model,
                      const Eigen::Vector3f& color) const {
  glUseProgram(lit_);
  set_mvp(lit_, vp * model);
  const Eigen::Matrix3f normal = model.block<3, 3>(0, 0).inverse().transpose().cast<float>();
  glUniformMatrix3fv(glGetUniformLocation(lit_, "u_normal_matrix"), 1, GL_FALSE, normal.data());
  const Eigen::Vector3f light = Eigen::Vector3f(-0.45F, 0.55F, 0.70F).normalized();
  glUniform3fv(glGetUniformLocation(lit_, "u_light"), 1, light.data());
  const Eigen::Vector4f c(color.x(), color.y(), color.z(), 1.0F);
  glUniform4fv(glGetUniformLocation(lit_, "u_color"), 1, c.data());
  glBindVertexArray(b.vao);
  glDrawArrays(GL_TRIANGLES, 0, b.count);
}

Status TerrainMesh::upload_mesh(const TerrainSurface& surface, const Eigen::Vector2d& offset, int width, int height) {
  const std::vector<float> vertices = surface.vertices(offset);
  const std::vector<std::uint32_t> indices = surface.indices();
  glGenVertexArrays(1, &vao_);
  glBindVertexArray(vao_);
  glGenBuffers(1, &vbo_);
  glBindBuffer(GL_ARRAY_BUFFER, vbo_);
  glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(vertices.size() * sizeof(float)), vertices.data(),
               GL_STATIC_DRAW);
  glEnableVertexAttribArray(0);
  glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, 3 * sizeof(float), nullptr);
  glGenBuffers(1, &ibo_);
  glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, ibo_);
  glBufferData(GL_ELEMENT_ARRAY_BUFFER, static_cast<GLsizeiptr>(indices.size() * sizeof(std::uint32_t)), indices.data(),
               GL_STATIC_DRAW);
  chunks_ = surface.chunks(offset);
  GLint max_texture = 0;
  glGetIntegerv(GL_MAX_TEXTURE_SIZE, &max_texture);
  if (width > max_texture || height > max_texture) {
    return Error{ErrorCode::kLimitExceeded, "the grid (" + std::to_string(width) + "x" + std::to_string(height) +
                                                " cells) exceeds this OpenGL's texture limit of " +
                                                std::to_string(max_texture)};
  }
  return {};
}

void TerrainMesh::upload_texture(const std::vector<std::uint8_t>& texels, int width, int height) {
  glGenTextures(1, &texture_);
  glBindTexture(GL_TEXTURE_2D, texture_);
  glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
  glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA8, width, height, 0, GL_RGBA, GL_UNSIGNED_BYTE, texels.data());
  glGenerateMipmap(GL_TEXTURE_2D);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR_MIPMAP_NEAREST);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
}

void TerrainMesh::release() {
  glDeleteVertexArrays(1, &vao_);
  glDeleteBuffers(1, &vbo_);
  glDeleteBuffers(1, &ibo_);
  glDeleteTextures(1, &texture_);
  vao_ = vbo_ = ibo_ = texture_ = 0;
}

// The chunks whose bounding boxes the camera may see, nearest first (depth-tested fragments behind
// drawn ground are not shaded, so near-to-far saves shading on hills).
TerrainMesh::VisibleChunks TerrainMesh::visible_chunks(const Eigen::Matrix4d& vp) const {
  std::vector<std::pair<double, const TerrainSurface::Chunk*>> order;
  for (const TerrainSurface::Chunk& c : chunks_) {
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

void TerrainMesh::draw(const GlPainter& painter, const Eigen::Matrix4d& vp, bool crisp_cells,
                       const Eigen::Vector2d& uv_origin, const Eigen::Vector2d& uv_scale, bool multisampled) const {
  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_LEQUAL);
  glDepthMask(GL_TRUE);
  glDisable(GL_BLEND);
  glDisable(GL_CULL_FACE);
  const GLuint program = painter.terrain_program();
  glUseProgram(program);
  GlPainter::set_mvp(program, vp);
  glUniform2f(glGetUniformLocation(program, "u_uv_origin"), static_cast<float>(uv_origin.x()),
              static_cast<float>(uv_origin.y()));
  glUniform2f(glGetUniformLocation(program, "u_uv_scale"), static_cast<float>(uv_scale.x()),
              static_cast<float>(uv_scale.y()));
  glActiveTexture(GL_TEXTURE0);
  glBindTexture(GL_TEXTURE_2D, texture_);
  // Top-down, cells are drawn as the crisp squares they are; in perspective, smoothly.
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, crisp_cells ? GL_NEAREST : GL_LINEAR);
  glUniform1i(glGetUniformLocation(program, "u_texture"), 0);
  glUniform1f(glGetUniformLocation(program, "u_edge_alpha"), crisp_cells ? 0.5F : 1.0F);
  glBindVertexArray(vao_);
  const VisibleChunks visible = visible_chunks(vp);
  const auto draw_chunks = [&] {
    glMultiDrawElements(GL_TRIANGLES, visible.counts.data(), GL_UNSIGNED_INT, visible.offsets.data(),
                        static_cast<GLsizei>(visible.counts.size()));
  };
  // The terrain is the bulk of the fragments and has no edges worth smoothing but its outline: its
  // colour is shaded once per pixel (a fraction of multisampled shading). Without multisampling
  // llvmpipe leaves the other samples' depth untouched, so a depth-only multisampled pass follows;
  // the solids drawn later are then hidden by hills correctly.
  glDisable(GL_MULTISAMPLE);
  draw_chunks();
  glEnable(GL_MULTISAMPLE);
  if (multisampled) {
    const GLuint depth = painter.depth_program();
    glUseProgram(depth);
    GlPainter::set_mvp(depth, vp);
    glColorMask(GL_FALSE, GL_FALSE, GL_FALSE, GL_FALSE);
    draw_chunks();
    glColorMask(GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);
  }
}

}  // namespace ridgeline::render::detail
