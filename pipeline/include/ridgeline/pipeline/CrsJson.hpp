#pragma once
// The one JSON form of a CRS in ridgeline's outputs (summary.json, plan.json, run.json). Header
// only: include it where nlohmann_json is linked.

#include <nlohmann/json.hpp>

#include "ridgeline/grid/Crs.hpp"

namespace ridgeline::pipeline {

//! `{"name": "EPSG:32632", "epsg": 32632 (null if none), "wkt": ..., "linear_unit": "metre",
//! "linear_unit_m": 1}`, or null for an unknown CRS (a local frame).
inline nlohmann::json crs_json(const grid::Crs& crs) {
  if (!crs.known()) {
    return nullptr;
  }
  return {{"name", crs.label()},
          {"epsg", crs.epsg > 0 ? nlohmann::json(crs.epsg) : nlohmann::json(nullptr)},
          {"wkt", crs.wkt},
          {"linear_unit", crs.linear_unit},
          {"linear_unit_m", crs.linear_unit_m}};
}

}  // namespace ridgeline::pipeline
