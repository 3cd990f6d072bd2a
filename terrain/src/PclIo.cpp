// PCD and PLY clouds through PCL. The only file of ridgeline::terrain that includes PCL headers.
#include <pcl/PCLPointCloud2.h>
#include <pcl/console/print.h>
#include <pcl/io/pcd_io.h>
#include <pcl/io/ply_io.h>

#include <cmath>
#include <cstring>
#include <sstream>
#include <string>

#include "IoUtil.hpp"
#include "ridgeline/terrain/AtomicFile.hpp"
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
                 path + ": " + std::to_string(n) + " points exceed the limit of " + std::to_string(options.max_points)};
  }
  if (blob.data.size() < n * blob.point_step) {
    return detail::parse_error(path, "truncated: " + std::to_string(blob.data.size()) + " bytes of data for " +
                                         std::to_string(n) + " points of " + std::to_string(blob.point_step) +
                                         " bytes");
  }
  const bool organised = blob.height > 1;
  PointCloud cloud;
  cloud.points.reserve(n);
  bool offset_set = false;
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
    if (!std::isfinite(v[0]) || !std::isfinite(v[1]) || !std::isfinite(v[2])) {
      const bool is_nan = std::isnan(v[0]) || std::isnan(v[1]) || std::isnan(v[2]);
      if (options.skip_invalid_points || (organised && is_nan)) {
        continue;
      }
      return detail::parse_error(path,
                                 "point " + std::to_string(k) + " has a coordinate that is not finite (NaN or inf)");
    }
    if (!offset_set) {
      cloud.offset_m = float_origin_for(Eigen::Vector3d(v[0], v[1], v[2]));
      offset_set = true;
    }
    cloud.points.emplace_back(static_cast<float>(v[0] - cloud.offset_m.x()),
                              static_cast<float>(v[1] - cloud.offset_m.y()),
                              static_cast<float>(v[2] - cloud.offset_m.z()));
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

bool file_exists(const std::string& path) {
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (f == nullptr) {
    return false;
  }
  std::fclose(f);
  return true;
}

// PCL maps binary PCD data without checking that the file holds as many bytes as the header
// promises, so the header is checked here first: the fields, and the data size against the file.
Status check_pcd_header(const std::string& path) {
  // The header and the first bytes of the data (the compressed size) are all that is needed.
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (f == nullptr) {
    return detail::io_error(path, std::strerror(errno));
  }
  std::fseek(f, 0, SEEK_END);
  const long file_size = std::ftell(f);
  std::fseek(f, 0, SEEK_SET);
  std::string text(static_cast<std::size_t>(std::min<long>(std::max<long>(file_size, 0), 1L << 20)), '\0');
  const std::size_t got = std::fread(text.data(), 1, text.size(), f);
  std::fclose(f);
  text.resize(got);
  std::size_t pos = 0;
  std::size_t record = 0;
  std::vector<int> sizes;
  std::vector<int> counts;
  long long points = -1;
  long long width = -1;
  long long height = 1;
  int line_no = 0;
  while (pos < text.size()) {
    const std::size_t eol = text.find('\n', pos);
    const std::string line = text.substr(pos, eol == std::string::npos ? std::string::npos : eol - pos);
    pos = eol == std::string::npos ? text.size() : eol + 1;
    ++line_no;
    std::istringstream words(line);
    std::string key;
    words >> key;
    if (key.empty() || key[0] == '#') {
      continue;
    }
    auto numbers = [&words]() {
      std::vector<long long> v;
      long long x = 0;
      while (words >> x) {
        v.push_back(x);
      }
      return v;
    };
    if (key == "SIZE") {
      for (long long v : numbers()) {
        sizes.push_back(static_cast<int>(v));
      }
    } else if (key == "COUNT") {
      for (long long v : numbers()) {
        counts.push_back(static_cast<int>(v));
      }
    } else if (key == "POINTS" || key == "WIDTH" || key == "HEIGHT") {
      const auto v = numbers();
      if (v.size() != 1 || v[0] < 0) {
        return detail::parse_error(path,
                                   "line " + std::to_string(line_no) + ": " + key + " needs one non-negative number");
      }
      (key == "POINTS" ? points : (key == "WIDTH" ? width : height)) = v[0];
    } else if (key == "DATA") {
      std::string kind;
      words >> kind;
      if (sizes.empty() || points < 0) {
        return detail::parse_error(path, "PCD header without SIZE or POINTS before DATA");
      }
      if (width >= 0 && width * height != points) {
        return detail::parse_error(path, "PCD header: WIDTH * HEIGHT (" + std::to_string(width * height) +
                                             ") contradicts POINTS (" + std::to_string(points) + ")");
      }
      for (std::size_t i = 0; i < sizes.size(); ++i) {
        record += static_cast<std::size_t>(sizes[i]) * static_cast<std::size_t>(i < counts.size() ? counts[i] : 1);
      }
      const std::size_t available = static_cast<std::size_t>(file_size) - pos;
      if (kind == "binary") {
        const std::size_t need = record * static_cast<std::size_t>(points);
        if (available < need) {
          return detail::parse_error(path, "truncated: the header promises " + std::to_string(points) + " points of " +
                                               std::to_string(record) + " bytes (" + std::to_string(need) +
                                               " bytes), the file holds " + std::to_string(available));
        }
      } else if (kind == "binary_compressed") {
        std::uint32_t compressed = 0;
        if (available < 8 || pos + 8 > text.size()) {
          return detail::parse_error(path, "truncated compressed data");
        }
        std::memcpy(&compressed, text.data() + pos, 4);
        if (available < 8 + static_cast<std::size_t>(compressed)) {
          return detail::parse_error(path, "truncated: " + std::to_string(compressed) + " compressed bytes promised, " +
                                               std::to_string(available - 8) + " present");
        }
      } else if (kind != "ascii") {
        return detail::parse_error(path, "unknown PCD DATA kind '" + kind + "'");
      }
      return {};
    }
  }
  return detail::parse_error(path, "not a PCD file (no DATA line)");
}

}  // namespace

Expected<PointCloud> read_pcd(const std::string& path, const LoadOptions& options) {
  silence_pcl();
  if (!file_exists(path)) {
    return detail::io_error(path, std::strerror(errno));
  }
  if (Status s = check_pcd_header(path); !s) {
    return s.error();
  }
  pcl::PCLPointCloud2 blob;
  pcl::PCDReader reader;
  int result = -1;
  try {
    result = reader.read(path, blob);
  } catch (const std::exception& e) {
    return detail::parse_error(path, std::string("PCL could not read the PCD: ") + e.what());
  }
  if (result < 0) {
    return detail::parse_error(
        path, "PCL could not read the PCD (malformed header or truncated data, code " + std::to_string(result) + ")");
  }
  auto cloud = from_blob(path, blob, options);
  if (cloud && options.progress) {
    options.progress("read", 1.0);
  }
  return cloud;
}

Expected<PointCloud> read_ply_cloud(const std::string& path, const LoadOptions& options) {
  silence_pcl();
  if (!file_exists(path)) {
    return detail::io_error(path, std::strerror(errno));
  }
  pcl::PCLPointCloud2 blob;
  pcl::PLYReader reader;
  Eigen::Vector4f origin;
  Eigen::Quaternionf orientation;
  int version = 0;
  int result = -1;
  try {
    result = reader.read(path, blob, origin, orientation, version, 0);
  } catch (const std::exception& e) {
    return detail::parse_error(path, std::string("PCL could not read the PLY: ") + e.what());
  }
  if (result < 0) {
    return detail::parse_error(path, "PCL could not read the PLY (malformed header or truncated data)");
  }
  auto cloud = from_blob(path, blob, options);
  if (cloud && options.progress) {
    options.progress("read", 1.0);
  }
  return cloud;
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
