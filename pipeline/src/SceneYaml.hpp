#pragma once
// The scene parser's YAML-level entry points, shared with the suite parser (private).
#include <yaml-cpp/yaml.h>

#include <string>

#include "YamlSection.hpp"
#include "ridgeline/pipeline/Scene.hpp"

namespace ridgeline::pipeline {

//! Reads a YAML file of at most `max_bytes` (kLimitExceeded, "max_yaml_bytes"); kIo when it cannot
//! be opened, kParse with the line when it is not YAML.
Expected<YAML::Node> load_yaml_file(const std::string& path, const char* what, std::size_t max_bytes);
Expected<YAML::Node> parse_yaml_text(const std::string& text, const std::string& source_name);
//! A scene from a parsed YAML document (paths relative to base_dir).
Expected<Scene> parse_scene_node(const YAML::Node& root, const std::string& file, const std::string& base_dir,
                                 const SceneLimits& limits);
//! `message` of planning::validate (or Simulation::create) with SimulationParams' field names
//! (fusion.subgoal_radius_m) replaced by the scene keys a scene author writes (planner.subgoal_radius_m).
std::string in_scene_keys(std::string message);
//! Every TraversabilityParams field by its name; checks the result with terrain::validate.
void parse_traversability(yaml::Section s, terrain::TraversabilityParams& p);

}  // namespace ridgeline::pipeline
