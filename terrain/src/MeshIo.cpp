// Meshes: checked here, imported by assimp in a child process (ImportWork.cpp).
#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <string>

#include "ChildProcess.hpp"
#include "IoUtil.hpp"
#include "ridgeline/grid/AtomicFile.hpp"
#include "ridgeline/terrain/TerrainIo.hpp"

namespace ridgeline::terrain {
namespace {

// The first bytes of a file and its size: the magic numbers read_mesh checks before assimp.
struct FileHead {
  unsigned char bytes[20] = {};
  std::size_t got{0};
  std::uint64_t size{0};
};

Expected<FileHead> read_head(const std::string& path) {
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (f == nullptr) {
    return detail::io_error(path, std::strerror(errno));
  }
  FileHead h;
  h.got = std::fread(h.bytes, 1, sizeof h.bytes, f);
  std::fseek(f, 0, SEEK_END);
  const long size = std::ftell(f);
  std::fclose(f);
  h.size = static_cast<std::uint64_t>(size < 0 ? 0 : size);
  return h;
}

// assimp allocates what a binary glTF's header and chunk lengths claim before it checks them
// against the file (a 4 GiB allocation from a 600-byte file, found by fuzz_mesh), so GLB files
// (recognised by their magic, whatever their name) are checked here first (glTF 2.0, sec. 4.4).
Status check_glb(const std::string& path, const FileHead& head) {
  const unsigned char* h = head.bytes;
  if (head.got < 4 || std::memcmp(h, "glTF", 4) != 0) {
    return {};
  }
  auto u32 = [h](int at) {
    return static_cast<std::uint32_t>(h[at]) | (static_cast<std::uint32_t>(h[at + 1]) << 8) |
           (static_cast<std::uint32_t>(h[at + 2]) << 16) | (static_cast<std::uint32_t>(h[at + 3]) << 24);
  };
  if (head.got < 20) {
    return detail::parse_error(path, "byte " + std::to_string(head.got) + ": truncated GLB header (expected 20 bytes)");
  }
  if (u32(4) != 2) {
    return Error{ErrorCode::kUnsupported, path + ": byte 4: GLB version " + std::to_string(u32(4)) + " (expected 2)"};
  }
  if (u32(8) != head.size) {
    return detail::parse_error(path, "byte 8: the GLB header says " + std::to_string(u32(8)) + " bytes, the file has " +
                                         std::to_string(head.size));
  }
  if (std::memcmp(h + 16, "JSON", 4) != 0) {
    return detail::parse_error(path, "byte 16: expected the JSON chunk first");
  }
  if (20 + static_cast<std::uint64_t>(u32(12)) > head.size || u32(12) % 4 != 0) {
    return detail::parse_error(path, "byte 12: JSON chunk of " + std::to_string(u32(12)) +
                                         " bytes (expected a multiple of 4 that fits the file)");
  }
  return {};
}

bool starts_with_ply_magic(const FileHead& head) {
  return head.got >= 4 && std::memcmp(head.bytes, "ply", 3) == 0 && (head.bytes[3] == '\n' || head.bytes[3] == '\r');
}

// The reply of import_mesh_work (ImportWork.cpp) is read back here.

// A point of the file's frame in the z-up frame, for the file's up axis (see read_mesh).
Eigen::Vector3d to_z_up(UpAxis up, float x, float y, float z) {
  switch (up) {
    case UpAxis::kX:
      return {y, z, x};
    case UpAxis::kY:
      return {x, -z, y};
    default:
      return {x, y, z};
  }
}

// Under --up auto: a warning when the mesh is taller than wide, naming the axis that would fit.
void warn_if_tall(const std::string& path, bool metadata_y_up, TriangleMesh& mesh) {
  const Bounds3 b = bounds_of(mesh);
  const Eigen::Vector3d e = b.max_m - b.min_m;
  if (!(e.z() > std::sqrt(e.x() * e.y()))) {
    return;
  }
  // The file's axis of least extent (never the one taken as up here) is the likeliest up axis.
  const Eigen::Vector3d file_extent = metadata_y_up ? Eigen::Vector3d(e.x(), e.z(), e.y()) : e;
  Eigen::Index smallest = 0;
  file_extent.minCoeff(&smallest);
  char buf[320];
  std::snprintf(buf, sizeof buf,
                "%s: the mesh is %.6g high but %.6g x %.6g wide with %s up (%s); if its up axis is another, "
                "say so with --up %c (terrain.up in a scene)",
                path.c_str(), e.z(), e.x(), e.y(), metadata_y_up ? "y" : "z",
                metadata_y_up ? "from the format's metadata" : "the format says nothing", "xyz"[smallest]);
  mesh.warnings.emplace_back(buf);
}

// The parent's side: every count and index of the reply is checked before it is used.
Expected<TriangleMesh> mesh_from_reply(const std::string& path, const std::vector<char>& reply,
                                       const LoadOptions& options) {
  const Error malformed = detail::parse_error(path, "the mesh import process sent a malformed reply");
  detail::ReplyReader r(reply);
  std::uint8_t tag = 0;
  if (!r.get(tag)) {
    return malformed;
  }
  if (tag == 1) {
    Error e;
    return r.get_error(e) ? e : malformed;
  }
  std::uint8_t y_up = 0;
  std::uint32_t mesh_count = 0;
  if (tag != 0 || !r.get(y_up) || !r.get(mesh_count)) {
    return malformed;
  }
  const UpAxis up = options.up_axis != UpAxis::kAuto ? options.up_axis : (y_up != 0 ? UpAxis::kY : UpAxis::kZ);
  TriangleMesh mesh;
  bool offset_set = false;
  for (std::uint32_t m = 0; m < mesh_count; ++m) {
    std::uint32_t vertex_count = 0;
    if (!r.get(vertex_count) || !r.has(vertex_count, 3 * sizeof(float))) {
      return malformed;
    }
    if (mesh.vertices.size() + vertex_count > options.max_points) {
      return Error{ErrorCode::kLimitExceeded,
                   path + ": more than " + std::to_string(options.max_points) + " vertices (the limit)", "max_points"};
    }
    const auto base = static_cast<std::uint32_t>(mesh.vertices.size());
    for (std::uint32_t v = 0; v < vertex_count; ++v) {
      float x = 0.0F;
      float y = 0.0F;
      float z = 0.0F;
      r.get(x);
      r.get(y);
      r.get(z);
      const Eigen::Vector3d p = to_z_up(up, x, y, z);
      if (!p.allFinite()) {
        return detail::parse_error(path, "vertex " + std::to_string(v) + " of mesh " + std::to_string(m) +
                                             " has a coordinate that is not finite (NaN or inf)");
      }
      if (!offset_set) {
        mesh.offset_m = float_origin_for(p);
        offset_set = true;
      }
      mesh.vertices.emplace_back((p - mesh.offset_m).cast<float>());
    }
    std::uint32_t triangle_count = 0;
    if (!r.get(triangle_count) || !r.has(triangle_count, 3 * sizeof(std::uint32_t))) {
      return malformed;
    }
    for (std::uint32_t t = 0; t < triangle_count; ++t) {
      std::array<std::uint32_t, 3> tri{};
      for (auto& index : tri) {
        r.get(index);
        if (index >= vertex_count) {
          return malformed;
        }
        index += base;
      }
      mesh.triangles.push_back(tri);
    }
    TriangleMesh::Part part;
    part.first_triangle = mesh.triangles.size() - triangle_count;
    part.triangle_count = triangle_count;
    for (int k = 0; k < 3; ++k) {
      float c = 0.0F;
      if (!r.get(c)) {
        return malformed;
      }
      // A colour out of range (or NaN) from the file is clamped, not refused: it is only a look.
      part.color[k] = std::isfinite(c) ? std::clamp(c, 0.0F, 1.0F) : 0.8F;
    }
    mesh.parts.push_back(part);
  }
  if (!r.done()) {
    return malformed;
  }
  if (mesh.triangles.empty()) {
    return detail::parse_error(path, "the mesh has no triangles");
  }
  if (options.up_axis == UpAxis::kAuto) {
    warn_if_tall(path, y_up != 0, mesh);
  }
  return mesh;
}

}  // namespace

Expected<TriangleMesh> read_mesh(const std::string& path, const LoadOptions& options) {
  const Expected<FileHead> head = read_head(path);
  if (!head) {
    return head.error();
  }
  if (Status s = check_glb(path, *head); !s) {
    return s.error();
  }
  // assimp picks its PLY reader by content when no other importer takes the name (a PLY body in a
  // .gltf file looped forever: fuzz_mesh), so the header check goes by the magic as well.
  if (detail::lower_extension(path) == "ply" || starts_with_ply_magic(*head)) {
    if (Status s = detail::check_ply_header(path, options.max_points); !s) {
      return s.error();
    }
  }
  detail::ChildLimits limits;
  limits.timeout_s = options.import_timeout_s;
  auto reply =
      detail::run_in_child(path, "assimp", limits, options.progress, "read",
                           [&](std::vector<char>& out) { detail::import_mesh_work(path, options.max_points, out); },
                           {"mesh", path, std::to_string(options.max_points)});
  if (!reply) {
    return reply.error();
  }
  auto mesh = mesh_from_reply(path, *reply, options);
  if (mesh && options.progress) {
    options.progress("read", 1.0);
  }
  if (mesh && options.on_mesh) {
    options.on_mesh(*mesh);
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
