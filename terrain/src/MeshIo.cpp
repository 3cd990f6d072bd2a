// Meshes through assimp (the only file of ridgeline::terrain that includes assimp).
#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <assimp/Importer.hpp>

#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <string>

#include "IoUtil.hpp"
#include "ridgeline/terrain/AtomicFile.hpp"
#include "ridgeline/terrain/TerrainIo.hpp"

namespace ridgeline::terrain {
namespace {

std::string lowercase_extension(const std::string& path) {
  const auto dot = path.find_last_of('.');
  std::string ext = dot == std::string::npos ? std::string() : path.substr(dot + 1);
  for (char& c : ext) {
    c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  }
  return ext;
}

// True when the imported scene's vertical axis is y (see read_mesh's contract).
bool scene_is_y_up(const aiScene& scene, const std::string& path) {
  const std::string ext = lowercase_extension(path);
  if (ext == "gltf" || ext == "glb" || ext == "dae") {
    return true;
  }
  int up_axis = 2;
  if (scene.mMetaData != nullptr && scene.mMetaData->Get("UpAxis", up_axis)) {
    return up_axis == 1;
  }
  return false;
}

// assimp allocates what a binary glTF's header and chunk lengths claim before it checks them
// against the file (a 4 GiB allocation from a 600-byte file, found by fuzz_mesh), so GLB files
// (recognised by their magic, whatever their name) are checked here first (glTF 2.0, sec. 4.4).
Status check_glb(const std::string& path) {
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (f == nullptr) {
    return detail::io_error(path, std::strerror(errno));
  }
  unsigned char h[20] = {};
  const std::size_t got = std::fread(h, 1, sizeof h, f);
  std::fseek(f, 0, SEEK_END);
  const long size_l = std::ftell(f);
  std::fclose(f);
  if (got < 4 || std::memcmp(h, "glTF", 4) != 0) {
    return {};
  }
  const auto file_size = static_cast<std::uint64_t>(size_l < 0 ? 0 : size_l);
  auto u32 = [&h](int at) {
    return static_cast<std::uint32_t>(h[at]) | (static_cast<std::uint32_t>(h[at + 1]) << 8) |
           (static_cast<std::uint32_t>(h[at + 2]) << 16) | (static_cast<std::uint32_t>(h[at + 3]) << 24);
  };
  if (got < 20) {
    return detail::parse_error(path, "byte " + std::to_string(got) + ": truncated GLB header (expected 20 bytes)");
  }
  if (u32(4) != 2) {
    return Error{ErrorCode::kUnsupported, path + ": byte 4: GLB version " + std::to_string(u32(4)) +
                                              " (expected 2)"};
  }
  if (u32(8) != file_size) {
    return detail::parse_error(path, "byte 8: the GLB header says " + std::to_string(u32(8)) +
                                         " bytes, the file has " + std::to_string(file_size));
  }
  if (std::memcmp(h + 16, "JSON", 4) != 0) {
    return detail::parse_error(path, "byte 16: expected the JSON chunk first");
  }
  if (20 + static_cast<std::uint64_t>(u32(12)) > file_size || u32(12) % 4 != 0) {
    return detail::parse_error(path, "byte 12: JSON chunk of " + std::to_string(u32(12)) +
                                         " bytes (expected a multiple of 4 that fits the file)");
  }
  return {};
}

}  // namespace

Expected<TriangleMesh> read_mesh(const std::string& path, const LoadOptions& options) {
  {
    std::FILE* f = std::fopen(path.c_str(), "rb");
    if (f == nullptr) {
      return detail::io_error(path, std::strerror(errno));
    }
    std::fclose(f);
  }
  if (Status s = check_glb(path); !s) {
    return s.error();
  }
  if (detail::lower_extension(path) == "ply") {
    if (Status s = detail::check_ply_header(path, options.max_points); !s) {
      return s.error();
    }
  }
  Assimp::Importer importer;
  // Points and lines are dropped; node transforms are applied so that every mesh is in one frame.
  importer.SetPropertyInteger(AI_CONFIG_PP_SBP_REMOVE, aiPrimitiveType_POINT | aiPrimitiveType_LINE);
  // Import and validate first, post-process after: Debian's assimp keeps its internal asserts,
  // and its triangulation aborts the process on faces without indices (found by fuzz_mesh and
  // fuzz_ply), so such faces are refused here before any post-processing step sees them.
  const aiScene* imported = importer.ReadFile(path, aiProcess_ValidateDataStructure);
  if (imported == nullptr) {
    return detail::parse_error(path, std::string("assimp could not import the mesh: ") + importer.GetErrorString());
  }
  for (unsigned m = 0; m < imported->mNumMeshes; ++m) {
    const aiMesh* am = imported->mMeshes[m];
    for (unsigned t = 0; t < am->mNumFaces; ++t) {
      const aiFace& face = am->mFaces[t];
      if (face.mNumIndices == 0 || face.mIndices == nullptr) {
        return detail::parse_error(path, "face " + std::to_string(t) + " of mesh " + std::to_string(m) +
                                             " has no vertex indices (expected at least 3)");
      }
      for (unsigned k = 0; k < face.mNumIndices; ++k) {
        if (face.mIndices[k] >= am->mNumVertices) {
          return detail::parse_error(path, "face " + std::to_string(t) + " of mesh " + std::to_string(m) +
                                               " uses vertex " + std::to_string(face.mIndices[k]) + ", expected below " +
                                               std::to_string(am->mNumVertices));
        }
      }
    }
  }
  const aiScene* scene = importer.ApplyPostProcessing(aiProcess_Triangulate | aiProcess_JoinIdenticalVertices |
                                                      aiProcess_PreTransformVertices | aiProcess_SortByPType);
  if (scene == nullptr) {
    return detail::parse_error(path, std::string("assimp could not process the mesh: ") + importer.GetErrorString());
  }
  std::size_t vertex_total = 0;
  for (unsigned m = 0; m < scene->mNumMeshes; ++m) {
    vertex_total += scene->mMeshes[m]->mNumVertices;
  }
  if (vertex_total > options.max_points) {
    return Error{ErrorCode::kLimitExceeded, path + ": " + std::to_string(vertex_total) +
                                                " vertices exceed the limit of " + std::to_string(options.max_points),
                 "max_points"};
  }
  const bool y_up = scene_is_y_up(*scene, path);
  TriangleMesh mesh;
  bool offset_set = false;
  for (unsigned m = 0; m < scene->mNumMeshes; ++m) {
    const aiMesh* am = scene->mMeshes[m];
    if ((am->mPrimitiveTypes & aiPrimitiveType_TRIANGLE) == 0) {
      continue;
    }
    const auto base = static_cast<std::uint32_t>(mesh.vertices.size());
    for (unsigned v = 0; v < am->mNumVertices; ++v) {
      const aiVector3D& raw = am->mVertices[v];
      const aiVector3D p = y_up ? aiVector3D(raw.x, -raw.z, raw.y) : raw;
      if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) {
        return detail::parse_error(path, "vertex " + std::to_string(v) + " of mesh " + std::to_string(m) +
                                             " has a coordinate that is not finite (NaN or inf)");
      }
      if (!offset_set) {
        mesh.offset_m = float_origin_for(Eigen::Vector3d(p.x, p.y, p.z));
        offset_set = true;
      }
      mesh.vertices.emplace_back(static_cast<float>(p.x - mesh.offset_m.x()),
                                 static_cast<float>(p.y - mesh.offset_m.y()),
                                 static_cast<float>(p.z - mesh.offset_m.z()));
    }
    for (unsigned t = 0; t < am->mNumFaces; ++t) {
      const aiFace& face = am->mFaces[t];
      if (face.mNumIndices != 3) {
        continue;
      }
      mesh.triangles.push_back({base + face.mIndices[0], base + face.mIndices[1], base + face.mIndices[2]});
    }
  }
  if (mesh.triangles.empty()) {
    return detail::parse_error(path, "the mesh has no triangles");
  }
  if (options.progress) {
    options.progress("read", 1.0);
  }
  return mesh;
}

Status write_obj(const std::string& path, const TriangleMesh& mesh) {
  AtomicFile file(path);
  std::FILE* f = std::fopen(file.temp_path().c_str(), "w");
  if (f == nullptr) {
    return detail::io_error(path, std::string("cannot open for writing: ") + std::strerror(errno));
  }
  std::fprintf(f, "# written by ridgeline: %zu vertices, %zu triangles, z up\n", mesh.vertices.size(),
               mesh.triangles.size());
  for (std::size_t i = 0; i < mesh.vertices.size(); ++i) {
    const Eigen::Vector3d p = mesh.position(i);
    std::fprintf(f, "v %.4f %.4f %.4f\n", p.x(), p.y(), p.z());
  }
  for (const auto& t : mesh.triangles) {
    std::fprintf(f, "f %u %u %u\n", t[0] + 1, t[1] + 1, t[2] + 1);
  }
  const bool ok = std::ferror(f) == 0;
  if (std::fclose(f) != 0 || !ok) {
    return detail::io_error(path, "write failed");
  }
  return file.commit();
}

}  // namespace ridgeline::terrain
