#include "ridgeline/planning/SearchParams.hpp"

#include <cmath>
#include <string>

namespace ridgeline::planning {

Status validate(const SearchParams& p) {
  struct Check {
    double value;
    const char* name;
  };
  const Check checks[] = {{p.cost_weight, "cost_weight"},
                          {p.unknown_cost, "unknown_cost"},
                          {p.max_time_s, "max_time_s"},
                          {p.goal_tolerance_m, "goal_tolerance_m"}};
  for (const auto& c : checks) {
    if (!std::isfinite(c.value) || c.value < 0.0) {
      return Error{ErrorCode::kInvalidArgument, std::string("search ") + c.name + " must be finite and >= 0"};
    }
  }
  return {};
}

}  // namespace ridgeline::planning
