#include "ridgeline/planning/RunMonitors.hpp"

#include <algorithm>
#include <cmath>

namespace ridgeline::planning {

MarginMonitor::Entry MarginMonitor::update(std::size_t zone, bool inside, bool first_step) {
  State& z = zones_.at(zone);
  if (!inside) {
    z = kOutside;
    return Entry::kNone;
  }
  if (z != kOutside) {
    return Entry::kNone;
  }
  z = first_step ? kStartZone : kInside;
  return first_step ? Entry::kStartInMargin : Entry::kViolation;
}

void StagnationMonitor::reset(double t_s, double path_length_m) {
  best_distance_ = std::numeric_limits<double>::infinity();
  ref_distance_ = std::numeric_limits<double>::infinity();
  ref_t_ = t_s;
  ref_length_ = path_length_m;
}

std::optional<StagnationMonitor::Stagnation> StagnationMonitor::update(double t_s, double distance_m,
                                                                       double path_length_m, double window_s,
                                                                       double min_progress_m) {
  best_distance_ = std::min(best_distance_, distance_m);
  if (best_distance_ < ref_distance_ - min_progress_m) {
    ref_distance_ = best_distance_;
    ref_t_ = t_s;
    ref_length_ = path_length_m;
    return std::nullopt;
  }
  if (t_s - ref_t_ < window_s) {
    return std::nullopt;
  }
  const double progress = std::isfinite(ref_distance_) ? ref_distance_ - best_distance_ : 0.0;
  return Stagnation{progress, path_length_m - ref_length_};
}

}  // namespace ridgeline::planning
