#pragma once
// The names of the parameters' enumerations in scene files and in run.json (private).
#include <map>
#include <string>

#include "ridgeline/pipeline/Scene.hpp"

namespace ridgeline::pipeline::names {

template <class E>
using Table = std::map<std::string, E>;

const Table<planning::Algorithm>& algorithms();
const Table<planning::Heuristic>& heuristics();
const Table<planning::ExpWeight>& exp_weights();
const Table<planning::UnknownPolicy>& planner_unknown();
const Table<planning::Objective>& objectives();
const Table<planning::LocalMode>& modes();
const Table<planning::ApfVariant>& apf_variants();
const Table<planning::MotionModel>& motion_models();
const Table<terrain::UnknownPolicy>& terrain_unknown();
const Table<render::CameraMode>& cameras();
const Table<render::ColorLayer>& color_layers();
const Table<render::ColorMap>& color_maps();

//! The name of `value` in `table` ("?" when absent).
template <class E>
std::string of(const Table<E>& table, E value) {
  for (const auto& kv : table) {
    if (kv.second == value) {
      return kv.first;
    }
  }
  return "?";
}

}  // namespace ridgeline::pipeline::names
