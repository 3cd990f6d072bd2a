#pragma once

#include <nlohmann/json.hpp>

#include <string>

namespace ridgeline::cli {

//! `j` as JSON text; bytes that are not UTF-8 (legal in Linux paths and in a scene's `name`)
//! become U+FFFD instead of making nlohmann::json throw. `indent` < 0: one line.
inline std::string json_text(const nlohmann::json& j, int indent = -1) {
  return j.dump(indent, ' ', false, nlohmann::json::error_handler_t::replace);
}

}  // namespace ridgeline::cli
