#pragma once

#include <cstddef>
#include <string>

#include "ridgeline/grid/Limits.hpp"
#include "ridgeline/terrain/Traversability.hpp"

namespace ridgeline::cli {

/**
 * Reads vehicle and traversability parameters from a YAML file. The file's top level may hold
 * `footprint_radius_m`, `clearance_height_m` and `safety_margin_m` (other top-level keys, such as
 * a simulator's `length_m` or `max_speed_mps`, are left to their readers), and an optional
 * `traversability:` map in which every key must be a TraversabilityParams field (typos are errors):
 * safe_/max_ slope_deg, rise_m, drop_m, roughness_m, gully_depth_m; *_weight; roughness_radius_m,
 * step_radius_m, gully_max_width_m, gully_min_depth_m, hole_fill_radius_m, unknown_policy
 * (unknown|lethal|cost), unknown_cost. Throws CliError naming the file and key.
 */
terrain::TraversabilityParams load_vehicle_config(const std::string& path,
                                                  std::size_t max_yaml_bytes = kDefaultMaxYamlBytes);

}  // namespace ridgeline::cli
