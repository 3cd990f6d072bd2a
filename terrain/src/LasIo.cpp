// LAS 1.2-1.4 (ASPRS LAS Specification 1.4 R15), uncompressed, read and written by hand.
#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <map>
#include <string>
#include <vector>

#include "BlockReader.hpp"
#include "IoUtil.hpp"
#include "ridgeline/grid/AtomicFile.hpp"
#include "ridgeline/grid/Format.hpp"
#include "ridgeline/terrain/Georeference.hpp"
#include "ridgeline/terrain/TerrainIo.hpp"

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

// The CRS records of a file: the GeoKey directory (34735), its doubles (34736) and ASCII (34737),
// and OGC WKT (2112), all under the user id LASF_Projection (LAS 1.4 R15, sec. 2.5).
struct ProjectionRecords {
  std::vector<std::uint16_t> keys;
  std::vector<double> doubles;
  std::string ascii;
  std::string wkt;
  bool has_keys{false};
  bool has_wkt{false};
};

void take_record(ProjectionRecords& out, const char* user_id, int record_id, const unsigned char* body,
                 std::size_t length) {
  if (std::strncmp(user_id, "LASF_Projection", 16) != 0 &&
      !(record_id == 2112 && std::strncmp(user_id, "liblas", 16) == 0)) {
    return;
  }
  if (record_id == 34735) {
    out.has_keys = true;
    out.keys.resize(length / 2);
    std::memcpy(out.keys.data(), body, out.keys.size() * 2);
  } else if (record_id == 34736) {
    out.doubles.resize(length / 8);
    std::memcpy(out.doubles.data(), body, out.doubles.size() * 8);
  } else if (record_id == 34737) {
    out.ascii.assign(reinterpret_cast<const char*>(body), length);
  } else if (record_id == 2112 && !out.has_wkt) {
    out.has_wkt = true;
    out.wkt.assign(reinterpret_cast<const char*>(body), strnlen(reinterpret_cast<const char*>(body), length));
  }
}

// Reads the VLRs between the header and the points, and (LAS 1.4) the EVLRs after them. Records
// that do not fit are not an error (the points do not depend on them): a warning says where the
// reading stopped.
void read_projection_records(std::FILE* f, const std::string& path, const unsigned char* h, int minor,
                             std::uint64_t file_size, ProjectionRecords& out, std::vector<std::string>& warnings) {
  const auto header_size = get<std::uint16_t>(h + 94);
  const auto point_offset = get<std::uint32_t>(h + 96);
  const auto vlr_count = get<std::uint32_t>(h + 100);
  std::vector<unsigned char> area(point_offset - header_size);
  if (std::fseek(f, header_size, SEEK_SET) != 0 || std::fread(area.data(), 1, area.size(), f) != area.size()) {
    warnings.push_back(path + ": the variable length records cannot be read; the CRS stays unknown");
    return;
  }
  auto stop = [&](std::uint64_t byte, const std::string& what) {
    warnings.push_back(path + ": byte " + std::to_string(byte) + ": " + what +
                       "; the records from there on are ignored (a CRS among them stays unknown)");
  };
  std::size_t at = 0;
  for (std::uint32_t v = 0; v < vlr_count; ++v) {
    const std::size_t length = at + 54 <= area.size() ? get<std::uint16_t>(area.data() + at + 20) : 0;
    if (at + 54 + length > area.size()) {
      stop(header_size + at, "variable length record " + std::to_string(v) + " of " + std::to_string(vlr_count) +
                                 " runs into the point data");
      break;
    }
    char user_id[17] = {};
    std::memcpy(user_id, area.data() + at + 2, 16);
    take_record(out, user_id, get<std::uint16_t>(area.data() + at + 18), area.data() + at + 54, length);
    at += 54 + length;
  }
  if (minor < 4) {
    return;
  }
  std::uint64_t evlr_at = get<std::uint64_t>(h + 235);
  const auto evlr_count = get<std::uint32_t>(h + 243);
  for (std::uint32_t v = 0; v < evlr_count && evlr_at != 0; ++v) {
    unsigned char eh[60];
    if (evlr_at + 60 > file_size || std::fseek(f, static_cast<long>(evlr_at), SEEK_SET) != 0 ||
        std::fread(eh, 1, 60, f) != 60) {
      stop(evlr_at, "extended variable length record " + std::to_string(v) + " is truncated");
      return;
    }
    char user_id[17] = {};
    std::memcpy(user_id, eh + 2, 16);
    const int record_id = get<std::uint16_t>(eh + 18);
    const auto length = get<std::uint64_t>(eh + 20);
    if (length > file_size - evlr_at - 60) {
      stop(evlr_at, "extended variable length record " + std::to_string(v) + " (" + std::to_string(length) +
                        " bytes) runs past the end of the file");
      return;
    }
    // Only the CRS records are read (the others, e.g. waveforms, may be large).
    constexpr std::uint64_t kMaxCrsRecord = 1 << 20;
    if ((record_id == 2112 || (record_id >= 34735 && record_id <= 34737)) && length <= kMaxCrsRecord) {
      std::vector<unsigned char> body(length);
      if (std::fread(body.data(), 1, body.size(), f) != body.size()) {
        stop(evlr_at + 60, "truncated CRS record");
        return;
      }
      take_record(out, user_id, record_id, body.data(), body.size());
    }
    evlr_at += 60 + length;
  }
}

// Metres per unit of an EPSG linear unit code (GeoTIFF 1.1, 7.1.4), 0 when not one of these.
double metres_per_unit_code(int code) {
  switch (code) {
    case 9001:
      return 1.0;
    case 9002:
      return 0.3048;
    case 9003:
      return 1200.0 / 3937.0;
    default:
      return 0.0;
  }
}

// The CRS of the GeoKey directory (GeoTIFF 1.1): EPSG codes and units; `why` when it cannot tell.
grid::Crs crs_from_geokeys(const ProjectionRecords& r, std::string& why) {
  const auto& k = r.keys;
  if (k.size() < 4 || k[0] != 1 || k.size() < 4 + 4 * static_cast<std::size_t>(k[3])) {
    why = "the GeoKey directory (LASF_Projection 34735) is malformed";
    return {};
  }
  std::map<int, int> value;  // keys stored in place (TIFFTagLocation 0)
  for (std::size_t i = 0; i < k[3]; ++i) {
    const std::uint16_t* e = k.data() + 4 + 4 * i;
    if (e[1] == 0) {
      value[e[0]] = e[3];
    }
  }
  auto key = [&](int id) { return value.count(id) != 0 ? value[id] : 0; };
  constexpr int kUserDefined = 32767;
  const int model = key(1024);  // GTModelTypeGeoKey: 1 projected, 2 geographic, 3 geocentric
  const int pcs = key(3072);    // ProjectedCSTypeGeoKey
  const int gcs = key(2048);    // GeographicTypeGeoKey
  int code = 0;
  if (pcs > 0 && pcs != kUserDefined) {
    code = pcs;
  } else if (model == 1 || pcs == kUserDefined) {
    why = pcs == kUserDefined ? "the projection is user-defined (ProjectedCSTypeGeoKey 32767)"
                              : "the GeoKeys declare a projected CRS without ProjectedCSTypeGeoKey";
    return {};
  } else if (gcs > 0 && gcs != kUserDefined) {
    code = gcs;
  } else {
    why = gcs == kUserDefined ? "the geographic CRS is user-defined (GeographicTypeGeoKey 32767)"
                              : "the GeoKeys name neither a projected nor a geographic CRS";
    return {};
  }
  auto crs = crs_from_epsg(code);
  if (!crs) {
    why = "the GeoKeys name " + crs.error().message;
    return {};
  }
  if (const int unit = key(3076); unit != 0 && !crs->geographic) {
    const double m = metres_per_unit_code(unit);
    if (m > 0.0 && std::abs(m - crs->linear_unit_m) > 1e-9) {
      why = "ProjLinearUnitsGeoKey " + std::to_string(unit) + " contradicts the unit of EPSG:" + std::to_string(code) +
            " (" + crs->linear_unit + "); the EPSG definition is taken";
    }
  }
  if (const int vunit = key(4099); vunit != 0) {
    const double m = metres_per_unit_code(vunit);
    if (m > 0.0) {
      crs->vertical_unit_m = m;
    } else {
      why = "VerticalUnitsGeoKey " + std::to_string(vunit) + " is not a unit known here (9001-9003); z taken as metres";
    }
  } else if (const int vcs = key(4096); vcs > 0 && vcs != kUserDefined) {
    if (auto vertical = crs_from_epsg(vcs)) {
      crs->vertical_unit_m = vertical->vertical_unit_m;
    }
  }
  return *crs;
}

// The vertical unit of a VERTCS nested in a WKT1 PROJCS, as liblas writes it (GDAL drops such a
// VERTCS): its UNIT's factor, or its name when the factor is 1 but the name says feet. 0: none.
double nested_vertical_unit_m(const std::string& wkt) {
  const std::size_t vert = wkt.find("VERTCS[");
  const std::size_t unit = vert == std::string::npos ? vert : wkt.find("UNIT[\"", vert);
  if (unit == std::string::npos) {
    return 0.0;
  }
  const std::size_t name_end = wkt.find('"', unit + 6);
  if (name_end == std::string::npos || name_end + 1 >= wkt.size() || wkt[name_end + 1] != ',') {
    return 0.0;
  }
  std::string name = wkt.substr(unit + 6, name_end - unit - 6);
  for (char& c : name) {
    c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  }
  const double factor = std::strtod(wkt.c_str() + name_end + 2, nullptr);
  if (factor > 0.0 && std::abs(factor - 1.0) > 1e-12) {
    return factor;
  }
  if (name.find("foot") != std::string::npos || name.find("feet") != std::string::npos) {
    return name.find("us") != std::string::npos ? 1200.0 / 3937.0 : 0.3048;
  }
  return factor > 0.0 ? 1.0 : 0.0;
}

// The file's CRS from its records (see read_las); warnings say what could not be read.
grid::Crs crs_of_records(const ProjectionRecords& r, bool wkt_flag, const std::string& path,
                         std::vector<std::string>& warnings) {
  std::string why;
  grid::Crs crs;
  const bool wkt_is_text = std::all_of(r.wkt.begin(), r.wkt.end(), [](char c) {
    return std::isprint(static_cast<unsigned char>(c)) || std::isspace(static_cast<unsigned char>(c));
  });
  if (r.has_wkt && !wkt_is_text && (wkt_flag || !r.has_keys)) {
    why = "its WKT record (2112) is not text";
  } else if (r.has_wkt && (wkt_flag || !r.has_keys)) {
    auto parsed = crs_from_wkt(r.wkt);
    if (parsed) {
      crs = *parsed;
    } else {
      why = "its WKT record (2112) does not parse: " + parsed.error().message;
    }
  } else if (r.has_keys) {
    crs = crs_from_geokeys(r, why);
    if (!crs.known() && r.has_wkt && wkt_is_text) {
      if (auto parsed = crs_from_wkt(r.wkt)) {
        crs = *parsed;
        why.clear();
      }
    }
  }
  if (!why.empty()) {
    warnings.push_back(path + ": " + (crs.known() ? why : "the CRS stays unknown: " + why));
  }
  if (crs.known() && r.has_wkt && crs.vertical_unit_m == 1.0 && crs.wkt.find("VERT") == std::string::npos) {
    if (const double v = nested_vertical_unit_m(r.wkt); v > 0.0) {
      crs.vertical_unit_m = v;
      if (v != 1.0) {
        warnings.push_back(path +
                           ": the WKT's vertical CS is nested in its PROJCS (as liblas writes it); z is taken as " +
                           std::to_string(v) + " m per unit from it");
      }
      return crs;
    }
  }
  bool vertical_key = false;
  for (std::size_t i = 4; i + 3 < r.keys.size(); i += 4) {
    vertical_key = vertical_key || r.keys[i] == 4096 || r.keys[i] == 4099;
  }
  if (crs.known() && !crs.metric() && !crs.geographic && crs.vertical_unit_m == 1.0 && !vertical_key &&
      crs.wkt.find("VERT") == std::string::npos) {
    warnings.push_back(path + ": the CRS is in " + crs.linear_unit +
                       " but gives no vertical unit; z is taken as metres");
  }
  return crs;
}

}  // namespace

bool is_noise_class(int code) { return code == 7 || code == 18; }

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
    return Error{
        ErrorCode::kLimitExceeded,
        path + ": " + std::to_string(count) + " points exceed the limit of " + std::to_string(options.max_points),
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
  std::array<bool, 256> keep{};
  for (int c = 0; c < 256; ++c) {
    keep[c] = options.classes.empty() && !is_noise_class(c);
  }
  for (int c : options.classes) {
    if (c < 0 || c > 255) {
      return Error{ErrorCode::kInvalidArgument,
                   path + ": class " + std::to_string(c) + " is not a LAS classification code (0-255)"};
    }
    keep[c] = true;
  }
  PointCloud cloud;
  ProjectionRecords records;
  read_projection_records(f, path, h, minor, file_size, records, cloud.warnings);
  const bool wkt_flag = (get<std::uint16_t>(h + 6) & 0x10) != 0;  // global encoding bit 4: WKT
  cloud.crs = crs_of_records(records, wkt_flag, path, cloud.warnings);
  std::array<std::size_t, 256> class_count{};
  for (int i = 0; i < 3; ++i) {
    cloud.offset_m[i] = offset[i];
  }
  // Records read in blocks of about 1 MiB (pread) straight into the cloud; which points are kept
  // is a table lookup on the class and flag bytes.
  detail::Fd file{::open(path.c_str(), O_RDONLY | O_CLOEXEC)};
  if (file.fd < 0) {
    return detail::io_error(path, std::strerror(errno));
  }
  // At most 1 MiB of records at a time (at least one), and never more than the file holds: a
  // 65535-byte record length once made this buffer 4 GiB for a file of one point.
  const std::uint64_t kChunk =
      std::max<std::uint64_t>(1, std::min<std::uint64_t>(count, (std::uint64_t{1} << 20) / record_length));
  detail::BlockReader reader(file.fd, point_offset, needed, static_cast<std::size_t>(kChunk * record_length));
  // What becomes of a point of each class [0, 256) and withheld flag (+256): kept (0) or dropped
  // as withheld (1), noise (2) or of another class (3).
  std::array<std::uint8_t, 512> fate{};
  for (int c = 0; c < 256; ++c) {
    fate[c] = keep[c] ? 0 : (is_noise_class(c) ? 2 : 3);
    fate[256 + c] = options.keep_withheld ? fate[c] : 1;
  }
  double tol[3];
  for (int i = 0; i < 3; ++i) {
    tol[i] = std::max(std::abs(scale[i]), 1e-7 * std::max(std::abs(maxv[i]), std::abs(minv[i])));
  }
  std::array<std::size_t, 4> dropped{};
  cloud.points.resize(count);
  grid::detail::prefer_huge_pages(cloud.points.data(), cloud.points.size() * sizeof(Eigen::Vector3f));
  std::size_t kept = 0;
  detail::ProgressTicker ticker(options.progress, "read", count);
  for (std::uint64_t done = 0; done < count;) {
    const std::uint64_t n = std::min(kChunk, count - done);
    const unsigned char* block = reader.next(static_cast<std::size_t>(n * record_length));
    if (block == nullptr) {
      return detail::parse_error(path, "byte " + std::to_string(point_offset + done * record_length) +
                                           ": truncated point data at point " + std::to_string(done));
    }
    for (std::uint64_t k = 0; k < n; ++k) {
      const unsigned char* r = block + k * record_length;
      double rel[3];
      for (int i = 0; i < 3; ++i) {
        rel[i] = get<std::int32_t>(r + 4 * i) * scale[i];
      }
      if (bounds_given) {
        for (int i = 0; i < 3; ++i) {
          const double v = rel[i] + offset[i];
          if (v < minv[i] - tol[i] || v > maxv[i] + tol[i]) {
            return detail::parse_error(path, "byte " + std::to_string(point_offset + (done + k) * record_length) +
                                                 ": point " + std::to_string(done + k) +
                                                 " lies outside the header's bounds in " + "xyz"[i] + " (" +
                                                 compact_number(v) + " not in [" + compact_number(minv[i]) + ", " +
                                                 compact_number(maxv[i]) + "]): the header is wrong");
          }
        }
      }
      // Formats 0-5: class in bits 0-4, withheld bit 7; formats 6-10: a class byte, withheld flag bit 2.
      const int cls = format >= 6 ? r[16] : (r[15] & 0x1F);
      const bool withheld = format >= 6 ? (r[15] & 0x04) != 0 : (r[15] & 0x80) != 0;
      ++class_count[cls];
      const std::uint8_t what = fate[(withheld ? 256 : 0) + cls];
      cloud.points[kept] =
          Eigen::Vector3f(static_cast<float>(rel[0]), static_cast<float>(rel[1]), static_cast<float>(rel[2]));
      kept += what == 0 ? 1 : 0;
      ++dropped[what];
    }
    done += n;
    if (!ticker.tick(done)) {
      return detail::cancelled(path);
    }
  }
  cloud.points.resize(kept);
  cloud.classes.dropped_withheld += dropped[1];
  cloud.classes.dropped_noise += dropped[2];
  cloud.classes.dropped_class += dropped[3];
  ticker.finish();
  for (int c = 0; c < 256; ++c) {
    if (class_count[c] != 0) {
      cloud.classes.counts[c] = class_count[c];
    }
  }
  if (cloud.points.empty()) {
    std::string found;
    for (const auto& [c, n] : cloud.classes.counts) {
      found += (found.empty() ? "" : ", ") + std::to_string(c) + ": " + std::to_string(n);
    }
    return Error{ErrorCode::kInvalidArgument,
                 path + ": no point is left after dropping " + std::to_string(cloud.classes.dropped_withheld) +
                     " withheld, " + std::to_string(cloud.classes.dropped_noise) + " noise and " +
                     std::to_string(cloud.classes.dropped_class) +
                     " points of other classes (points per class in the file: " + found + ")"};
  }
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
