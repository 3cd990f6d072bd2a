#include "ridgeline/planning/SearchParams.hpp"

#include <cmath>
#include <string>

namespace ridgeline::planning {

int neighbour_count(Connectivity connectivity) {
  switch (connectivity) {
    case Connectivity::kFour:
      return 4;
    case Connectivity::kEight:
      return 8;
    case Connectivity::kSixteen:
      return 16;
  }
  return 8;
}

Expected<Connectivity> connectivity_from_count(int neighbours) {
  switch (neighbours) {
    case 4:
      return Connectivity::kFour;
    case 8:
      return Connectivity::kEight;
    case 16:
      return Connectivity::kSixteen;
    default:
      return Error{ErrorCode::kInvalidArgument,
                   "connectivity must be 4, 8 or 16 neighbours, got " + std::to_string(neighbours)};
  }
}

const char* to_string(Objective objective) {
  switch (objective) {
    case Objective::kDistance:
      return "distance";
    case Objective::kTime:
      return "time";
    case Objective::kEnergy:
      return "energy";
  }
  return "unknown";
}

Expected<Objective> objective_from_string(const std::string& name) {
  for (Objective o : {Objective::kDistance, Objective::kTime, Objective::kEnergy}) {
    if (name == to_string(o)) {
      return o;
    }
  }
  return Error{ErrorCode::kInvalidArgument, "objective must be distance, time or energy, got '" + name + "'"};
}

Status validate(const SearchParams& p) {
  struct Check {
    double value;
    const char* name;
  };
  const Check checks[] = {{p.cost_weight, "cost_weight"},
                          {p.unknown_cost, "unknown_cost"},
                          {p.max_time_s, "max_time_s"},
                          {p.goal_tolerance_m, "goal_tolerance_m"},
                          {p.turn_cost_m_per_rad, "turn_cost_m_per_rad"}};
  for (const auto& c : checks) {
    if (!std::isfinite(c.value) || c.value < 0.0) {
      return Error{ErrorCode::kInvalidArgument, std::string("search.") + c.name + " must be finite and >= 0"};
    }
  }
  return {};
}

}  // namespace ridgeline::planning
