#pragma once

#include <cstddef>
#include <string>

#include "ridgeline/grid/Expected.hpp"
#include "ridgeline/grid/Limits.hpp"
#include "ridgeline/terrain/Traversability.hpp"

namespace ridgeline::pipeline {

/**
 * Reads a vehicle file (data/terrain/vehicle.yaml is an example): the top-level keys
 * `footprint_radius_m`, `clearance_height_m` and `safety_margin_m` and an optional
 * `traversability:` mapping whose keys are TraversabilityParams fields (safe_/max_ slope_deg,
 * rise_m, drop_m, roughness_m, gully_depth_m; *_weight; roughness_radius_m, step_radius_m,
 * gully_max_width_m, gully_min_depth_m, hole_fill_radius_m, unknown_policy, unknown_cost). Other
 * top-level keys belong to other readers and are ignored; a typo inside `traversability` is an
 * error naming the file, line and key. A file over `max_yaml_bytes` is kLimitExceeded
 * ("max_yaml_bytes").
 */
Expected<terrain::TraversabilityParams> load_vehicle_file(const std::string& path,
                                                          std::size_t max_yaml_bytes = kDefaultMaxYamlBytes);

}  // namespace ridgeline::pipeline
