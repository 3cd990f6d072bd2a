// The work of the import child (ChildProcess.hpp): assimp's mesh import and PCL's PLY reader,
// each turning a file into a reply. Compiled into ridgeline_terrain (a forked child runs it) and
// into the import helper ridgeline-import (a threaded caller's child runs it there), which links
// only assimp and PCL's I/O, so that it starts in tens of milliseconds.
#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <pcl/PCLPointCloud2.h>
#include <pcl/console/print.h>
#include <pcl/io/ply_io.h>

#include <array>
#include <assimp/Importer.hpp>
#include <cstdint>
#include <cstdlib>
#include <exception>
#include <string>
#include <vector>

#include "ChildProcess.hpp"
#include "IoUtil.hpp"

namespace ridgeline::terrain::detail {
namespace {

// True when the imported scene's vertical axis is y (see read_mesh's contract).
bool scene_is_y_up(const aiScene& scene, const std::string& path) {
  const std::string ext = lower_extension(path);
  if (ext == "gltf" || ext == "glb" || ext == "dae") {
    return true;
  }
  int up_axis = 2;
  if (scene.mMetaData != nullptr && scene.mMetaData->Get("UpAxis", up_axis)) {
    return up_axis == 1;
  }
  return false;
}

// The diffuse colour of a mesh's material (glTF's PBR base colour when it has one).
std::array<float, 3> material_color(const aiScene& scene, const aiMesh& mesh) {
  aiColor4D color(0.8F, 0.8F, 0.8F, 1.0F);
  if (mesh.mMaterialIndex < scene.mNumMaterials) {
    const aiMaterial* material = scene.mMaterials[mesh.mMaterialIndex];
    aiGetMaterialColor(material, AI_MATKEY_COLOR_DIFFUSE, &color);
    aiColor4D base;
    if (aiGetMaterialColor(material, AI_MATKEY_BASE_COLOR, &base) == AI_SUCCESS) {
      color = base;
    }
  }
  return {color.r, color.g, color.b};
}

}  // namespace

// read_mesh's import: assimp reads, checks and post-processes the file. The reply, in the host's
// byte order: u8 1 (an Error follows: u32 code, then the message and the limit as u32 length +
// bytes) or u8 0 (a mesh follows: u8 y-up, u32 mesh count, then per mesh u32 vertex count, that
// many float x y z, u32 triangle count, that many u32 i j k, float r g b of its material).
void import_mesh_work(const std::string& path, std::size_t max_points, std::vector<char>& out) {
  ReplyWriter w(out);
  Assimp::Importer importer;
  // Points and lines are dropped; node transforms are applied so that every mesh is in one frame.
  importer.SetPropertyInteger(AI_CONFIG_PP_SBP_REMOVE, aiPrimitiveType_POINT | aiPrimitiveType_LINE);
  // Import and validate first, post-process after: Debian's assimp keeps its internal asserts,
  // and its triangulation aborts the process on faces without indices (found by fuzz_mesh and
  // fuzz_ply), so such faces are refused here before any post-processing step sees them.
  const aiScene* imported = importer.ReadFile(path, aiProcess_ValidateDataStructure);
  if (imported == nullptr) {
    w.put_error(parse_error(path, std::string("assimp could not import the mesh: ") + importer.GetErrorString()));
    return;
  }
  for (unsigned m = 0; m < imported->mNumMeshes; ++m) {
    const aiMesh* am = imported->mMeshes[m];
    for (unsigned t = 0; t < am->mNumFaces; ++t) {
      const aiFace& face = am->mFaces[t];
      if (face.mNumIndices == 0 || face.mIndices == nullptr) {
        w.put_error(parse_error(path, "face " + std::to_string(t) + " of mesh " + std::to_string(m) +
                                          " has no vertex indices (expected at least 3)"));
        return;
      }
      for (unsigned k = 0; k < face.mNumIndices; ++k) {
        if (face.mIndices[k] >= am->mNumVertices) {
          w.put_error(parse_error(path, "face " + std::to_string(t) + " of mesh " + std::to_string(m) +
                                            " uses vertex " + std::to_string(face.mIndices[k]) + ", expected below " +
                                            std::to_string(am->mNumVertices)));
          return;
        }
      }
    }
  }
  const aiScene* scene = importer.ApplyPostProcessing(aiProcess_Triangulate | aiProcess_JoinIdenticalVertices |
                                                      aiProcess_PreTransformVertices | aiProcess_SortByPType);
  if (scene == nullptr) {
    w.put_error(parse_error(path, std::string("assimp could not process the mesh: ") + importer.GetErrorString()));
    return;
  }
  std::size_t vertex_total = 0;
  for (unsigned m = 0; m < scene->mNumMeshes; ++m) {
    vertex_total += scene->mMeshes[m]->mNumVertices;
  }
  if (vertex_total > max_points) {
    w.put_error(Error{
        ErrorCode::kLimitExceeded,
        path + ": " + std::to_string(vertex_total) + " vertices exceed the limit of " + std::to_string(max_points),
        "max_points"});
    return;
  }
  w.put(std::uint8_t{0});
  w.put(static_cast<std::uint8_t>(scene_is_y_up(*scene, path) ? 1 : 0));
  std::uint32_t triangle_meshes = 0;
  for (unsigned m = 0; m < scene->mNumMeshes; ++m) {
    triangle_meshes += (scene->mMeshes[m]->mPrimitiveTypes & aiPrimitiveType_TRIANGLE) != 0 ? 1 : 0;
  }
  w.put(triangle_meshes);
  for (unsigned m = 0; m < scene->mNumMeshes; ++m) {
    const aiMesh* am = scene->mMeshes[m];
    if ((am->mPrimitiveTypes & aiPrimitiveType_TRIANGLE) == 0) {
      continue;
    }
    w.put(static_cast<std::uint32_t>(am->mNumVertices));
    for (unsigned v = 0; v < am->mNumVertices; ++v) {
      const aiVector3D& p = am->mVertices[v];
      w.put(static_cast<float>(p.x));
      w.put(static_cast<float>(p.y));
      w.put(static_cast<float>(p.z));
    }
    std::uint32_t triangles = 0;
    for (unsigned t = 0; t < am->mNumFaces; ++t) {
      triangles += am->mFaces[t].mNumIndices == 3 ? 1 : 0;
    }
    w.put(triangles);
    for (unsigned t = 0; t < am->mNumFaces; ++t) {
      const aiFace& face = am->mFaces[t];
      if (face.mNumIndices == 3) {
        w.put(static_cast<std::uint32_t>(face.mIndices[0]));
        w.put(static_cast<std::uint32_t>(face.mIndices[1]));
        w.put(static_cast<std::uint32_t>(face.mIndices[2]));
      }
    }
    for (float c : material_color(*scene, *am)) {
      w.put(c);
    }
  }
}

// read_ply_cloud's PCL path: PCL reads the file; the blob goes to `out` in the form that
// read_ply_with_pcl (PclIo.cpp) describes.
void read_ply_work(const std::string& path, std::vector<char>& out) {
  pcl::console::setVerbosityLevel(pcl::console::L_ALWAYS);  // its warnings would reach the user's terminal
  ReplyWriter w(out);
  pcl::PCLPointCloud2 read;
  pcl::PLYReader reader;
  Eigen::Vector4f origin;
  Eigen::Quaternionf orientation;
  int version = 0;
  int result = -1;
  try {
    result = reader.read(path, read, origin, orientation, version, 0);
  } catch (const std::exception& e) {
    w.put_error(parse_error(path, std::string("PCL could not read the PLY: ") + e.what()));
    return;
  }
  if (result < 0) {
    w.put_error(parse_error(path, "PCL could not read the PLY (malformed header or truncated data)"));
    return;
  }
  w.put(std::uint8_t{0});
  w.put(read.width);
  w.put(read.height);
  w.put(read.point_step);
  w.put(static_cast<std::uint32_t>(read.fields.size()));
  for (const auto& f : read.fields) {
    w.put_string(f.name);
    w.put(f.offset);
    w.put(f.datatype);
    w.put(f.count);
  }
  w.put_bytes(read.data.data(), read.data.size());
}

bool run_helper_work(const std::vector<std::string>& args, std::vector<char>& out) {
  if (args.size() == 3 && args[0] == "mesh") {
    char* end = nullptr;
    const unsigned long long max_points = std::strtoull(args[2].c_str(), &end, 10);
    if (args[2].empty() || *end != '\0') {
      return false;
    }
    import_mesh_work(args[1], static_cast<std::size_t>(max_points), out);
    return true;
  }
  if (args.size() == 2 && args[0] == "ply") {
    read_ply_work(args[1], out);
    return true;
  }
  return false;
}

}  // namespace ridgeline::terrain::detail
