// PCD and PLY clouds through PCL. The only file of ridgeline::terrain that includes PCL headers.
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

bool file_exists(const std::string& path) {
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (f == nullptr) {
    return false;
  }
  std::fclose(f);
  return true;
}

// PCL trusts the PCD header: a missing VERSION, field lists of different lengths, odd sizes or a
// data block shorter than the header promises make it read out of bounds (found by fuzz_pcd). So
// the whole header is validated here first, and PCL only ever sees a well-formed one: known
// keywords in the specified order (PCD v0.7), FIELDS/SIZE/TYPE/COUNT of one length, SIZE in
// {1, 2, 4, 8}, TYPE in {I, U, F} (F only with 4 or 8), COUNT >= 1, WIDTH * HEIGHT == POINTS,
// POINTS within the point limit, and the data size against the file.
struct PcdHeader {
  std::vector<std::string> names;
  std::vector<std::string> types;
  std::vector<std::uint64_t> sizes;
  std::vector<std::uint64_t> counts;
  std::uint64_t width{0};
  std::uint64_t height{0};
  std::uint64_t points{0};
  std::string kind;              // ascii, binary or binary_compressed
  std::uint64_t data_offset{0};  // byte offset of the data
  int data_line{0};              // line number of the DATA line
};

Status check_pcd_header(const std::string& path, const LoadOptions& options, PcdHeader& header) {
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (f == nullptr) {
    return detail::io_error(path, std::strerror(errno));
  }
  std::fseek(f, 0, SEEK_END);
  const long file_size_l = std::ftell(f);
  std::fseek(f, 0, SEEK_SET);
  const auto file_size = static_cast<std::uint64_t>(std::max<long>(file_size_l, 0));
  // The header and the first bytes of the data (the compressed sizes) are all that is needed.
  std::string text(static_cast<std::size_t>(std::min<std::uint64_t>(file_size, 1U << 16)), '\0');
  const std::size_t got = std::fread(text.data(), 1, text.size(), f);
  std::fclose(f);
  text.resize(got);
  static const char* const kOrder[] = {"VERSION", "FIELDS", "SIZE",      "TYPE",   "COUNT",
                                       "WIDTH",   "HEIGHT", "VIEWPOINT", "POINTS", "DATA"};
  constexpr int kKeys = 10;
  int next_key = 0;  // index into kOrder of the next keyword allowed
  std::vector<std::string> names;
  std::vector<std::string> types;
  std::vector<std::uint64_t> sizes;
  std::vector<std::uint64_t> counts;
  std::uint64_t width = 0;
  std::uint64_t height = 0;
  std::uint64_t points = 0;
  std::size_t pos = 0;
  int line_no = 0;
  auto at_line = [&](int line) { return "line " + std::to_string(line) + ": "; };
  while (pos < text.size()) {
    const std::size_t eol = text.find('\n', pos);
    if (eol == std::string::npos && text.size() == file_size) {
      break;
    }
    const std::string line = text.substr(pos, eol == std::string::npos ? std::string::npos : eol - pos);
    pos = eol == std::string::npos ? text.size() : eol + 1;
    ++line_no;
    std::istringstream words(line);
    std::string key;
    words >> key;
    if (key.empty() || key[0] == '#') {
      continue;
    }
    int k = next_key;
    while (k < kKeys && key != kOrder[k]) {
      ++k;
    }
    // FIELDS may be spelled COLUMNS (PCD v0.5); VIEWPOINT is optional; everything else is required.
    if (k == kKeys) {
      return detail::parse_error(path, at_line(line_no) + "expected " +
                                           (next_key < kKeys ? std::string(kOrder[next_key]) : std::string("data")) +
                                           ", found '" + key.substr(0, 20) +
                                           "' (PCD header keywords in order: "
                                           "VERSION FIELDS SIZE TYPE COUNT WIDTH HEIGHT [VIEWPOINT] POINTS DATA)");
    }
    if (k != next_key && !(k == 8 && next_key == 7)) {
      return detail::parse_error(path, at_line(line_no) + "expected " + kOrder[next_key] + " before " + key);
    }
    next_key = k + 1;
    std::vector<std::string> values;
    for (std::string w; words >> w;) {
      values.push_back(w);
    }
    auto number = [&](const std::string& w, std::uint64_t max, std::uint64_t& out) {
      if (w.empty() || w.size() > 19 || w.find_first_not_of("0123456789") != std::string::npos) {
        return false;
      }
      out = std::stoull(w);
      return out <= max;
    };
    constexpr std::uint64_t kMaxDimension = 0xFFFFFFFFULL;
    if (key == "VERSION" || key == "VIEWPOINT") {
      continue;
    }
    if (key == "FIELDS") {
      names = values;
      if (names.empty() || names.size() > 1024) {
        return detail::parse_error(path, at_line(line_no) + "FIELDS needs 1 to 1024 field names");
      }
      continue;
    }
    if (key != "DATA" && key != "TYPE" && values.size() != (key == "SIZE" || key == "COUNT" ? names.size() : 1)) {
      return detail::parse_error(path, at_line(line_no) + key + " needs " +
                                           std::to_string(key == "SIZE" || key == "COUNT" ? names.size() : 1) +
                                           " value(s), found " + std::to_string(values.size()));
    }
    if (key == "SIZE" || key == "COUNT") {
      for (const auto& w : values) {
        std::uint64_t v = 0;
        if (!number(w, key == "SIZE" ? 8 : 1U << 20, v) || v == 0 || (key == "SIZE" && (v & (v - 1)) != 0)) {
          return detail::parse_error(path, at_line(line_no) + key + " values must be " +
                                               (key == "SIZE" ? "1, 2, 4 or 8" : "positive") + ", found '" +
                                               w.substr(0, 20) + "'");
        }
        (key == "SIZE" ? sizes : counts).push_back(v);
      }
    } else if (key == "TYPE") {
      if (values.size() != names.size()) {
        return detail::parse_error(path, at_line(line_no) + "TYPE needs " + std::to_string(names.size()) +
                                             " value(s), found " + std::to_string(values.size()));
      }
      for (std::size_t i = 0; i < values.size(); ++i) {
        const std::string& t = values[i];
        if (t != "I" && t != "U" && !(t == "F" && (sizes[i] == 4 || sizes[i] == 8))) {
          return detail::parse_error(path, at_line(line_no) + "TYPE of field '" + names[i] +
                                               "' must be I, U or F (F of size 4 or 8), found '" + t.substr(0, 20) +
                                               "'");
        }
      }
      types = values;
    } else if (key == "WIDTH" || key == "HEIGHT" || key == "POINTS") {
      std::uint64_t v = 0;
      if (!number(values[0], kMaxDimension, v)) {
        return detail::parse_error(path, at_line(line_no) + key + " must be a number from 0 to 2^32 - 1, found '" +
                                             values[0].substr(0, 20) + "'");
      }
      (key == "WIDTH" ? width : (key == "HEIGHT" ? height : points)) = v;
    } else if (key == "DATA") {
      const std::string kind = values.empty() ? std::string() : values[0];
      if (width * height != points) {
        return detail::parse_error(path, at_line(line_no) + "WIDTH * HEIGHT (" + std::to_string(width * height) +
                                             ") contradicts POINTS (" + std::to_string(points) + ")");
      }
      if (points > options.max_points) {
        return Error{ErrorCode::kLimitExceeded,
                     path + ": " + at_line(line_no) + "POINTS " + std::to_string(points) + " exceeds the limit of " +
                         std::to_string(options.max_points) + " points",
                     "max_points"};
      }
      std::uint64_t record = 0;
      for (std::size_t i = 0; i < sizes.size(); ++i) {
        record += sizes[i] * counts[i];
      }
      const std::uint64_t available = file_size - pos;
      if (kind == "binary") {
        const std::uint64_t need = record * points;
        if (available < need) {
          return detail::parse_error(path, "truncated: the header promises " + std::to_string(points) + " points of " +
                                               std::to_string(record) + " bytes (" + std::to_string(need) +
                                               " bytes from byte " + std::to_string(pos) + "), the file holds " +
                                               std::to_string(available));
        }
      } else if (kind == "binary_compressed") {
        if (available < 8 || pos + 8 > text.size()) {
          return detail::parse_error(
              path, "byte " + std::to_string(pos) + ": expected the compressed and uncompressed sizes (8 bytes)");
        }
        std::uint32_t compressed = 0;
        std::uint32_t uncompressed = 0;
        std::memcpy(&compressed, text.data() + pos, 4);
        std::memcpy(&uncompressed, text.data() + pos + 4, 4);
        if (available < 8 + static_cast<std::uint64_t>(compressed)) {
          return detail::parse_error(path, "byte " + std::to_string(pos) + ": " + std::to_string(compressed) +
                                               " compressed bytes promised, " + std::to_string(available - 8) +
                                               " present");
        }
        if (uncompressed != record * points) {
          return detail::parse_error(path, "byte " + std::to_string(pos + 4) + ": uncompressed size " +
                                               std::to_string(uncompressed) + " does not match " +
                                               std::to_string(points) + " points of " + std::to_string(record) +
                                               " bytes");
        }
      } else if (kind != "ascii") {
        return detail::parse_error(
            path,
            at_line(line_no) + "expected DATA ascii, binary or binary_compressed, found '" + kind.substr(0, 20) + "'");
      }
      header = PcdHeader{names, types, sizes, counts, width, height, points, kind, pos, line_no};
      return {};
    }
  }
  return detail::parse_error(path, "not a PCD file: the header ends before its DATA line (expected " +
                                       std::string(next_key < kKeys ? kOrder[next_key] : "DATA") + ")");
}

}  // namespace

namespace {

// LZF decompression (the format of PCD binary_compressed, liblzf's lzf_decompress), with every
// read and write checked; false on corrupt data.
bool lzf_decompress(const std::uint8_t* in, std::size_t in_size, std::uint8_t* out, std::size_t out_size) {
  const std::uint8_t* ip = in;
  const std::uint8_t* const in_end = in + in_size;
  std::uint8_t* op = out;
  std::uint8_t* const out_end = out + out_size;
  while (ip < in_end) {
    std::size_t ctrl = *ip++;
    if (ctrl < 32) {  // a literal run of ctrl + 1 bytes
      const std::size_t len = ctrl + 1;
      if (static_cast<std::size_t>(in_end - ip) < len || static_cast<std::size_t>(out_end - op) < len) {
        return false;
      }
      std::memcpy(op, ip, len);
      ip += len;
      op += len;
    } else {  // a back reference
      std::size_t len = ctrl >> 5;
      std::size_t back = (ctrl & 0x1f) << 8;
      if (len == 7) {
        if (ip >= in_end) {
          return false;
        }
        len += *ip++;
      }
      if (ip >= in_end) {
        return false;
      }
      back += *ip++;
      len += 2;
      if (back + 1 > static_cast<std::size_t>(op - out) || static_cast<std::size_t>(out_end - op) < len) {
        return false;
      }
      const std::uint8_t* ref = op - back - 1;
      if (back + 1 >= len) {  // the source ends before the copy starts
        std::memcpy(op, ref, len);
        op += len;
      } else {  // a run that repeats its own start
        for (std::size_t k = 0; k < len; ++k) {
          *op++ = *ref++;
        }
      }
    }
  }
  return op == out_end;
}

double read_value(const std::uint8_t* p, std::uint64_t size) {
  if (size == 4) {
    float f;
    std::memcpy(&f, p, 4);
    return f;
  }
  double d;
  std::memcpy(&d, p, 8);
  return d;
}

}  // namespace

// The points of a PCD binary_compressed file whose header passed check_pcd_header: the LZF
// block read in one piece (pread) and decompressed, then x, y and z taken field by field into
// the cloud with the rules of detail::add_point. Memory: the compressed and the plain block.
Expected<PointCloud> read_pcd_compressed(const std::string& path, const PcdHeader& h, std::uint64_t record,
                                         const int* field, const std::vector<std::uint64_t>& field_offset,
                                         const LoadOptions& options) {
  detail::Fd file{::open(path.c_str(), O_RDONLY | O_CLOEXEC)};
  std::uint8_t sizes[8];
  if (file.fd < 0 || !detail::read_range(file.fd, h.data_offset, sizes, 8)) {
    return detail::io_error(path, file.fd < 0 ? std::strerror(errno) : "read failed");
  }
  std::uint32_t compressed = 0;
  std::memcpy(&compressed, sizes, 4);
  // LZF expands at most 264 bytes from 3: anything more is a lie of the header.
  if (record * h.points > 90 * static_cast<std::uint64_t>(compressed) + 64) {
    return detail::parse_error(path, "byte " + std::to_string(h.data_offset) + ": " + std::to_string(compressed) +
                                         " LZF bytes cannot hold " + std::to_string(record * h.points) +
                                         " bytes of points");
  }
  // Left uninitialised (and so untouched until written: huge pages can still be asked for).
  std::unique_ptr<std::uint8_t[]> lzf(new std::uint8_t[compressed]);
  detail::prefer_huge_pages(lzf.get(), compressed);
  if (!detail::read_range(file.fd, h.data_offset + 8, lzf.get(), compressed)) {
    return detail::io_error(path, "read failed");
  }
  const std::size_t plain_size = record * h.points;
  std::unique_ptr<std::uint8_t[]> plain(new std::uint8_t[plain_size]);
  detail::prefer_huge_pages(plain.get(), plain_size);
  if (!lzf_decompress(lzf.get(), compressed, plain.get(), plain_size)) {
    return detail::parse_error(path, "byte " + std::to_string(h.data_offset + 8) + ": corrupt LZF data (expected " +
                                         std::to_string(plain_size) + " bytes once decompressed)");
  }
  lzf.reset();
  // Compressed data are stored field by field: all values of a field, then the next field.
  const std::uint8_t* start[3];
  std::uint64_t step[3];
  std::uint64_t size[3];
  for (int c = 0; c < 3; ++c) {
    start[c] = plain.get() + field_offset[field[c]] * h.points;
    step[c] = h.sizes[field[c]] * h.counts[field[c]];
    size[c] = h.sizes[field[c]];
  }
  const bool organised = h.height > 1;
  PointCloud cloud;
  cloud.points.resize(h.points);
  detail::prefer_huge_pages(cloud.points.data(), cloud.points.size() * sizeof(Eigen::Vector3f));
  std::size_t kept = 0;
  for (std::uint64_t k = 0; k < h.points; ++k) {
    double v[3];
    for (int c = 0; c < 3; ++c) {
      v[c] = read_value(start[c] + k * step[c], size[c]);
    }
    if (kept > 0 && std::isfinite(v[0]) && std::isfinite(v[1]) && std::isfinite(v[2])) {
      // As PointCloud::add_map_point: (p - offset_m).cast<float>().
      cloud.points[kept++] = (Eigen::Vector3d(v[0], v[1], v[2]) - cloud.offset_m).cast<float>();
      continue;
    }
    PointCloud first;  // the first point, or one that is not finite: the rules of add_point
    if (Status st = detail::add_point(first, v, k, options.skip_invalid_points, organised, path); !st) {
      return st.error();
    }
    if (!first.points.empty()) {
      cloud.offset_m = first.offset_m;
      cloud.points[kept++] = first.points[0];
    }
  }
  cloud.points.resize(kept);
  if (cloud.points.empty()) {
    return detail::parse_error(path, "no valid points");
  }
  if (options.progress) {
    options.progress("read", 1.0);
  }
  return cloud;
}

// PCD is read by hand after the strict header check (PCL's reader crashed on fuzzed data that
// passed every header check, fuzz_pcd); PCL still writes PCD files.
Expected<PointCloud> read_pcd(const std::string& path, const LoadOptions& options) {
  if (!file_exists(path)) {
    return detail::io_error(path, std::strerror(errno));
  }
  PcdHeader h;
  if (Status s = check_pcd_header(path, options, h); !s) {
    return s.error();
  }
  // The x, y, z fields: float or double, one value each.
  int field[3] = {-1, -1, -1};
  std::uint64_t offset[3] = {0, 0, 0};
  std::uint64_t record = 0;
  std::vector<std::uint64_t> field_offset(h.names.size());
  std::vector<std::uint64_t> token_index(h.names.size());
  std::uint64_t tokens = 0;
  for (std::size_t i = 0; i < h.names.size(); ++i) {
    field_offset[i] = record;
    token_index[i] = tokens;
    record += h.sizes[i] * h.counts[i];
    tokens += h.counts[i];
    for (int c = 0; c < 3; ++c) {
      if (h.names[i] == std::string(1, "xyz"[c]) && field[c] < 0) {
        field[c] = static_cast<int>(i);
        offset[c] = field_offset[i];
      }
    }
  }
  for (int c = 0; c < 3; ++c) {
    if (field[c] < 0) {
      return detail::parse_error(path, std::string("no '") + "xyz"[c] + "' field");
    }
    if (h.types[field[c]] != "F") {
      return detail::parse_error(path, std::string("field '") + "xyz"[c] + "' is not float or double (TYPE F)");
    }
  }
  if (h.points == 0) {
    return detail::parse_error(path, "no points");
  }
  if (Status s = check_file_size(path, options.max_file_bytes); !s) {
    return s.error();
  }
  if (h.kind == "binary") {
    // Fixed-size records: read in large blocks straight into the cloud, as binary PLY vertices.
    detail::PlyBodyLayout layout;
    layout.vertex_offset = h.data_offset;
    layout.vertex_count = h.points;
    layout.record_size = record;
    for (int c = 0; c < 3; ++c) {
      layout.xyz_offset[c] = offset[c];
      layout.xyz_double[c] = h.sizes[field[c]] == 8;
    }
    layout.drop_nan = h.height > 1;
    auto cloud = detail::read_ply_body(path, layout, options);
    if (cloud && options.progress) {
      options.progress("read", 1.0);
    }
    return cloud;
  }
  if (h.kind == "binary_compressed") {
    return read_pcd_compressed(path, h, record, field, field_offset, options);
  }
  auto data = detail::read_whole_file(path);
  if (!data) {
    return data.error();
  }
  const std::uint64_t available = data->size() - std::min<std::uint64_t>(data->size(), h.data_offset);
  if (h.kind == "ascii" && available / (2 * tokens) < h.points) {
    return detail::parse_error(path, "truncated: " + std::to_string(h.points) + " points of " + std::to_string(tokens) +
                                         " values need at least " + std::to_string(2 * tokens * h.points) +
                                         " bytes from byte " + std::to_string(h.data_offset) + ", the file holds " +
                                         std::to_string(available));
  }
  const std::size_t size = data->size();
  std::vector<double> xyz(3 * h.points);
  {  // ascii: one point per line, the values of every field separated by blanks
    const char* p = data->data() + h.data_offset;
    const char* const end = data->data() + size;
    int line_no = h.data_line;
    for (std::uint64_t k = 0; k < h.points; ++k) {
      ++line_no;
      if (p >= end) {
        return detail::parse_error(path, "line " + std::to_string(line_no) + ": expected point " +
                                             std::to_string(k + 1) + " of " + std::to_string(h.points) +
                                             ", found the end of the file");
      }
      const char* eol = static_cast<const char*>(std::memchr(p, '\n', static_cast<std::size_t>(end - p)));
      if (eol == nullptr) {
        eol = end;
      }
      std::uint64_t t = 0;
      const char* q = p;
      while (q < eol && t < tokens) {
        while (q < eol && (*q == ' ' || *q == '\t' || *q == '\r')) {
          ++q;
        }
        if (q >= eol) {
          break;
        }
        const char* word_end = q;
        while (word_end < eol && *word_end != ' ' && *word_end != '\t' && *word_end != '\r') {
          ++word_end;
        }
        for (int c = 0; c < 3; ++c) {
          if (t == token_index[field[c]]) {
            const std::string word(q, static_cast<std::size_t>(std::min<std::ptrdiff_t>(word_end - q, 64)));
            char* parsed_end = nullptr;
            const double v = std::strtod(word.c_str(), &parsed_end);
            if (word.empty() || *parsed_end != '\0') {
              return detail::parse_error(path, "line " + std::to_string(line_no) + ": expected a number for " +
                                                   "xyz"[c] + ", found '" + word.substr(0, 20) + "'");
            }
            xyz[3 * k + c] = v;
          }
        }
        ++t;
        q = word_end;
      }
      if (t < tokens) {
        return detail::parse_error(path, "line " + std::to_string(line_no) + ": expected " + std::to_string(tokens) +
                                             " values, found " + std::to_string(t));
      }
      p = eol + 1;
    }
  }
  const bool organised = h.height > 1;
  PointCloud cloud;
  cloud.points.reserve(h.points);
  for (std::uint64_t k = 0; k < h.points; ++k) {
    const double* v = &xyz[3 * k];
    if (Status st = detail::add_point(cloud, v, k, options.skip_invalid_points, organised, path); !st) {
      return st.error();
    }
  }
  if (cloud.points.empty()) {
    return detail::parse_error(path, "no valid points");
  }
  if (options.progress) {
    options.progress("read", 1.0);
  }
  return cloud;
}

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
  if (!file_exists(path)) {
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
