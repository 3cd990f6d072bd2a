// XYZ text clouds, parsed by hand (std::from_chars) because they are often large.
#include <sys/stat.h>

#include <atomic>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <memory>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "BlockReader.hpp"
#include "IoUtil.hpp"
#include "ridgeline/grid/AtomicFile.hpp"
#include "ridgeline/terrain/TerrainIo.hpp"

namespace ridgeline::terrain {
namespace {

bool is_separator(char c) { return c == ' ' || c == '\t' || c == ',' || c == ';' || c == '\r'; }

// The numbers of one line from q (past its leading separators, not a comment) to eol: up to three
// in v; `bad` with where when a word is not a number.
struct LineValues {
  double v[3];
  int got{0};
  bool bad{false};
  const char* bad_at{nullptr};
  const char* bad_end{nullptr};  //!< the end of the line (set by scan_lines)
};
LineValues parse_values(const char* q, const char* eol) {
  LineValues r;
  r.bad_at = q;
  while (r.got < 3 && q < eol) {
    if (*q == '+') {
      ++q;
    }
    const auto res = std::from_chars(q, eol, r.v[r.got]);
    if (res.ec != std::errc() || (res.ptr < eol && !is_separator(*res.ptr) && *res.ptr != '#')) {
      r.bad = true;
      r.bad_at = q;
      break;
    }
    ++r.got;
    q = res.ptr;
    while (q < eol && is_separator(*q)) {
      ++q;
    }
    if (q < eol && *q == '#') {
      break;
    }
  }
  return r;
}

// Where scan_lines stopped: at the end, by on_point or tick, or at a line that read_xyz reports
// (`values` then says what it held; a number was bad, fewer than three, or one not finite).
struct ScanEnd {
  enum Kind { kEnd, kStopped, kProblem } kind{kEnd};
  std::size_t line{0};  //!< the line it stopped at, counted from the scan's first (1)
  LineValues values;
};

// The points of the whole lines in [p, end), given to on_point(v) (false from it stops the scan),
// as read_xyz reads them; a problem at the first line read_xyz would report (a bad number, fewer
// than three, a coordinate not finite without skip_invalid), or at a bad first content line when
// it may not be a column header (header_allowed false). tick(p, line) after each line may stop it.
template <class OnPoint, class Tick>
ScanEnd scan_lines(const char* p, const char* end, bool header_allowed, bool skip_invalid, const OnPoint& on_point,
                   const Tick& tick) {
  bool first_content_line = true;
  ScanEnd e;
  for (e.line = 1; p < end; ++e.line) {
    const char* eol = static_cast<const char*>(std::memchr(p, '\n', static_cast<std::size_t>(end - p)));
    if (eol == nullptr) {
      eol = end;
    }
    const char* q = p;
    while (q < eol && is_separator(q[0])) {
      ++q;
    }
    if (q < eol && q[0] != '#') {
      e.values = parse_values(q, eol);
      const LineValues& r = e.values;
      if (r.bad && first_content_line && r.got == 0 && header_allowed) {
        // A column header such as "x y z" or "X,Y,Z,intensity".
      } else if (r.bad || r.got < 3) {
        e.kind = ScanEnd::kProblem;
        e.values.bad_end = eol;
        return e;
      } else if (!std::isfinite(r.v[0]) || !std::isfinite(r.v[1]) || !std::isfinite(r.v[2])) {
        if (!skip_invalid) {
          e.kind = ScanEnd::kProblem;
          return e;
        }
      } else if (!on_point(r.v)) {
        e.kind = ScanEnd::kStopped;
        return e;
      }
      first_content_line = false;
    }
    p = eol + 1;
    if (!tick(p, e.line)) {
      e.kind = ScanEnd::kStopped;
      return e;
    }
  }
  e.kind = ScanEnd::kEnd;
  return e;
}

// The text of a regular file in one buffer on huge pages (one pread); nullopt for anything else.
struct Text {
  std::unique_ptr<char[]> data;
  std::size_t size{0};
};
std::optional<Text> read_regular_file(const std::string& path) {
  detail::Fd file{::open(path.c_str(), O_RDONLY | O_CLOEXEC)};
  struct stat st {};
  if (file.fd < 0 || ::fstat(file.fd, &st) != 0 || !S_ISREG(st.st_mode) || st.st_size <= 0) {
    return std::nullopt;
  }
  Text t;
  t.size = static_cast<std::size_t>(st.st_size);
  t.data.reset(new char[t.size]);
  grid::detail::prefer_huge_pages(t.data.get(), t.size);
  if (!detail::read_range(file.fd, 0, reinterpret_cast<std::uint8_t*>(t.data.get()), t.size)) {
    return std::nullopt;
  }
  return t;
}

// The parallel read of a large file: the text split at line breaks between the cores, each part
// scanned into points relative to the offset of the file's first point (as add_map_point does).
// nullopt when any part meets what read_xyz reports (the caller then reads the file line by line
// for its exact error) or the points exceed the limit; Error kCancelled when progress says so.
std::optional<Expected<PointCloud>> read_xyz_parallel(const std::string& path, const char* begin, const char* end,
                                                      const LoadOptions& options) {
  // The offset: the first point of the file.
  Eigen::Vector3d first(NAN, NAN, NAN);
  const ScanEnd head = scan_lines(
      begin, end, true, options.skip_invalid_points,
      [&](const double* v) {
        first = Eigen::Vector3d(v[0], v[1], v[2]);
        return false;
      },
      [](const char*, std::size_t) { return true; });
  if (head.kind != ScanEnd::kStopped) {
    return std::nullopt;
  }
  PointCloud cloud;
  cloud.offset_m = float_origin_for(first);
  const std::size_t parts = std::max(1U, std::min(8U, std::thread::hardware_concurrency()));
  std::vector<const char*> cut(parts + 1, end);
  cut[0] = begin;
  for (std::size_t k = 1; k < parts; ++k) {
    const char* at = begin + static_cast<std::size_t>(end - begin) * k / parts;
    at = std::max(at, cut[k - 1]);
    const char* nl = static_cast<const char*>(std::memchr(at, '\n', static_cast<std::size_t>(end - at)));
    cut[k] = nl == nullptr ? end : nl + 1;
  }
  std::vector<std::vector<Eigen::Vector3f>> points(parts);
  std::vector<ScanEnd::Kind> result(parts, ScanEnd::kEnd);
  std::atomic<bool> stop{false};
  detail::ProgressTicker ticker(options.progress, "read", static_cast<std::size_t>(cut[1] - begin));
  auto scan = [&](std::size_t k) {
    auto& out = points[k];
    const std::size_t cap = static_cast<std::size_t>(cut[k + 1] - cut[k]) / 20 + 16;
    out.reserve(cap);
    grid::detail::prefer_huge_pages(out.data(), cap * sizeof(Eigen::Vector3f));
    const Eigen::Vector3d origin = cloud.offset_m;
    bool over = false;
    result[k] = scan_lines(
                    cut[k], cut[k + 1], k == 0, options.skip_invalid_points,
                    [&](const double* v) {
                      if (out.size() >= options.max_points) {
                        over = true;  // the line-by-line read names the line
                        return false;
                      }
                      out.emplace_back((Eigen::Vector3d(v[0], v[1], v[2]) - origin).cast<float>());
                      return true;
                    },
                    [&](const char* p, std::size_t line) {
                      if ((line & 4095) != 0) {
                        return true;
                      }
                      if (k == 0 && !ticker.tick(static_cast<std::size_t>(p - begin))) {
                        stop.store(true);
                      }
                      return !stop.load(std::memory_order_relaxed);
                    })
                    .kind;
    if (over) {
      result[k] = ScanEnd::kProblem;
    }
    if (result[k] == ScanEnd::kProblem) {
      stop.store(true);
    }
  };
  std::vector<std::thread> pool;
  for (std::size_t k = 1; k < parts; ++k) {
    pool.emplace_back(scan, k);
  }
  scan(0);
  for (auto& t : pool) {
    t.join();
  }
  std::size_t total = 0;
  for (std::size_t k = 0; k < parts; ++k) {
    if (result[k] == ScanEnd::kProblem) {
      return std::nullopt;
    }
    total += points[k].size();
  }
  if (stop.load()) {
    return Expected<PointCloud>(detail::cancelled(path));
  }
  if (total > options.max_points) {
    return std::nullopt;
  }
  cloud.points.reserve(total);
  grid::detail::prefer_huge_pages(cloud.points.data(), total * sizeof(Eigen::Vector3f));
  for (std::size_t k = 0; k < parts; ++k) {
    cloud.points.insert(cloud.points.end(), points[k].begin(), points[k].end());
    points[k] = std::vector<Eigen::Vector3f>();
  }
  ticker.finish();
  return Expected<PointCloud>(std::move(cloud));
}

}  // namespace

Expected<PointCloud> read_xyz(const std::string& path, const LoadOptions& options) {
  if (Status s = check_file_size(path, options.max_file_bytes); !s) {
    return s.error();
  }
  // Large regular files: read in one piece and parsed on every core.
  constexpr std::size_t kParallelBytes = std::size_t{8} << 20;
  std::optional<Text> whole = read_regular_file(path);
  if (whole && whole->size >= kParallelBytes) {
    if (auto cloud = read_xyz_parallel(path, whole->data.get(), whole->data.get() + whole->size, options)) {
      return std::move(*cloud);
    }
  }
  std::vector<char> small;
  if (!whole) {
    auto data = detail::read_whole_file(path);
    if (!data) {
      return data.error();
    }
    small = std::move(*data);
  }
  const char* const begin = whole ? whole->data.get() : small.data();
  const std::size_t size = whole ? whole->size : small.size();
  PointCloud cloud;
  cloud.points.reserve(std::min<std::size_t>(size / 24 + 1, options.max_points));
  detail::ProgressTicker ticker(options.progress, "read", size);
  bool over = false;
  bool cancel = false;
  const ScanEnd e = scan_lines(
      begin, begin + size, true, options.skip_invalid_points,
      [&](const double* v) {
        if (cloud.points.size() >= options.max_points) {
          over = true;
          return false;
        }
        cloud.add_map_point(Eigen::Vector3d(v[0], v[1], v[2]));
        return true;
      },
      [&](const char* p, std::size_t) {
        cancel = !ticker.tick(static_cast<std::size_t>(p - begin));
        return !cancel;
      });
  const std::string at_line = "line " + std::to_string(e.line) + ": ";
  const LineValues& r = e.values;
  if (e.kind == ScanEnd::kProblem && r.bad) {
    const auto len = std::min<std::ptrdiff_t>(r.bad_end - r.bad_at, 20);
    return detail::parse_error(
        path, at_line + "expected a number, found '" + std::string(r.bad_at, static_cast<std::size_t>(len)) + "'");
  }
  if (e.kind == ScanEnd::kProblem && r.got < 3) {
    return detail::parse_error(path, at_line + "expected x y z, found " + std::to_string(r.got) + " column(s)");
  }
  if (e.kind == ScanEnd::kProblem) {
    return detail::parse_error(path, at_line + "coordinate is not finite (NaN or inf)");
  }
  if (over) {
    return Error{ErrorCode::kLimitExceeded,
                 path + ": " + at_line + "more than the limit of " + std::to_string(options.max_points) + " points",
                 "max_points"};
  }
  if (cancel) {
    return detail::cancelled(path);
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
