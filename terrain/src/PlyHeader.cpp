// A strict check of PLY headers, shared by the PCL cloud reader and the assimp mesh reader.
#include <cstdio>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "IoUtil.hpp"

namespace ridgeline::terrain::detail {
namespace {

bool is_ply_type(const std::string& t) {
  static const char* const kTypes[] = {"char", "uchar", "short", "ushort", "int",   "uint",   "float",   "double",
                                       "int8", "uint8", "int16", "uint16", "int32", "uint32", "float32", "float64"};
  for (const char* k : kTypes) {
    if (t == k) {
      return true;
    }
  }
  return false;
}

bool is_count(const std::string& w) {
  return !w.empty() && w.size() <= 10 && w.find_first_not_of("0123456789") == std::string::npos &&
         std::stoull(w) <= 0xFFFFFFFFULL;
}

}  // namespace

Status check_ply_header(const std::string& path, std::size_t max_vertices, PlyHeader* header) {
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (f == nullptr) {
    return io_error(path, std::strerror(errno));
  }
  std::string text(1U << 16, '\0');
  text.resize(std::fread(text.data(), 1, text.size(), f));
  std::fclose(f);
  std::size_t pos = 0;
  int line_no = 0;
  bool in_element = false;
  PlyHeader read;
  auto at = [&](const std::string& what) { return parse_error(path, "line " + std::to_string(line_no) + ": " + what); };
  while (pos < text.size()) {
    std::size_t eol = text.find('\n', pos);
    if (eol == std::string::npos) {
      break;
    }
    std::string line = text.substr(pos, eol - pos);
    pos = eol + 1;
    ++line_no;
    if (!line.empty() && line.back() == '\r') {
      line.pop_back();
    }
    std::istringstream in(line);
    std::vector<std::string> w;
    for (std::string word; in >> word;) {
      w.push_back(word);
    }
    const std::string key = w.empty() ? std::string() : w[0];
    if (line_no == 1) {
      if (line != "ply") {
        return at("expected 'ply' (the PLY magic line)");
      }
      continue;
    }
    if (line_no == 2) {
      if (w.size() != 3 || key != "format" ||
          (w[1] != "ascii" && w[1] != "binary_little_endian" && w[1] != "binary_big_endian") || w[2] != "1.0") {
        return at("expected 'format ascii|binary_little_endian|binary_big_endian 1.0'");
      }
      read.format = w[1];
      continue;
    }
    if (key == "comment" || key == "obj_info") {
      read.has_obj_info = read.has_obj_info || key == "obj_info";
      continue;
    }
    if (key == "end_header") {
      if (w.size() != 1) {
        return at("expected nothing after end_header");
      }
      if (header != nullptr) {
        read.body_offset = pos;
        *header = std::move(read);
      }
      return {};
    }
    if (key == "element") {
      if (w.size() != 3 || !is_count(w[2])) {
        return at("expected 'element NAME COUNT' with a COUNT below 2^32");
      }
      if (w[1] == "vertex" && std::stoull(w[2]) > max_vertices) {
        return Error{ErrorCode::kLimitExceeded,
                     path + ": line " + std::to_string(line_no) + ": " + w[2] + " vertices exceed the limit of " +
                         std::to_string(max_vertices) + " points",
                     "max_points"};
      }
      in_element = true;
      read.elements.push_back({w[1], std::stoull(w[2]), {}});
      continue;
    }
    if (key == "property") {
      if (!in_element) {
        return at("expected an element line before its properties");
      }
      const bool scalar = w.size() == 3 && is_ply_type(w[1]);
      const bool list = w.size() == 5 && w[1] == "list" && is_ply_type(w[2]) && is_ply_type(w[3]) && w[2] != "float" &&
                        w[2] != "double" && w[2] != "float32" && w[2] != "float64";
      if (!scalar && !list) {
        return at(
            "expected 'property TYPE NAME' or 'property list COUNT_TYPE TYPE NAME' (types char uchar "
            "short ushort int uint float double, or int8 ... float64)");
      }
      read.elements.back().properties.push_back(scalar ? PlyProperty{w[2], w[1], false, {}}
                                                       : PlyProperty{w[4], w[3], true, w[2]});
      continue;
    }
    return at("expected comment, element, property or end_header, found '" + key.substr(0, 20) + "'");
  }
  return parse_error(path, "not a PLY file: no end_header line in its first 64 KiB");
}

}  // namespace ridgeline::terrain::detail
