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

const EnumNames<Objective>& objective_names() {
  static const auto table = enum_names({Objective::kDistance, Objective::kTime, Objective::kEnergy});
  return table;
}

Expected<Objective> objective_from_string(const std::string& name) {
  return parse_enum(objective_names(), name, "objective");
}

const char* to_string(Algorithm algorithm) {
  switch (algorithm) {
    case Algorithm::kAStar:
      return "astar";
    case Algorithm::kImprovedHeuristic:
      return "improved-heuristic";
    case Algorithm::kExpWeighted:
      return "exp-weighted";
    case Algorithm::kImprovedExpWeighted:
      return "improved-exp-weighted";
  }
  return "unknown";
}

const EnumNames<Algorithm>& algorithm_names() {
  static const auto table = enum_names(
      {Algorithm::kAStar, Algorithm::kImprovedHeuristic, Algorithm::kExpWeighted, Algorithm::kImprovedExpWeighted});
  return table;
}

Expected<Algorithm> algorithm_from_string(const std::string& word) {
  return parse_enum(algorithm_names(), word, "algorithm");
}

const char* to_string(Heuristic heuristic) { return heuristic == Heuristic::kOctile ? "octile" : "euclidean"; }

const EnumNames<Heuristic>& heuristic_names() {
  static const auto table = enum_names({Heuristic::kEuclidean, Heuristic::kOctile});
  return table;
}

Expected<Heuristic> heuristic_from_string(const std::string& word) {
  return parse_enum(heuristic_names(), word, "heuristic");
}

const char* to_string(ExpWeight weight) { return weight == ExpWeight::kLiteral ? "literal" : "normalized"; }

const EnumNames<ExpWeight>& exp_weight_names() {
  static const auto table = enum_names({ExpWeight::kNormalized, ExpWeight::kLiteral});
  return table;
}

Expected<ExpWeight> exp_weight_from_string(const std::string& word) {
  return parse_enum(exp_weight_names(), word, "exp_weight");
}

const char* to_string(UnknownPolicy policy) {
  switch (policy) {
    case UnknownPolicy::kLethal:
      return "lethal";
    case UnknownPolicy::kFree:
      return "free";
    case UnknownPolicy::kCost:
      return "cost";
  }
  return "unknown";
}

const EnumNames<UnknownPolicy>& unknown_policy_names() {
  static const auto table = enum_names({UnknownPolicy::kLethal, UnknownPolicy::kFree, UnknownPolicy::kCost});
  return table;
}

Expected<UnknownPolicy> unknown_policy_from_string(const std::string& word) {
  return parse_enum(unknown_policy_names(), word, "unknown");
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
