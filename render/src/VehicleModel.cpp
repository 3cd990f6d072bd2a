#include "VehicleModel.hpp"

#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <algorithm>
#include <assimp/Importer.hpp>
#include <cmath>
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

}  // namespace

Expected<VehicleModel> load_vehicle_model(const std::string& path) {
  Assimp::Importer importer;
  const aiScene* scene = importer.ReadFile(path, aiProcess_Triangulate | aiProcess_GenSmoothNormals |
                                                     aiProcess_PreTransformVertices | aiProcess_SortByPType);
  if (scene == nullptr || scene->mNumMeshes == 0) {
    return Error{ErrorCode::kParse, path + ": cannot load the vehicle model: " +
                                        (scene == nullptr ? std::string(importer.GetErrorString()) : "no meshes")};
  }
  VehicleModel model;
  for (unsigned m = 0; m < scene->mNumMeshes; ++m) {
    const aiMesh* mesh = scene->mMeshes[m];
    if ((mesh->mPrimitiveTypes & aiPrimitiveType_TRIANGLE) == 0 || !mesh->HasNormals()) {
      continue;
    }
    ModelPart part;
    aiColor4D diffuse(0.8F, 0.8F, 0.8F, 1.0F);
    if (mesh->mMaterialIndex < scene->mNumMaterials) {
      aiGetMaterialColor(scene->mMaterials[mesh->mMaterialIndex], AI_MATKEY_COLOR_DIFFUSE, &diffuse);
      aiColor4D base;
      if (aiGetMaterialColor(scene->mMaterials[mesh->mMaterialIndex], AI_MATKEY_BASE_COLOR, &base) == AI_SUCCESS) {
        diffuse = base;  // glTF's PBR base colour
      }
    }
    part.color = Eigen::Vector3f(diffuse.r, diffuse.g, diffuse.b);
    for (unsigned f = 0; f < mesh->mNumFaces; ++f) {
      const aiFace& face = mesh->mFaces[f];
      if (face.mNumIndices != 3) {
        continue;
      }
      for (unsigned k = 0; k < 3; ++k) {
        const aiVector3D& p = mesh->mVertices[face.mIndices[k]];
        const aiVector3D& n = mesh->mNormals[face.mIndices[k]];
        part.vertices.insert(part.vertices.end(), {p.x, p.y, p.z, n.x, n.y, n.z});
      }
    }
    if (!part.vertices.empty()) {
      model.parts.push_back(std::move(part));
    }
  }
  if (model.parts.empty()) {
    return Error{ErrorCode::kParse, path + ": the vehicle model has no triangles"};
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
