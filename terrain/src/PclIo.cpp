// PLY clouds through PCL (the layouts ridgeline does not read itself) and PCD/PLY writing: with
// ImportWork.cpp, the only files of ridgeline::terrain that include PCL headers.
#include <pcl/PCLPointCloud2.h>
#include <pcl/console/print.h>
#include <pcl/io/pcd_io.h>
#include <pcl/io/ply_io.h>

#include <fcntl.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "ChildProcess.hpp"
#include "IoUtil.hpp"
#include "PlyBody.hpp"
#include "ridgeline/grid/AtomicFile.hpp"
#include "ridgeline/terrain/TerrainIo.hpp"

namespace ridgeline::terrain {
namespace {

void silence_pcl() { pcl::console::setVerbosityLevel(pcl::console::L_ALWAYS); }

// The x, y, z fields of a PCL blob as a PointCloud; NaN/inf are errors unless skipped.
Expected<PointCloud> from_blob(const std::string& path, const pcl::PCLPointCloud2& blob, const LoadOptions& options) {
  const pcl::PCLPointField* fields[3] = {nullptr, nullptr, nullptr};
  for (const auto& field : blob.fields) {
    for (int i = 0; i < 3; ++i) {
      if (field.name == std::string(1, "xyz"[i])) {
        fields[i] = &field;
      }
    }
  }
  for (int i = 0; i < 3; ++i) {
    if (fields[i] == nullptr) {
      return detail::parse_error(path, std::string("no '") + "xyz"[i] + "' field");
    }
    const auto type = fields[i]->datatype;
    if (type != pcl::PCLPointField::FLOAT32 && type != pcl::PCLPointField::FLOAT64) {
      return detail::parse_error(path, std::string("field '") + "xyz"[i] + "' is not float or double");
    }
    const std::size_t size = type == pcl::PCLPointField::FLOAT32 ? 4 : 8;
    if (fields[i]->offset + size > blob.point_step) {
      return detail::parse_error(path, std::string("field '") + "xyz"[i] + "' lies outside the point record");
    }
  }
  const std::size_t n = static_cast<std::size_t>(blob.width) * blob.height;
  if (n == 0) {
    return detail::parse_error(path, "no points");
  }
  if (n > options.max_points) {
    return Error{ErrorCode::kLimitExceeded,
                 path + ": " + std::to_string(n) + " points exceed the limit of " + std::to_string(options.max_points),
                 "max_points"};
  }
  if (blob.data.size() < n * blob.point_step) {
    return detail::parse_error(path, "truncated: " + std::to_string(blob.data.size()) + " bytes of data for " +
                                         std::to_string(n) + " points of " + std::to_string(blob.point_step) +
                                         " bytes");
  }
  const bool organised = blob.height > 1;
  PointCloud cloud;
  cloud.points.reserve(n);
  for (std::size_t k = 0; k < n; ++k) {
    const std::uint8_t* rec = blob.data.data() + k * blob.point_step;
    double v[3];
    for (int i = 0; i < 3; ++i) {
      if (fields[i]->datatype == pcl::PCLPointField::FLOAT32) {
        float f;
        std::memcpy(&f, rec + fields[i]->offset, 4);
        v[i] = f;
      } else {
        std::memcpy(&v[i], rec + fields[i]->offset, 8);
      }
    }
    if (Status st = detail::add_point(cloud, v, k, options.skip_invalid_points, organised, path); !st) {
      return st.error();
    }
  }
  if (cloud.points.empty()) {
    return detail::parse_error(path, "no valid points");
  }
  return cloud;
}

pcl::PCLPointCloud2 to_blob(const PointCloud& cloud) {
  pcl::PCLPointCloud2 blob;
  blob.height = 1;
  blob.width = static_cast<std::uint32_t>(cloud.size());
  blob.is_dense = true;
  blob.point_step = 12;
  blob.row_step = blob.point_step * blob.width;
  for (int i = 0; i < 3; ++i) {
    pcl::PCLPointField f;
    f.name = std::string(1, "xyz"[i]);
    f.offset = static_cast<std::uint32_t>(4 * i);
    f.datatype = pcl::PCLPointField::FLOAT32;
    f.count = 1;
    blob.fields.push_back(f);
  }
  blob.data.resize(cloud.size() * 12);
  for (std::size_t k = 0; k < cloud.size(); ++k) {
    const Eigen::Vector3f p = cloud.position(k).cast<float>();
    std::memcpy(blob.data.data() + 12 * k, p.data(), 12);
  }
  return blob;
}

}  // namespace

namespace {

// PCL's PLY reader runs in a child process, as assimp does (see read_mesh): the blob it reads
// comes back as u8 0, width, height, point_step, the fields (u32 count; name, offset, datatype,
// count each) and the data, or as u8 1 and an Error; from_blob then checks it here.
Expected<PointCloud> read_ply_with_pcl(const std::string& path, const LoadOptions& options) {
  detail::ChildLimits limits;
  limits.timeout_s = options.import_timeout_s;
  auto reply =
      detail::run_in_child(path, "PCL's PLY reader", limits, options.progress, "read",
                           [&path](std::vector<char>& out) { detail::read_ply_work(path, out); }, {"ply", path});
  if (!reply) {
    return reply.error();
  }
  const Error malformed = detail::parse_error(path, "PCL's PLY reader process sent a malformed reply");
  detail::ReplyReader r(*reply);
  std::uint8_t tag = 0;
  if (!r.get(tag) || tag > 1) {
    return malformed;
  }
  if (tag == 1) {
    Error e;
    return r.get_error(e) ? e : malformed;
  }
  pcl::PCLPointCloud2 blob;
  std::uint32_t field_count = 0;
  if (!r.get(blob.width) || !r.get(blob.height) || !r.get(blob.point_step) || !r.get(field_count) ||
      !r.has(field_count, 4 + sizeof(pcl::PCLPointField::offset) + sizeof(pcl::PCLPointField::datatype) +
                              sizeof(pcl::PCLPointField::count))) {
    return malformed;
  }
  blob.fields.resize(field_count);
  for (auto& f : blob.fields) {
    if (!r.get_string(f.name) || !r.get(f.offset) || !r.get(f.datatype) || !r.get(f.count)) {
      return malformed;
    }
  }
  if (!r.get_bytes(blob.data) || !r.done()) {
    return malformed;
  }
  return from_blob(path, blob, options);
}

// The header check, then the vertices read by ridgeline when `direct` and the layout allows
// (binary, fixed-size records: see detail::ply_body_layout), else by PCL.
Expected<PointCloud> read_ply(const std::string& path, const LoadOptions& options, bool direct) {
  silence_pcl();
  if (!detail::file_exists(path)) {
    return detail::io_error(path, std::strerror(errno));
  }
  detail::PlyHeader header;
  if (Status s = detail::check_ply_header(path, options.max_points, &header); !s) {
    return s.error();
  }
  const auto layout = direct ? detail::ply_body_layout(header) : std::nullopt;
  auto cloud = layout ? detail::read_ply_body(path, *layout, options) : read_ply_with_pcl(path, options);
  if (cloud && options.progress) {
    options.progress("read", 1.0);
  }
  return cloud;
}

}  // namespace

Expected<PointCloud> read_ply_cloud(const std::string& path, const LoadOptions& options) {
  return read_ply(path, options, true);
}

Expected<PointCloud> detail::read_ply_cloud_pcl(const std::string& path, const LoadOptions& options) {
  return read_ply(path, options, false);
}

Status write_pcd(const std::string& path, const PointCloud& cloud, PcdEncoding encoding) {
  silence_pcl();
  if (cloud.empty()) {
    return Error{ErrorCode::kInvalidArgument, path + ": no points to write"};
  }
  AtomicFile file(path);
  const pcl::PCLPointCloud2 blob = to_blob(cloud);
  pcl::PCDWriter writer;
  int result = -1;
  switch (encoding) {
    case PcdEncoding::kAscii:
      result = writer.writeASCII(file.temp_path(), blob, Eigen::Vector4f::Zero(), Eigen::Quaternionf::Identity(), 8);
      break;
    case PcdEncoding::kBinary:
      result = writer.writeBinary(file.temp_path(), blob);
      break;
    case PcdEncoding::kBinaryCompressed:
      result = writer.writeBinaryCompressed(file.temp_path(), blob);
      break;
  }
  if (result != 0) {
    return detail::io_error(path, "PCL could not write the PCD");
  }
  return file.commit();
}

Status write_ply_cloud(const std::string& path, const PointCloud& cloud) {
  if (cloud.empty()) {
    return Error{ErrorCode::kInvalidArgument, path + ": no points to write"};
  }
  std::string out = "ply\nformat binary_little_endian 1.0\ncomment written by ridgeline\nelement vertex " +
                    std::to_string(cloud.size()) +
                    "\nproperty float x\nproperty float y\nproperty float z\nend_header\n";
  const std::size_t head = out.size();
  out.resize(head + 12 * cloud.size());
  for (std::size_t k = 0; k < cloud.size(); ++k) {
    const Eigen::Vector3f p = cloud.position(k).cast<float>();
    std::memcpy(&out[head + 12 * k], p.data(), 12);
  }
  return write_file_atomically(path, out);
}

}  // namespace ridgeline::terrain
