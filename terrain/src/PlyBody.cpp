// Binary PLY vertices read by ridgeline itself: the header is checked already and the records up
// to the end of the vertex element have a fixed size, so x, y and z are read from large blocks
// straight into the cloud (PCL's reader parsed property by property, behind a pipe).
#include "PlyBody.hpp"

#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <set>

#include "ridgeline/grid/detail/LayerMemory.hpp"

namespace ridgeline::terrain::detail {
namespace {

std::uint64_t type_size(const std::string& t) {
  if (t == "char" || t == "uchar" || t == "int8" || t == "uint8") {
    return 1;
  }
  if (t == "short" || t == "ushort" || t == "int16" || t == "uint16") {
    return 2;
  }
  return t == "double" || t == "float64" ? 8 : 4;
}

bool is_uchar(const std::string& t) { return t == "uchar" || t == "uint8"; }
bool is_float(const std::string& t) { return t == "float" || t == "float32" || t == "double" || t == "float64"; }

// PCL packs uchar colours into one float `rgb` (or uint `rgba`) field, written when blue is read:
// only red green blue in a row (optionally alpha next) keep its fields where the data go.
bool colours_as_pcl_expects(const std::vector<PlyProperty>& props) {
  static const char* const kColours[] = {"red",           "green",        "blue", "diffuse_red",
                                         "diffuse_green", "diffuse_blue", "alpha"};
  std::vector<std::string> seen;
  for (const auto& p : props) {
    if (is_uchar(p.type) && std::find(std::begin(kColours), std::end(kColours), p.name) != std::end(kColours)) {
      seen.push_back(p.name);
    } else if (!seen.empty() && seen.size() < 3) {
      return false;  // red, green and blue must follow one another
    }
  }
  const std::vector<std::string> plain = {"red", "green", "blue"};
  const std::vector<std::string> diffuse = {"diffuse_red", "diffuse_green", "diffuse_blue"};
  if (seen.size() == 4 && seen.back() == "alpha") {
    seen.pop_back();
  }
  return seen.empty() || seen == plain || seen == diffuse;
}

template <class T>
T load(const std::uint8_t* p, bool swap) {
  T v;
  if (!swap) {
    std::memcpy(&v, p, sizeof v);
    return v;
  }
  std::uint8_t b[sizeof(T)];
  for (std::size_t i = 0; i < sizeof(T); ++i) {
    b[i] = p[sizeof(T) - 1 - i];
  }
  std::memcpy(&v, b, sizeof v);
  return v;
}

// The list lengths PCL's reader takes (see ply_body_layout).
bool is_pcl_list_count(const std::string& t) {
  return t == "uchar" || t == "uint8" || t == "ushort" || t == "uint16" || t == "uint" || t == "uint32";
}

std::uint64_t list_count(const std::uint8_t* p, std::uint64_t size, bool swap) {
  if (size == 1) {
    return *p;
  }
  return size == 2 ? load<std::uint16_t>(p, swap) : load<std::uint32_t>(p, swap);
}

constexpr bool kHostBigEndian = __BYTE_ORDER__ == __ORDER_BIG_ENDIAN__;

// Walks the elements after the vertices from `reader` to check that the file holds them.
Status check_after(const std::string& path, const PlyBodyLayout& layout, BlockReader& reader, std::uint64_t size) {
  const bool swap = layout.big_endian != kHostBigEndian;
  for (const auto& e : layout.after) {
    bool fixed = true;
    std::uint64_t record = 0;
    for (const auto& p : e.properties) {
      fixed = fixed && !p.list;
      record += type_size(p.type);
    }
    bool ok = true;
    if (fixed) {
      ok = reader.skip(e.count * record);
    }
    for (std::uint64_t k = 0; !fixed && ok && k < e.count; ++k) {
      for (const auto& p : e.properties) {
        if (!p.list) {
          ok = reader.skip(type_size(p.type));
        } else {
          const std::uint64_t count_size = type_size(p.count_type);
          const std::uint8_t* c = reader.next(count_size);
          ok = c != nullptr && reader.skip(list_count(c, count_size, swap) * type_size(p.type));
        }
        if (!ok) {
          break;
        }
      }
    }
    if (reader.failed()) {
      return io_error(path, std::strerror(errno));
    }
    if (!ok) {
      return parse_error(path, "truncated: the file (" + std::to_string(size) + " bytes) ends within element '" +
                                   e.name + "' (" + std::to_string(e.count) + " records after the vertices)");
    }
  }
  return {};
}

// The vertex loop: points out[i] from up to `count` records at `p`, relative to `origin`, while
// x, y and z are finite; returns how many it converted.
template <bool kSwap, class Tx, class Ty, class Tz>
std::size_t convert(const std::uint8_t* p, std::size_t count, const PlyBodyLayout& l, const Eigen::Vector3d& origin,
                    Eigen::Vector3f* out) {
  const std::size_t record = l.record_size;
  const std::size_t ox = l.xyz_offset[0];
  const std::size_t oy = l.xyz_offset[1];
  const std::size_t oz = l.xyz_offset[2];
  const double x0 = origin.x();
  const double y0 = origin.y();
  const double z0 = origin.z();
  for (std::size_t i = 0; i < count; ++i, p += record) {
    const double x = load<Tx>(p + ox, kSwap);
    const double y = load<Ty>(p + oy, kSwap);
    const double z = load<Tz>(p + oz, kSwap);
    if (!std::isfinite(x) || !std::isfinite(y) || !std::isfinite(z)) {
      return i;
    }
    // As PointCloud::add_map_point: (p - offset_m).cast<float>().
    out[i] = Eigen::Vector3f(static_cast<float>(x - x0), static_cast<float>(y - y0), static_cast<float>(z - z0));
  }
  return count;
}

using Convert = std::size_t (*)(const std::uint8_t*, std::size_t, const PlyBodyLayout&, const Eigen::Vector3d&,
                                Eigen::Vector3f*);

template <bool kSwap, class Tx, class Ty>
Convert convert_for(bool z_double) {
  return z_double ? &convert<kSwap, Tx, Ty, double> : &convert<kSwap, Tx, Ty, float>;
}
template <bool kSwap, class Tx>
Convert convert_for(bool y_double, bool z_double) {
  return y_double ? convert_for<kSwap, Tx, double>(z_double) : convert_for<kSwap, Tx, float>(z_double);
}
template <bool kSwap>
Convert convert_for(const bool* d) {
  return d[0] ? convert_for<kSwap, double>(d[1], d[2]) : convert_for<kSwap, float>(d[1], d[2]);
}

// x, y and z of one record, for the points convert stops at.
void read_xyz(const std::uint8_t* p, const PlyBodyLayout& l, bool swap, double* v) {
  for (int c = 0; c < 3; ++c) {
    v[c] = l.xyz_double[c] ? load<double>(p + l.xyz_offset[c], swap)
                           : static_cast<double>(load<float>(p + l.xyz_offset[c], swap));
  }
}

}  // namespace

std::optional<PlyBodyLayout> ply_body_layout(const PlyHeader& header) {
  if (header.format == "ascii" || header.has_obj_info) {
    return std::nullopt;
  }
  PlyBodyLayout layout;
  layout.big_endian = header.format == "binary_big_endian";
  layout.vertex_offset = header.body_offset;
  std::set<std::string> element_names;
  bool vertex_seen = false;
  for (const auto& e : header.elements) {
    std::set<std::string> names;
    for (const auto& p : e.properties) {
      if (!names.insert(p.name).second || (p.list && !is_pcl_list_count(p.count_type))) {
        return std::nullopt;  // PCL refuses both
      }
    }
    if (!element_names.insert(e.name).second || e.name == "camera" || e.name == "range_grid") {
      return std::nullopt;
    }
    if (vertex_seen) {
      layout.after.push_back(e);
      continue;
    }
    std::uint64_t record = 0;
    int found[3] = {-1, -1, -1};
    for (std::size_t i = 0; i < e.properties.size(); ++i) {
      const auto& p = e.properties[i];
      if (p.list) {
        return std::nullopt;  // records of no fixed size
      }
      for (int c = 0; c < 3 && e.name == "vertex"; ++c) {
        if (p.name == std::string(1, "xyz"[c]) && is_float(p.type)) {
          found[c] = static_cast<int>(i);
          layout.xyz_offset[c] = record;
          layout.xyz_double[c] = type_size(p.type) == 8;
        }
      }
      record += type_size(p.type);
    }
    if (e.name != "vertex") {
      layout.vertex_offset += e.count * record;
      continue;
    }
    if (found[0] < 0 || found[1] < 0 || found[2] < 0 || e.count == 0 || !colours_as_pcl_expects(e.properties)) {
      return std::nullopt;
    }
    vertex_seen = true;
    layout.vertex_count = e.count;
    layout.record_size = record;
  }
  if (!vertex_seen) {
    return std::nullopt;
  }
  return layout;
}

Expected<PointCloud> read_ply_body(const std::string& path, const PlyBodyLayout& layout, const LoadOptions& options) {
  Fd file{::open(path.c_str(), O_RDONLY | O_CLOEXEC)};
  struct stat st {};
  if (file.fd < 0 || ::fstat(file.fd, &st) != 0) {
    return io_error(path, std::strerror(errno));
  }
  const auto size = static_cast<std::uint64_t>(std::max<off_t>(st.st_size, 0));
  const std::uint64_t vertex_bytes = layout.vertex_count * layout.record_size;
  if (layout.vertex_offset > size || vertex_bytes > size - layout.vertex_offset) {
    return parse_error(path, "truncated: the header promises " + std::to_string(layout.vertex_count) + " vertices of " +
                                 std::to_string(layout.record_size) + " bytes (" + std::to_string(vertex_bytes) +
                                 " bytes from byte " + std::to_string(layout.vertex_offset) + "), the file holds " +
                                 std::to_string(size) + " bytes in all");
  }
  // PCL reads every element: a file that ends within the ones after the vertices fails there.
  constexpr std::size_t kBlock = std::size_t{1} << 20;
  if (!layout.after.empty()) {
    BlockReader after(file.fd, layout.vertex_offset + vertex_bytes, size, kBlock);
    if (Status s = check_after(path, layout, after, size); !s) {
      return s.error();
    }
  }
  const auto record = static_cast<std::size_t>(layout.record_size);
  const std::size_t per_block = std::max<std::size_t>(kBlock / std::max<std::size_t>(record, 1), 1);
  BlockReader reader(file.fd, layout.vertex_offset, layout.vertex_offset + vertex_bytes, per_block * record);
  const bool swap = layout.big_endian != kHostBigEndian;
  const Convert convert_records = swap ? convert_for<true>(layout.xyz_double) : convert_for<false>(layout.xyz_double);
  ProgressTicker ticker(options.progress, "read", static_cast<std::size_t>(layout.vertex_count));
  PointCloud cloud;
  // Room for every vertex (Eigen leaves it uninitialised), cut to the points kept at the end.
  cloud.points.resize(static_cast<std::size_t>(layout.vertex_count));
  // On a VM the page faults of a 10 M point cloud cost more than reading it.
  grid::detail::prefer_huge_pages(cloud.points.data(), cloud.points.size() * sizeof(Eigen::Vector3f));
  std::size_t kept = 0;
  for (std::uint64_t k = 0; k < layout.vertex_count;) {
    const auto n = static_cast<std::size_t>(std::min<std::uint64_t>(per_block, layout.vertex_count - k));
    const std::uint8_t* p = reader.next(n * record);
    if (p == nullptr) {
      return reader.failed() ? io_error(path, std::strerror(errno))
                             : parse_error(path, "truncated: the file ended within vertex " + std::to_string(k));
    }
    for (std::size_t i = 0; i < n;) {
      if (kept > 0) {
        const std::size_t done = convert_records(p + i * record, n - i, layout, cloud.offset_m, &cloud.points[kept]);
        i += done;
        kept += done;
        if (i == n) {
          break;
        }
      }
      // The first point of the cloud, or one that is not finite: the rules of add_point.
      double v[3];
      read_xyz(p + i * record, layout, swap, v);
      if (std::isfinite(v[0]) && std::isfinite(v[1]) && std::isfinite(v[2])) {
        const Eigen::Vector3d first(v[0], v[1], v[2]);
        cloud.offset_m = float_origin_for(first);
        cloud.points[kept++] = (first - cloud.offset_m).cast<float>();
      } else if (!options.skip_invalid_points &&
                 !(layout.drop_nan && (std::isnan(v[0]) || std::isnan(v[1]) || std::isnan(v[2])))) {
        return non_finite_error(path, k + i);
      }
      ++i;
    }
    k += n;
    if (!ticker.tick(static_cast<std::size_t>(k))) {
      return cancelled(path);
    }
  }
  cloud.points.resize(kept);
  if (cloud.points.empty()) {
    return parse_error(path, "no valid points");
  }
  return cloud;
}

}  // namespace ridgeline::terrain::detail
