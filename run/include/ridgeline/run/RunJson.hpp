#pragma once
// run.json as a document, for viewers of every key (the report). The one header of ridgeline::run
// that needs nlohmann_json: the package config finds it for users who include it.

#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "ridgeline/grid/Expected.hpp"

namespace ridgeline::run {

/**
 * run.json as read: the whole object in the file's key order (the record keys of
 * run_json_record_keys and the pipeline's metrics, timings, parameters and terrain; see
 * docs/simulation.md) and its `files` list.
 */
struct RunJson {
  nlohmann::ordered_json document = nlohmann::ordered_json::object();
  //! `files`, sorted; nullopt when the file has no list (older runs: every file present counts).
  std::optional<std::vector<std::string>> files;
};

/**
 * Reads run.json, the one parser of the file: read_run_record takes the record's keys from it and
 * the report shows every key, for partial and failed runs too (nothing but a JSON object is
 * required). Errors name the file and the line (kParse), or the file (kIo).
 */
Expected<RunJson> read_run_json(const std::string& path);

}  // namespace ridgeline::run
