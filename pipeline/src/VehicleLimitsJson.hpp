#pragma once
// The direction-aware limits of a vehicle as JSON, for plan.json and run.json alike (private).
#include <nlohmann/json.hpp>

#include "ridgeline/planning/Vehicle.hpp"

namespace ridgeline::pipeline {

inline nlohmann::json vehicle_limits_json(const planning::VehicleParams& v) {
  return {{"max_climb_deg", v.max_climb_deg},     {"safe_climb_deg", v.safe_climb_deg},
          {"max_descent_deg", v.max_descent_deg}, {"safe_descent_deg", v.safe_descent_deg},
          {"max_roll_deg", v.max_roll_deg},       {"safe_roll_deg", v.safe_roll_deg}};
}

}  // namespace ridgeline::pipeline
