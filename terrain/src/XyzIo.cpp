// XYZ text clouds, parsed by hand (std::from_chars) because they are often large.
#include <charconv>
#include <cmath>
#include <cstdio>
#include <string>

#include "IoUtil.hpp"
#include "ridgeline/terrain/AtomicFile.hpp"
#include "ridgeline/terrain/TerrainIo.hpp"

namespace ridgeline::terrain {
namespace {

bool is_separator(char c) { return c == ' ' || c == '\t' || c == ',' || c == ';' || c == '\r'; }

}  // namespace

Expected<PointCloud> read_xyz(const std::string& path, const LoadOptions& options) {
  if (Status s = check_file_size(path, options.max_file_bytes); !s) {
    return s.error();
  }
  auto data = detail::read_whole_file(path);
  if (!data) {
    return data.error();
  }
  const std::vector<char>& text = *data;
  PointCloud cloud;
  cloud.points.reserve(std::min<std::size_t>(text.size() / 24 + 1, options.max_points));
  detail::ProgressTicker ticker(options.progress, "read", text.size());
  const char* const begin = text.data();
  const char* const end = begin + text.size();
  const char* p = begin;
  std::size_t line_no = 0;
  bool first_content_line = true;
  while (p < end) {
    ++line_no;
    const char* eol = static_cast<const char*>(std::memchr(p, '\n', static_cast<std::size_t>(end - p)));
    if (eol == nullptr) {
      eol = end;
    }
    const char* q = p;
    while (q < eol && is_separator(q[0])) {
      ++q;
    }
    if (q < eol && q[0] != '#') {
      double v[3];
      int got = 0;
      bool bad_number = false;
      const char* bad_at = q;
      while (got < 3 && q < eol) {
        if (*q == '+') {
          ++q;
        }
        const auto r = std::from_chars(q, eol, v[got]);
        if (r.ec != std::errc() || (r.ptr < eol && !is_separator(*r.ptr) && *r.ptr != '#')) {
          bad_number = true;
          bad_at = q;
          break;
        }
        ++got;
        q = r.ptr;
        while (q < eol && is_separator(*q)) {
          ++q;
        }
        if (q < eol && *q == '#') {
          break;
        }
      }
      if (bad_number && first_content_line && got == 0) {
        // A column header such as "x y z" or "X,Y,Z,intensity".
      } else if (bad_number || got < 3) {
        if (bad_number) {
          const auto len = std::min<std::ptrdiff_t>(eol - bad_at, 20);
          return detail::parse_error(path, "line " + std::to_string(line_no) + ": expected a number, found '" +
                                               std::string(bad_at, static_cast<std::size_t>(len)) + "'");
        }
        return detail::parse_error(
            path, "line " + std::to_string(line_no) + ": expected x y z, found " + std::to_string(got) + " column(s)");
      } else if (!std::isfinite(v[0]) || !std::isfinite(v[1]) || !std::isfinite(v[2])) {
        if (!options.skip_invalid_points) {
          return detail::parse_error(path,
                                     "line " + std::to_string(line_no) + ": coordinate is not finite (NaN or inf)");
        }
      } else {
        if (cloud.points.size() >= options.max_points) {
          return Error{ErrorCode::kLimitExceeded,
                       path + ": line " + std::to_string(line_no) + ": more than the limit of " +
                           std::to_string(options.max_points) + " points",
                       "max_points"};
        }
        cloud.add_map_point(Eigen::Vector3d(v[0], v[1], v[2]));
      }
      first_content_line = false;
    }
    p = eol + 1;
    if (!ticker.tick(static_cast<std::size_t>(p - begin))) {
      return detail::cancelled(path);
    }
  }
  if (cloud.points.empty()) {
    return detail::parse_error(path, "no points");
  }
  ticker.finish();
  return cloud;
}

Status write_xyz(const std::string& path, const PointCloud& cloud) {
  AtomicFile file(path);
  std::FILE* f = std::fopen(file.temp_path().c_str(), "w");
  if (f == nullptr) {
    return detail::io_error(path, std::string("cannot open for writing: ") + std::strerror(errno));
  }
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    const Eigen::Vector3d p = cloud.position(i);
    std::fprintf(f, "%.3f %.3f %.3f\n", p.x(), p.y(), p.z());
  }
  const bool ok = std::ferror(f) == 0;
  if (std::fclose(f) != 0 || !ok) {
    return detail::io_error(path, "write failed");
  }
  return file.commit();
}

}  // namespace ridgeline::terrain
