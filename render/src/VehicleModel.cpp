#include "VehicleModel.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>

namespace ridgeline::render::detail {
namespace {

void normalise(VehicleModel& model) {
  Eigen::Vector3f lo = Eigen::Vector3f::Constant(std::numeric_limits<float>::max());
  Eigen::Vector3f hi = -lo;
  for (const ModelPart& part : model.parts) {
    for (std::size_t i = 0; i + 5 < part.vertices.size(); i += 6) {
      const Eigen::Vector3f p(part.vertices[i], part.vertices[i + 1], part.vertices[i + 2]);
      lo = lo.cwiseMin(p);
      hi = hi.cwiseMax(p);
    }
  }
  const Eigen::Vector3f extent = (hi - lo).cwiseMax(Eigen::Vector3f::Constant(1e-6F));
  const float z_unit = 0.5F * (extent.x() + extent.y());
  const Eigen::Vector3f centre(0.5F * (lo.x() + hi.x()), 0.5F * (lo.y() + hi.y()), lo.z());
  const Eigen::Vector3f scale(1.0F / extent.x(), 1.0F / extent.y(), 1.0F / z_unit);
  for (ModelPart& part : model.parts) {
    for (std::size_t i = 0; i + 5 < part.vertices.size(); i += 6) {
      for (int k = 0; k < 3; ++k) {
        part.vertices[i + k] = (part.vertices[i + k] - centre[k]) * scale[k];
        // normals transform with the inverse scale
        part.vertices[i + 3 + k] /= scale[k];
      }
      Eigen::Map<Eigen::Vector3f> n(&part.vertices[i + 3]);
      const float length = n.norm();
      if (length > 0.0F) {
        n /= length;
      }
    }
  }
  model.height = extent.z() / z_unit;
}

void add_box(ModelPart& part, Eigen::Vector3f lo, Eigen::Vector3f hi) {
  const float faces[6][4][3] = {
      {{1, 0, 0}, {1, 1, 0}, {1, 1, 1}, {1, 0, 1}}, {{0, 1, 0}, {0, 0, 0}, {0, 0, 1}, {0, 1, 1}},
      {{1, 1, 0}, {0, 1, 0}, {0, 1, 1}, {1, 1, 1}}, {{0, 0, 0}, {1, 0, 0}, {1, 0, 1}, {0, 0, 1}},
      {{0, 0, 1}, {1, 0, 1}, {1, 1, 1}, {0, 1, 1}}, {{0, 1, 0}, {1, 1, 0}, {1, 0, 0}, {0, 0, 0}}};
  const float normals[6][3] = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
  for (int f = 0; f < 6; ++f) {
    for (int corner : {0, 1, 2, 0, 2, 3}) {
      for (int k = 0; k < 3; ++k) {
        part.vertices.push_back(faces[f][corner][k] > 0.5F ? hi[k] : lo[k]);
      }
      for (int k = 0; k < 3; ++k) {
        part.vertices.push_back(normals[f][k]);
      }
    }
  }
}

// Smooth per-vertex normals: the mean of the normals of the triangles at each vertex, weighted by
// the triangle's angle there (so that a quad counts the same whichever way it was split).
// read_mesh joins only vertices that are identical in the file (normals included), so the edges
// that a model's own normals keep sharp stay sharp.
std::vector<Eigen::Vector3f> vertex_normals(const TriangleMesh& mesh) {
  std::vector<Eigen::Vector3f> normals(mesh.vertices.size(), Eigen::Vector3f::Zero());
  for (const auto& t : mesh.triangles) {
    const Eigen::Vector3f face =
        (mesh.vertices[t[1]] - mesh.vertices[t[0]]).cross(mesh.vertices[t[2]] - mesh.vertices[t[0]]);
    if (!(face.norm() > 0.0F)) {
      continue;  // a degenerate triangle has no normal to give
    }
    for (int k = 0; k < 3; ++k) {
      const Eigen::Vector3f a = mesh.vertices[t[(k + 1) % 3]] - mesh.vertices[t[k]];
      const Eigen::Vector3f b = mesh.vertices[t[(k + 2) % 3]] - mesh.vertices[t[k]];
      normals[t[k]] += std::atan2(a.cross(b).norm(), a.dot(b)) * face.normalized();
    }
  }
  for (Eigen::Vector3f& n : normals) {
    const float length = n.norm();
    n = length > 0.0F ? Eigen::Vector3f(n / length) : Eigen::Vector3f::UnitZ();
  }
  return normals;
}

}  // namespace

Expected<VehicleModel> vehicle_model_from_mesh(const TriangleMesh& mesh) {
  if (mesh.triangles.empty()) {
    return Error{ErrorCode::kInvalidArgument, "the vehicle model has no triangles"};
  }
  for (const auto& t : mesh.triangles) {
    if (t[0] >= mesh.vertices.size() || t[1] >= mesh.vertices.size() || t[2] >= mesh.vertices.size()) {
      return Error{ErrorCode::kInvalidArgument, "the vehicle model has a vertex index out of range"};
    }
  }
  for (const auto& part : mesh.parts) {
    if (part.first_triangle > mesh.triangles.size() ||
        part.triangle_count > mesh.triangles.size() - part.first_triangle) {
      return Error{ErrorCode::kInvalidArgument, "the vehicle model has a part beyond its triangles"};
    }
  }
  std::vector<TriangleMesh::Part> pieces = mesh.parts;
  if (pieces.empty()) {
    pieces.push_back({0, mesh.triangles.size(), Eigen::Vector3f(0.8F, 0.8F, 0.8F)});
  }
  const std::vector<Eigen::Vector3f> normals = vertex_normals(mesh);
  VehicleModel model;
  for (const TriangleMesh::Part& piece : pieces) {
    ModelPart part;
    part.color = piece.color;
    for (std::size_t t = piece.first_triangle; t < piece.first_triangle + piece.triangle_count; ++t) {
      for (std::uint32_t v : mesh.triangles[t]) {
        const Eigen::Vector3f p = mesh.position(v).cast<float>();
        part.vertices.insert(part.vertices.end(),
                             {p.x(), p.y(), p.z(), normals[v].x(), normals[v].y(), normals[v].z()});
      }
    }
    if (!part.vertices.empty()) {
      model.parts.push_back(std::move(part));
    }
  }
  normalise(model);
  return model;
}

VehicleModel box_vehicle_model() {
  VehicleModel model;
  ModelPart body;
  body.color = Eigen::Vector3f(0.92F, 0.92F, 0.9F);
  add_box(body, {-0.5F, -0.5F, 0.1F}, {0.5F, 0.5F, 0.45F});
  ModelPart nose;
  nose.color = Eigen::Vector3f(0.15F, 0.15F, 0.15F);
  add_box(nose, {0.3F, -0.2F, 0.45F}, {0.5F, 0.2F, 0.5F});
  model.parts = {body, nose};
  normalise(model);
  return model;
}

}  // namespace ridgeline::render::detail
