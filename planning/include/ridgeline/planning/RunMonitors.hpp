#pragma once
// What the simulation watches over a run besides driving: margin entries and stagnation. Each is
// a small state machine, fed once a step, with its own tests (the simulation only reports what
// they say).

#include <cstddef>
#include <limits>
#include <optional>
#include <vector>

namespace ridgeline::planning {

/**
 * Entries into safety margins: zone 0 is the static margin, zone 1 + i moving obstacle i's. A zone
 * entered is reported once per entry. A run that starts inside a zone (the scene's doing) is not
 * in violation until it has left that zone once: the first step reports kStartInMargin instead.
 */
class MarginMonitor {
 public:
  enum class Entry {
    kNone,           //!< nothing to report: outside, or still inside since the last entry
    kStartInMargin,  //!< inside at the first step
    kViolation,      //!< entered (after the first step)
  };
  explicit MarginMonitor(std::size_t moving_obstacles = 0) : zones_(1 + moving_obstacles, kOutside) {}

  //! Whether the vehicle is inside `zone` at this step; `first_step` for the run's first.
  Entry update(std::size_t zone, bool inside, bool first_step);

 private:
  enum State : char { kOutside, kInside, kStartZone };
  std::vector<State> zones_;
};

/**
 * No progress towards the active sub-goal: the closest approach to it (best distance) must improve
 * by min_progress_m within `window_s`, else the run stagnated. reset() starts over (a new sub-goal
 * or plan).
 */
class StagnationMonitor {
 public:
  struct Stagnation {
    double progress_m;   //!< how much closer the vehicle got over the window [m]
    double travelled_m;  //!< how far it drove meanwhile [m]
  };

  //! Starts over at time `t_s` with the run's driven length `path_length_m` so far.
  void reset(double t_s, double path_length_m);

  /**
   * One step at time `t_s`: `distance_m` to the sub-goal, `path_length_m` driven so far. A
   * Stagnation when best distance has not improved by `min_progress_m` for `window_s` (and again
   * every step after, until an improvement or reset()).
   */
  std::optional<Stagnation> update(double t_s, double distance_m, double path_length_m, double window_s,
                                   double min_progress_m);

 private:
  double best_distance_{std::numeric_limits<double>::infinity()};
  double ref_distance_{std::numeric_limits<double>::infinity()};
  double ref_t_{0.0};
  double ref_length_{0.0};
};

}  // namespace ridgeline::planning
