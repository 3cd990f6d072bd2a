#pragma once
// Small helpers shared by the terrain loaders (private to ridgeline::terrain).

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <istream>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "ridgeline/grid/Expected.hpp"
#include "ridgeline/grid/Format.hpp"
#include "ridgeline/grid/Progress.hpp"
#include "ridgeline/terrain/PointCloud.hpp"

namespace ridgeline::terrain::detail {

inline std::string lower_extension(const std::string& path) {
  const auto slash = path.find_last_of("/\\");
  const auto dot = path.find_last_of('.');
  if (dot == std::string::npos || (slash != std::string::npos && dot < slash)) {
    return "";
  }
  std::string ext = path.substr(dot + 1);
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  return ext;
}

inline Error io_error(const std::string& path, const std::string& what) {
  return Error{ErrorCode::kIo, path + ": " + what};
}
inline Error parse_error(const std::string& path, const std::string& what) {
  return Error{ErrorCode::kParse, path + ": " + what};
}
//! Whether `path` opens for reading (errno tells why not).
inline bool file_exists(const std::string& path) {
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (f == nullptr) {
    return false;
  }
  std::fclose(f);
  return true;
}

inline Error cancelled(const std::string& path) { return Error{ErrorCode::kCancelled, path + ": cancelled"}; }

//! Reads a whole file; an Error names it when it cannot be opened or read.
inline Expected<std::vector<char>> read_whole_file(const std::string& path) {
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (f == nullptr) {
    return io_error(path, std::strerror(errno));
  }
  std::vector<char> data;
  if (std::fseek(f, 0, SEEK_END) == 0) {
    const long size = std::ftell(f);
    if (size > 0) {
      data.resize(static_cast<std::size_t>(size));
    }
    std::fseek(f, 0, SEEK_SET);
  }
  const std::size_t got = data.empty() ? 0 : std::fread(data.data(), 1, data.size(), f);
  const bool failed = std::ferror(f) != 0;
  std::fclose(f);
  if (failed || got != data.size()) {
    return io_error(path, "read failed");
  }
  return data;
}

//! A property of a PLY element: `type` is the scalar type, or the item type of a list.
struct PlyProperty {
  std::string name;
  std::string type;
  bool list{false};
  std::string count_type;  //!< the type of a list's length
};

//! An element of a PLY header, with its properties in the order of the records.
struct PlyElement {
  std::string name;
  std::uint64_t count{0};
  std::vector<PlyProperty> properties;
};

//! A PLY header as check_ply_header read it.
struct PlyHeader {
  std::string format;  //!< ascii, binary_little_endian or binary_big_endian
  std::vector<PlyElement> elements;
  bool has_obj_info{false};
  std::uint64_t body_offset{0};  //!< the byte after the end_header line
};

/**
 * Checks a PLY header line by line before PCL or assimp parse the file (PCL allocates each
 * element before reading it; assimp 5.2 loops forever on some malformed headers, found by
 * fuzz_ply and fuzz_mesh): `ply`, a `format` line (ascii, binary_little_endian or
 * binary_big_endian 1.0), then only comment, obj_info, element NAME COUNT, property TYPE NAME and
 * property list TYPE TYPE NAME lines up to end_header, with known types, every property after an
 * element, and at most max_vertices vertices (kLimitExceeded, Error::limit "max_points"). Errors
 * name the file and the line and say what was expected. When `header` is given, it receives the
 * header that passed.
 */
Status check_ply_header(const std::string& path, std::size_t max_vertices, PlyHeader* header = nullptr);

//! The Error of a cloud's point k that has a NaN or inf coordinate.
inline Error non_finite_error(const std::string& path, std::uint64_t k) {
  return parse_error(path, "point " + std::to_string(k) + " has a coordinate that is not finite (NaN or inf)");
}

/**
 * Appends the point v (x, y, z in the map frame) to `cloud`. A point with a NaN or inf coordinate
 * is dropped with skip_invalid, and a NaN one in an organised cloud (where NaN marks "no return");
 * otherwise it is an Error naming point k.
 */
inline Status add_point(PointCloud& cloud, const double* v, std::uint64_t k, bool skip_invalid, bool organised,
                        const std::string& path) {
  if (!std::isfinite(v[0]) || !std::isfinite(v[1]) || !std::isfinite(v[2])) {
    const bool is_nan = std::isnan(v[0]) || std::isnan(v[1]) || std::isnan(v[2]);
    if (skip_invalid || (organised && is_nan)) {
      return {};
    }
    return non_finite_error(path, k);
  }
  cloud.add_map_point(Eigen::Vector3d(v[0], v[1], v[2]));
  return {};
}

/**
 * Reads a text stream line by line with a bound on each line and on the whole input, so that a
 * FIFO, /dev/zero or a file with no line breaks cannot exhaust memory or loop forever. next()
 * gives the next line without its '\n' (and '\r'); false at the end, or when a line is longer
 * than `max_line` or the input longer than `max_bytes`: then error() says which, naming the file
 * and the line (kLimitExceeded, Error::limit "max_file_bytes" for the whole input).
 */
class LineReader {
 public:
  LineReader(std::istream& in, std::string path, std::size_t max_line, std::size_t max_bytes)
      : in_(*in.rdbuf()), path_(std::move(path)), max_line_(max_line), max_bytes_(max_bytes) {}
  bool next(std::string& line) {
    line.clear();
    if (failed_) {
      return false;
    }
    bool any = false;
    for (int c = in_.sbumpc(); c != std::char_traits<char>::eof(); c = in_.sbumpc()) {
      any = true;
      if (++bytes_ > max_bytes_) {
        failed_ = true;
        error_ = Error{ErrorCode::kLimitExceeded,
                       path_ + ": more than the limit of " + std::to_string(max_bytes_) + " bytes", "max_file_bytes"};
        return false;
      }
      if (c == '\n') {
        break;
      }
      if (line.size() >= max_line_) {
        failed_ = true;
        error_ = parse_error(path_, "line " + std::to_string(line_no_ + 1) + ": longer than " +
                                        std::to_string(max_line_) + " characters");
        return false;
      }
      line.push_back(static_cast<char>(c));
    }
    if (!any) {
      return false;
    }
    ++line_no_;
    if (!line.empty() && line.back() == '\r') {
      line.pop_back();
    }
    return true;
  }
  //! Set when next() stopped on a bound rather than at the end.
  const std::optional<Error>& error() const { return error_; }
  std::size_t line_no() const { return line_no_; }
  //! Raises the line bound, e.g. once a header gave the row length.
  void set_max_line(std::size_t max_line) { max_line_ = max_line; }

 private:
  std::streambuf& in_;
  std::string path_;
  std::size_t max_line_;
  std::size_t max_bytes_;
  std::size_t bytes_{0};
  std::size_t line_no_{0};
  bool failed_{false};
  std::optional<Error> error_;
};

//! Calls a progress callback at most every 1/256 of the work; false when the user cancelled.
class ProgressTicker {
 public:
  ProgressTicker(const grid::ProgressCallback& cb, const char* stage, std::size_t total)
      : cb_(cb), stage_(stage), total_(total), step_(std::max<std::size_t>(total / 256, 1)), next_(step_) {}
  bool tick(std::size_t done) {
    if (!cb_ || done < next_) {
      return true;
    }
    next_ = done + step_;
    return cb_(stage_, total_ == 0 ? 1.0 : static_cast<double>(done) / static_cast<double>(total_));
  }
  bool finish() { return !cb_ || cb_(stage_, 1.0); }

 private:
  const grid::ProgressCallback& cb_;
  const char* stage_;
  std::size_t total_;
  std::size_t step_;
  std::size_t next_;
};

}  // namespace ridgeline::terrain::detail
