// PCD clouds, read by hand: the header checked strictly, then the ascii, binary or
// binary_compressed data (PCL's reader crashed on fuzzed data that passed every header check,
// fuzz_pcd). No PCL here; PCL writes PCD files (PclIo.cpp).
#include <fcntl.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "IoUtil.hpp"
#include "PlyBody.hpp"
#include "ridgeline/grid/detail/Parallel.hpp"
#include "ridgeline/terrain/TerrainIo.hpp"

namespace ridgeline::terrain {
namespace {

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

// How much of the LZF input has arrived (written by the thread that reads it, read by the decoder).
struct LzfInput {
  std::atomic<std::size_t> ready{0};
  std::atomic<bool> failed{false};  // the read failed: no more input will come
};

// LZF decompression (the format of PCD binary_compressed, liblzf's lzf_decompress), with every
// read and write of the data checked; false on corrupt data or when `input` failed. The input
// arrives while it is decoded: the decoder reads only the first `input.ready` bytes of `in`.
// While at least 34 input bytes and 288 output bytes remain, literal runs (at most 32 bytes) are
// copied as 32 bytes and back references at least 16 bytes back in 16-byte pieces: a few vector
// moves instead of a call for each short run. What such a copy writes beyond its run is where
// later output goes, and a back reference reads only output already final. The last bytes are
// decoded exactly.
bool lzf_decompress(const std::uint8_t* in, std::size_t in_size, std::uint8_t* out, std::size_t out_size,
                    const LzfInput& input) {
  const std::uint8_t* ip = in;
  const std::uint8_t* const in_end = in + in_size;
  std::uint8_t* op = out;
  std::uint8_t* const out_end = out + out_size;
  // Reads a back reference after its control byte and copies it: exactly (`exact`), or in 16-byte
  // pieces when it starts at least 16 bytes back; false when corrupt.
  auto copy_reference = [&](std::size_t ctrl, bool exact) {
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
    const std::size_t distance = back + 1;
    if (distance > static_cast<std::size_t>(op - out) || static_cast<std::size_t>(out_end - op) < len) {
      return false;
    }
    const std::uint8_t* ref = op - distance;
    if (!exact && distance >= 16) {  // each 16-byte piece reads only bytes before the piece it writes
      for (std::size_t k = 0; k < len; k += 16) {
        std::memcpy(op + k, ref + k, 16);
      }
    } else if (distance == 1) {
      std::memset(op, *ref, len);
    } else {  // a run that repeats its own start, a few bytes long (or the exact tail)
      for (std::size_t k = 0; k < len; ++k) {
        op[k] = ref[k];
      }
    }
    op += len;
    return true;
  };
  for (;;) {
    const std::size_t ready = input.ready.load(std::memory_order_acquire);
    const std::uint8_t* const fast_end = in + ready;
    while (fast_end - ip >= 34 && out_end - op >= 288) {
      const std::size_t ctrl = *ip++;
      if (ctrl < 32) {  // a literal run of ctrl + 1 bytes
        std::memcpy(op, ip, 16);
        std::memcpy(op + 16, ip + 16, 16);
        ip += ctrl + 1;
        op += ctrl + 1;
        continue;
      }
      if (!copy_reference(ctrl, false)) {
        return false;
      }
    }
    if (ready == in_size) {
      break;
    }
    if (input.failed.load(std::memory_order_acquire)) {
      return false;
    }
    std::this_thread::yield();  // wait for more input
  }
  // The tail: exact copies, every bound checked.
  while (ip < in_end) {
    const std::size_t ctrl = *ip++;
    if (ctrl < 32) {
      const std::size_t len = ctrl + 1;
      if (static_cast<std::size_t>(in_end - ip) < len || static_cast<std::size_t>(out_end - op) < len) {
        return false;
      }
      std::memcpy(op, ip, len);
      ip += len;
      op += len;
      continue;
    }
    if (!copy_reference(ctrl, true)) {
      return false;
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
  // Left uninitialised (and so untouched until written: huge pages can still be asked for). One
  // thread reads the LZF block in 4 MiB pieces while this one decodes what has arrived.
  std::unique_ptr<std::uint8_t[]> lzf(new std::uint8_t[compressed]);
  grid::detail::prefer_huge_pages(lzf.get(), compressed);
  const std::size_t plain_size = record * h.points;
  std::unique_ptr<std::uint8_t[]> plain(new std::uint8_t[plain_size]);
  grid::detail::prefer_huge_pages(plain.get(), plain_size);
  LzfInput input;
  std::atomic<bool> stop{false};
  std::thread reader([&] {
    constexpr std::size_t kPiece = std::size_t{4} << 20;
    for (std::size_t at = 0; at < compressed && !stop.load(std::memory_order_relaxed); at += kPiece) {
      const std::size_t n = std::min<std::size_t>(kPiece, compressed - at);
      if (!detail::read_range(file.fd, h.data_offset + 8 + at, lzf.get() + at, n)) {
        input.failed.store(true, std::memory_order_release);
        return;
      }
      input.ready.store(at + n, std::memory_order_release);
    }
  });
  const bool decoded = lzf_decompress(lzf.get(), compressed, plain.get(), plain_size, input);
  stop.store(true);
  reader.join();
  if (input.failed.load()) {
    return detail::io_error(path, "read failed");
  }
  if (!decoded) {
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
  grid::detail::prefer_huge_pages(cloud.points.data(), cloud.points.size() * sizeof(Eigen::Vector3f));
  std::size_t kept = 0;
  std::uint64_t k0 = 0;
  auto point_at = [&](std::uint64_t k, double* v) {
    for (int c = 0; c < 3; ++c) {
      v[c] = read_value(start[c] + k * step[c], size[c]);
    }
    return std::isfinite(v[0]) && std::isfinite(v[1]) && std::isfinite(v[2]);
  };
  // The common case on both cores: the first point finite (it sets the offset), then every point
  // finite, each stored at its own index. A non-finite one anywhere: the loop below decides.
  double first_v[3];
  if (h.points > 1 && point_at(0, first_v)) {
    PointCloud first;
    if (Status st = detail::add_point(first, first_v, 0, options.skip_invalid_points, organised, path); !st) {
      return st.error();
    }
    cloud.offset_m = first.offset_m;
    cloud.points[0] = first.points[0];
    constexpr std::uint64_t kBlock = 8192;
    const auto blocks = static_cast<int>((h.points - 1 + kBlock - 1) / kBlock);
    std::atomic<bool> all_finite{true};
    grid::detail::parallel_rows(blocks, [&](int b0, int b1) {
      const std::uint64_t end = std::min<std::uint64_t>(h.points, 1 + b1 * kBlock);
      for (std::uint64_t k = 1 + b0 * kBlock; k < end; ++k) {
        double v[3];
        if (!point_at(k, v)) {
          all_finite.store(false, std::memory_order_relaxed);
          return;
        }
        cloud.points[k] = (Eigen::Vector3d(v[0], v[1], v[2]) - cloud.offset_m).cast<float>();
      }
    });
    kept = all_finite.load() ? h.points : 1;  // not all finite: the loop below from point 1
    k0 = kept;
  }
  for (std::uint64_t k = k0; k < h.points; ++k) {
    double v[3];
    const bool finite = point_at(k, v);
    if (kept > 0 && finite) {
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

}  // namespace

// PCD is read by hand after the strict header check (PCL's reader crashed on fuzzed data that
// passed every header check, fuzz_pcd); PCL still writes PCD files.
Expected<PointCloud> read_pcd(const std::string& path, const LoadOptions& options) {
  if (!detail::file_exists(path)) {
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

}  // namespace ridgeline::terrain
