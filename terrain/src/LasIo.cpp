// LAS 1.2-1.4 (ASPRS LAS Specification 1.4 R15), uncompressed, read and written by hand.
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include "IoUtil.hpp"
#include "ridgeline/terrain/AtomicFile.hpp"
#include "ridgeline/terrain/TerrainIo.hpp"
#include "ridgeline/terrain/Format.hpp"

namespace ridgeline::terrain {
namespace {

template <class T>
T get(const unsigned char* p) {
  T v;
  std::memcpy(&v, p, sizeof(T));  // LAS is little-endian, as is every platform we build on
  return v;
}
template <class T>
void put(std::vector<unsigned char>& out, std::size_t at, T v) {
  std::memcpy(out.data() + at, &v, sizeof(T));
}

// Smallest record length of each point data format 0..10.
constexpr int kMinRecordLength[] = {20, 28, 26, 34, 57, 63, 30, 36, 38, 59, 67};

struct FileCloser {
  std::FILE* f;
  ~FileCloser() {
    if (f != nullptr) {
      std::fclose(f);
    }
  }
};

}  // namespace

Expected<PointCloud> read_las(const std::string& path, const LoadOptions& options) {
  if (detail::lower_extension(path) == "laz") {
    return Error{ErrorCode::kUnsupported, path +
                                              ": LAZ (compressed LAS) is not supported; decompress it first, e.g. "
                                              "`laszip -i in.laz -o out.las` or `pdal translate in.laz out.las`"};
  }
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (f == nullptr) {
    return detail::io_error(path, std::strerror(errno));
  }
  FileCloser closer{f};
  std::fseek(f, 0, SEEK_END);
  const long file_size_l = std::ftell(f);
  std::fseek(f, 0, SEEK_SET);
  const auto file_size = static_cast<std::uint64_t>(file_size_l < 0 ? 0 : file_size_l);
  unsigned char h[375] = {};
  const std::size_t got = std::fread(h, 1, sizeof(h), f);
  if (got < 227) {
    return detail::parse_error(path, "truncated LAS header (" + std::to_string(got) + " bytes, at least 227 needed)");
  }
  if (std::memcmp(h, "LASF", 4) != 0) {
    return detail::parse_error(path, "not a LAS file (no 'LASF' signature)");
  }
  const int major = h[24];
  const int minor = h[25];
  if (major != 1 || minor < 0 || minor > 4) {
    return Error{ErrorCode::kUnsupported, path + ": LAS version " + std::to_string(major) + "." +
                                              std::to_string(minor) + " is not supported (1.0-1.4 are)"};
  }
  const auto header_size = get<std::uint16_t>(h + 94);
  const auto point_offset = get<std::uint32_t>(h + 96);
  const int raw_format = h[104];
  const auto record_length = get<std::uint16_t>(h + 105);
  std::uint64_t count = get<std::uint32_t>(h + 107);
  const std::size_t min_header = minor >= 4 ? 375 : (minor == 3 ? 235 : 227);
  if (header_size < min_header) {
    return detail::parse_error(path, "header size " + std::to_string(header_size) + " is too small for LAS 1." +
                                         std::to_string(minor) + " (" + std::to_string(min_header) + ")");
  }
  if (got < min_header) {
    return detail::parse_error(path, "truncated LAS 1." + std::to_string(minor) + " header");
  }
  if ((raw_format & 0xC0) != 0) {
    return Error{ErrorCode::kUnsupported, path +
                                              ": the point data is LAZ-compressed (point format bit 7 set); "
                                              "decompress it first, e.g. `laszip -i in.laz -o out.las`"};
  }
  const int format = raw_format & 0x3F;
  if (format > 10) {
    return detail::parse_error(path, "unknown point data format " + std::to_string(format));
  }
  if (!((format >= 0 && format <= 3) || (format >= 6 && format <= 8))) {
    return Error{ErrorCode::kUnsupported, path + ": point data format " + std::to_string(format) +
                                              " (waveform) is not supported; formats 0-3 and 6-8 are"};
  }
  if (format >= 6 && minor < 4) {
    return detail::parse_error(
        path, "point data format " + std::to_string(format) + " needs LAS 1.4, file says 1." + std::to_string(minor));
  }
  if (record_length < kMinRecordLength[format]) {
    return detail::parse_error(path, "point record length " + std::to_string(record_length) +
                                         " is shorter than format " + std::to_string(format) + " needs (" +
                                         std::to_string(kMinRecordLength[format]) + ")");
  }
  if (minor >= 4) {
    const auto count64 = get<std::uint64_t>(h + 247);
    if (count64 != 0) {
      if (count != 0 && count != count64) {
        return detail::parse_error(path, "legacy point count " + std::to_string(count) +
                                             " contradicts the 64-bit count " + std::to_string(count64));
      }
      count = count64;
    }
  }
  if (point_offset < header_size) {
    return detail::parse_error(path,
                               "offset to point data (" + std::to_string(point_offset) + ") lies inside the header");
  }
  if (count == 0) {
    return detail::parse_error(path, "no points (the header's point count is 0)");
  }
  if (count > options.max_points) {
    return Error{ErrorCode::kLimitExceeded, path + ": " + std::to_string(count) + " points exceed the limit of " +
                                                std::to_string(options.max_points),
                 "max_points"};
  }
  const std::uint64_t needed = static_cast<std::uint64_t>(point_offset) + count * record_length;
  if (needed > file_size) {
    return detail::parse_error(path, "truncated: the header promises " + std::to_string(count) + " points of " +
                                         std::to_string(record_length) + " bytes from byte " +
                                         std::to_string(point_offset) + " (" + std::to_string(needed) +
                                         " bytes), the file has " + std::to_string(file_size));
  }
  double scale[3];
  double offset[3];
  double maxv[3];
  double minv[3];
  for (int i = 0; i < 3; ++i) {
    scale[i] = get<double>(h + 131 + 8 * i);
    offset[i] = get<double>(h + 155 + 8 * i);
    maxv[i] = get<double>(h + 179 + 16 * i);
    minv[i] = get<double>(h + 187 + 16 * i);
    if (!std::isfinite(scale[i]) || scale[i] == 0.0) {
      return detail::parse_error(path, std::string("scale factor of ") + "xyz"[i] + " is zero or not finite");
    }
    if (!std::isfinite(offset[i])) {
      return detail::parse_error(path, std::string("offset of ") + "xyz"[i] + " is not finite");
    }
  }
  const bool bounds_given = !(maxv[0] == 0 && minv[0] == 0 && maxv[1] == 0 && minv[1] == 0);
  PointCloud cloud;
  for (int i = 0; i < 3; ++i) {
    cloud.offset_m[i] = offset[i];
  }
  cloud.points.reserve(count);
  if (std::fseek(f, static_cast<long>(point_offset), SEEK_SET) != 0) {
    return detail::io_error(path, "seek to the point data failed");
  }
  // At most 4 MiB of records at a time, and never more than the file holds: a 65535-byte record
  // length once made this buffer 4 GiB for a file of one point.
  const std::uint64_t kChunk = std::max<std::uint64_t>(1, std::min<std::uint64_t>(count, (std::uint64_t{4} << 20) / record_length));
  std::vector<unsigned char> buffer(kChunk * record_length);
  detail::ProgressTicker ticker(options.progress, "read", count);
  for (std::uint64_t done = 0; done < count;) {
    const std::uint64_t n = std::min(kChunk, count - done);
    if (std::fread(buffer.data(), record_length, n, f) != n) {
      return detail::parse_error(path, "byte " + std::to_string(point_offset + done * record_length) +
                                           ": truncated point data at point " + std::to_string(done));
    }
    for (std::uint64_t k = 0; k < n; ++k) {
      const unsigned char* r = buffer.data() + k * record_length;
      double rel[3];
      for (int i = 0; i < 3; ++i) {
        rel[i] = get<std::int32_t>(r + 4 * i) * scale[i];
      }
      if (bounds_given) {
        for (int i = 0; i < 3; ++i) {
          const double v = rel[i] + offset[i];
          const double tol = std::max(std::abs(scale[i]), 1e-7 * std::max(std::abs(maxv[i]), std::abs(minv[i])));
          if (v < minv[i] - tol || v > maxv[i] + tol) {
            return detail::parse_error(path, "byte " + std::to_string(point_offset + (done + k) * record_length) +
                                                 ": point " + std::to_string(done + k) +
                                                 " lies outside the header's bounds in " + "xyz"[i] + " (" +
                                                 compact_number(v) + " not in [" + compact_number(minv[i]) + ", " +
                                                 compact_number(maxv[i]) + "]): the header is wrong");
          }
        }
      }
      cloud.points.emplace_back(static_cast<float>(rel[0]), static_cast<float>(rel[1]), static_cast<float>(rel[2]));
    }
    done += n;
    if (!ticker.tick(done)) {
      return detail::cancelled(path);
    }
  }
  ticker.finish();
  return cloud;
}

Status write_las(const std::string& path, const PointCloud& cloud, double scale_m) {
  if (cloud.empty() || !(scale_m > 0.0)) {
    return Error{ErrorCode::kInvalidArgument, path + ": nothing to write or a non-positive scale"};
  }
  const Bounds3 b = bounds_of(cloud);
  std::vector<unsigned char> out(227 + 20 * cloud.size(), 0);
  std::memcpy(out.data(), "LASF", 4);
  out[24] = 1;
  out[25] = 2;
  std::memcpy(out.data() + 26, "ridgeline", 9);
  std::memcpy(out.data() + 58, "ridgeline", 9);
  put<std::uint16_t>(out, 94, 227);
  put<std::uint32_t>(out, 96, 227);
  put<std::uint32_t>(out, 100, 0);
  out[104] = 0;
  put<std::uint16_t>(out, 105, 20);
  put<std::uint32_t>(out, 107, static_cast<std::uint32_t>(cloud.size()));
  put<std::uint32_t>(out, 111, static_cast<std::uint32_t>(cloud.size()));
  Eigen::Vector3d offset;
  for (int i = 0; i < 3; ++i) {
    offset[i] = std::floor(b.min_m[i]);
    put<double>(out, 131 + 8 * i, scale_m);
    put<double>(out, 155 + 8 * i, offset[i]);
  }
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(INFINITY);
  Eigen::Vector3d hi = -lo;
  for (std::size_t k = 0; k < cloud.size(); ++k) {
    const Eigen::Vector3d p = cloud.position(k);
    unsigned char* r = out.data() + 227 + 20 * k;
    for (int i = 0; i < 3; ++i) {
      const double q = std::round((p[i] - offset[i]) / scale_m);
      if (!(std::abs(q) < 2147483647.0)) {
        return Error{ErrorCode::kInvalidArgument, path + ": coordinates do not fit 32-bit LAS records at this scale"};
      }
      const auto v = static_cast<std::int32_t>(q);
      std::memcpy(r + 4 * i, &v, 4);
      const double back = v * scale_m + offset[i];
      lo[i] = std::min(lo[i], back);
      hi[i] = std::max(hi[i], back);
    }
    r[14] = 0x11;  // return 1 of 1
    r[15] = 2;     // classification: ground
  }
  for (int i = 0; i < 3; ++i) {
    put<double>(out, 179 + 16 * i, hi[i]);
    put<double>(out, 187 + 16 * i, lo[i]);
  }
  return write_file_atomically(path, std::string(reinterpret_cast<const char*>(out.data()), out.size()));
}

}  // namespace ridgeline::terrain
