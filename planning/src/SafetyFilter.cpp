#include "ridgeline/planning/SafetyFilter.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <limits>
#include <optional>

#include "ridgeline/grid/Units.hpp"

namespace ridgeline::planning {
namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();

// How far the band of a track's sway reaches to either side of where it is [m] (0: no sway seen).
double sway_reach_m(const ObstacleEstimate& o) { return std::max(-o.sway_low_m, o.sway_high_m); }

// A track patrolling between its two turning points (SafetyParams::predict_patrol), along their
// line towards the end it heads for.
struct Patrol {
  Position axis;    // unit, along the line towards that end
  double to_end_m;  // how far along the line that end is
  double slow_mps;  // the least and most speed along the line: the estimate's, and the speed it
  double fast_mps;  // came to its last turn at (the estimate lags a reversal)
  double band_m;    // how far its sway takes it across the line
  //! Where along the line, from its position, it is after tau_s at speed v: on to the end, then
  //! back [m].
  double along(double v, double tau_s) const { return v * tau_s <= to_end_m ? v * tau_s : 2.0 * to_end_m - v * tau_s; }
};

// A track seen to turn back at two places at least 2 m apart patrols between them: it turns back at
// the end it heads for, not anywhere. So it is taken once it lies between them (within its sway
// and 1 m of their line), moving along that line at 0.2 m/s or more, or slower within 1 m of an
// end (turning back there, heading for the other).
std::optional<Patrol> patrol_of(const ObstacleEstimate& o, const SafetyParams& params) {
  if (!params.predict_turn_points || !params.predict_patrol || o.turn_point_count != 2) {
    return std::nullopt;
  }
  const Position ab = o.turn_points[1] - o.turn_points[0];
  const double length = ab.norm();
  if (length < 2.0) {
    return std::nullopt;
  }
  const Position u = ab / length;
  const Position rel = o.position - o.turn_points[0];
  const double s_along = rel.dot(u);
  const double v_along = o.velocity.dot(u);
  const double band = o.sway_axis.squaredNorm() > 0.0 ? sway_reach_m(o) : 0.0;
  if (s_along < -0.5 || s_along > length + 0.5 || std::abs(u.x() * rel.y() - u.y() * rel.x()) > band + 1.0) {
    return std::nullopt;
  }
  double sense = 0.0;
  if (std::abs(v_along) >= 0.2) {
    sense = v_along > 0.0 ? 1.0 : -1.0;
  } else if (s_along <= 1.0 || s_along >= length - 1.0) {
    sense = s_along <= 1.0 ? 1.0 : -1.0;  // turning at this end, for the other
  } else {
    return std::nullopt;
  }
  const double slow = std::max(0.0, sense * v_along);
  return Patrol{sense * u, std::max(0.0, sense > 0.0 ? length - s_along : s_along), slow,
                std::max(slow, o.turn_speed_mps), band};
}

}  // namespace

int regions_per_obstacle(const SafetyParams& params) {
  return 1 + (params.predict_turn_back ? 1 : 0) + (params.predict_weave ? 1 : 0) + (params.predict_turn_points ? 1 : 0);
}

void predict_regions(const ObstacleEstimate& o, double tau_s, const SafetyParams& params, PredictedObstacle* out) {
  predict_regions(o, &tau_s, 1, 0, params, out);
}

void predict_regions(const ObstacleEstimate& o, const double* taus_s, std::size_t count, std::size_t stride,
                     const SafetyParams& params, PredictedObstacle* out) {
  const double w = std::clamp(o.turn_rate_rps, -1.0, 1.0);  // beyond: noise, or a turn-back
  const bool turning = params.predict_turn_rate && std::abs(w) >= 1e-3;
  const double h = turning ? std::atan2(o.velocity.y(), o.velocity.x()) : 0.0;
  const double sin_h = std::sin(h);
  const double cos_h = std::cos(h);
  const double speed = o.velocity.norm();
  const double arc_radius = turning ? speed / w : 0.0;
  const double back_margin = std::min(params.turn_back_margin_m, params.moving_margin_m);
  // The known turning point the obstacle heads for: ahead on its line (within 1 m of it).
  double to_turn = kInf;  // distance along the line to that point [m]
  if (params.predict_turn_points && speed >= 0.2) {
    const Position dir = o.velocity / speed;
    for (int i = 0; i < o.turn_point_count; ++i) {
      const Position d = o.turn_points[static_cast<std::size_t>(i)] - o.position;
      const double along = d.dot(dir);
      if (along > 0.0 && std::abs(dir.x() * d.y() - dir.y() * d.x()) < 1.0) {
        to_turn = std::min(to_turn, along);
      }
    }
  }
  const std::optional<Patrol> patrol = patrol_of(o, params);
  // A track on a fitted weave path goes on along it: where along its axis it is, how fast it moves
  // along it, and the patrol's direction along it.
  const WeavePath& path = o.weave;
  const bool on_path = params.predict_weave_path && path.fitted();
  const double s_now = on_path ? path.along_m(o.position) : 0.0;
  const double v_s = on_path ? o.velocity.dot(path.axis) : 0.0;
  const double patrol_sense = on_path && patrol ? patrol->axis.dot(path.axis) : 0.0;
  // The stretch of the path from s_a to s_b along its axis: its chord, widened by how far the path
  // strays from it and by the fit's residual.
  const auto stretch = [&](double s_a, double s_b, double radius, double margin) {
    return PredictedObstacle{path.at(s_a), path.at(s_b),
                             radius + path.rms_m + path.chord_deviation_m(std::abs(s_b - s_a)), margin};
  };
  // The path's turning point ahead (a known turning point, projected on the axis).
  double turn_s = kInf;
  if (on_path && params.predict_turn_points && std::abs(v_s) >= 0.2) {
    for (int i = 0; i < o.turn_point_count; ++i) {
      const double s_tp = path.along_m(o.turn_points[static_cast<std::size_t>(i)]);
      if ((s_tp - s_now) * v_s > 0.0 && std::abs(s_tp - s_now) < std::abs(turn_s - s_now)) {
        turn_s = s_tp;
      }
    }
  }
  for (std::size_t k = 0; k < count; ++k) {
    const double tau_s = taus_s[k];
    PredictedObstacle* q = out + k * stride;
    const Position on = o.position + tau_s * o.velocity;
    Position curve = on;
    if (turning && !on_path) {  // on a path, going on follows it instead
      curve = o.position + arc_radius * Position(std::sin(h + w * tau_s) - sin_h, cos_h - std::cos(h + w * tau_s));
    }
    const double spread = params.prediction_sigmas * (o.position_sigma_m + tau_s * o.velocity_sigma_mps);
    const double radius = o.radius_m + spread;
    const double s_on = s_now + v_s * tau_s;
    if (on_path) {
      q[0] = stretch(s_on - spread, s_on + spread, radius, params.moving_margin_m);
    } else {
      q[0] = {on, curve, radius, params.moving_margin_m};
    }
    int next = 1;
    if (params.predict_turn_back) {
      if (patrol) {
        q[next++] = {on, on, -kInf, back_margin};  // a patroller turns back at its ends only
      } else if (on_path) {
        // Between going on and having turned back at once along the path: its chord (a cover of the
        // stretch in between would be the band of its sway, which keeps a vehicle waiting).
        q[next++] = {path.at(s_now - v_s * tau_s), v_s >= 0.0 ? q[0].b : q[0].a, radius + path.rms_m, back_margin};
      } else {
        q[next++] = {on, Position(o.position - tau_s * o.velocity), radius, back_margin};
      }
    }
    if (params.predict_weave) {
      if (on_path) {
        q[next] = {on, on, -kInf, params.weave_margin_m};  // its path, not the band: above
      } else if (o.sway_axis.squaredNorm() > 0.0) {
        const Position across(-o.sway_axis.y(), o.sway_axis.x());
        const Position along = o.position + (tau_s * o.velocity.dot(o.sway_axis)) * o.sway_axis;
        q[next] = {Position(along + o.sway_low_m * across), Position(along + o.sway_high_m * across), radius,
                   params.weave_margin_m};
      } else {
        q[next] = {on, on, -kInf, params.weave_margin_m};  // no sway seen: empty, never near
      }
      ++next;
    }
    if (patrol) {
      // Everywhere along the line its speeds can take it (to the end and back), widened across it by
      // the sway.
      const Patrol& pa = *patrol;
      const double a = pa.along(pa.slow_mps, tau_s);
      const double b = pa.along(pa.fast_mps, tau_s);
      const bool folds =
          pa.slow_mps * tau_s < pa.to_end_m && pa.fast_mps * tau_s > pa.to_end_m;  // the end lies between
      const double lo = std::min(a, b);
      const double hi = folds ? pa.to_end_m : std::max(a, b);
      if (on_path) {
        q[next] = stretch(s_now + patrol_sense * lo, s_now + patrol_sense * hi, radius, params.moving_margin_m);
      } else {
        q[next] = {Position(o.position + lo * pa.axis), Position(o.position + hi * pa.axis), radius + pa.band_m,
                   params.moving_margin_m};
      }
    } else if (on_path && params.predict_turn_points) {
      const double beyond = std::abs(v_s) * tau_s - std::abs(turn_s - s_now);
      if (beyond > 0.0) {
        const double s_back = turn_s - (v_s > 0.0 ? beyond : -beyond);
        q[next] = stretch(s_back, s_back, radius, params.moving_margin_m);
      } else {
        q[next] = {on, on, -kInf, params.moving_margin_m};  // not there yet, or no point known: empty
      }
    } else if (params.predict_turn_points) {
      if (speed * tau_s > to_turn) {
        const Position turned(o.position + ((2.0 * to_turn - speed * tau_s) / speed) * o.velocity);
        q[next] = {turned, turned, radius, params.moving_margin_m};
      } else {
        q[next] = {on, on, -kInf, params.moving_margin_m};  // not there yet, or no point known: empty
      }
    }
  }
}

double prediction_widening_m(const ObstacleEstimate& o, double tau_s, const SafetyParams& params) {
  if (params.predict_with_model) {
    return 0.0;
  }
  const double sigmas = params.prediction_sigmas * (o.position_sigma_m + tau_s * o.velocity_sigma_mps);
  const double band =
      params.predict_weave ? sway_reach_m(o) + std::max(0.0, params.weave_margin_m - params.moving_margin_m) : 0.0;
  // A patrol's region reaches as far as the speed it came to its last turn at takes it.
  const double patrol = params.predict_turn_points && params.predict_patrol && o.turn_point_count == 2
                            ? std::max(0.0, o.turn_speed_mps - o.velocity.norm()) * tau_s
                            : 0.0;
  // A weave path's stretches reach across its whole amplitude, both ways, beyond the band.
  const double path = params.predict_weave_path && o.weave.fitted() ? 2.0 * o.weave.amplitude_m() + o.weave.rms_m : 0.0;
  return sigmas + band + patrol + path;
}

SafetyFilter::SafetyFilter(const SimulationParams& params, const StaticField& field, const SpeedRule& speed)
    : params_(params), field_(field), speed_(speed) {
  const auto& sp = params.safety;
  steps_ = 1 + std::max(0, static_cast<int>(std::ceil((sp.filter_horizon_s - params.dt_s) / sp.filter_step_s)));
  for (int k = 0; k < steps_; ++k) {
    times_.push_back(time_of(k));
  }
  const double nan = std::numeric_limits<double>::quiet_NaN();
  std::uint64_t nan_bits = 0;
  std::memcpy(&nan_bits, &nan, sizeof nan);
  directions_.fill(Direction{nan_bits, Position(std::cos(nan), std::sin(nan))});
}

Position SafetyFilter::direction(double heading_rad) const {
  std::uint64_t bits = 0;
  std::memcpy(&bits, &heading_rad, sizeof heading_rad);
  Direction& d = directions_[static_cast<std::size_t>((bits * 0x9E3779B97F4A7C15ull) >> 58)];
  if (d.heading_bits != bits) {
    d = Direction{bits, Position(std::cos(heading_rad), std::sin(heading_rad))};
  }
  return d.dir;
}

double SafetyFilter::time_of(int k) const { return params_.dt_s + k * params_.safety.filter_step_s; }

void SafetyFilter::set_obstacles(const std::vector<PredictedObstacle>& predicted) {
  obstacles_ = predicted.size() / static_cast<std::size_t>(steps_);
  predicted_.assign(predicted.begin(), predicted.begin() + static_cast<std::ptrdiff_t>(obstacles_ * steps_));
  near_.valid = false;
  danger_.valid = false;
}

// With the comfort room: the regions the comfort pass must see are a superset of the others.
double SafetyFilter::listed_moving_need_m() const {
  const auto& sp = params_.safety;
  return params_.vehicle.footprint_radius_m + sp.filter_buffer_m + sp.filter_comfort_m;
}

SafetyFilter::NearRegion SafetyFilter::near_region(const PredictedObstacle& o) const {
  const double moving_need = listed_moving_need_m();
  const Position d = o.b - o.a;
  const double dd = d.squaredNorm();
  return {o.a,
          d,
          dd,
          Position(o.a + 0.5 * d),
          0.5 * std::sqrt(dd) * (1.0 + 1e-12) + 1e-12,
          o.radius_m,
          o.margin_m,
          moving_need + o.margin_m + o.radius_m + 1e-9};
}

bool SafetyFilter::restart(RegionLists& lists, const VehicleState& state) const {
  if (lists.valid && state.position == lists.origin.position && state.speed_mps == lists.origin.speed_mps) {
    return false;
  }
  lists.valid = true;
  lists.origin = state;
  lists.regions.clear();
  lists.begin.assign(static_cast<std::size_t>(steps_) + 1, 0);
  lists.reach_m.resize(static_cast<std::size_t>(steps_));
  // No step_vehicle ever goes faster than the larger of the speed now and the vehicle's top speed,
  // and a gap to a region changes by at most the distance moved (a distance to a segment).
  const double vcap = std::max(state.speed_mps, params_.vehicle.max_speed_mps);
  for (int k = 0; k < steps_; ++k) {
    lists.reach_m[static_cast<std::size_t>(k)] = vcap * time_of(k) * (1.0 + 1e-9) + 1e-9;
  }
  return true;
}

void SafetyFilter::select_near(const VehicleState& state) const {
  if (!restart(near_, state)) {
    return;
  }
  for (int k = 0; k < steps_; ++k) {
    const double reach = near_.reach_m[static_cast<std::size_t>(k)];
    const PredictedObstacle* at_k = predicted_.data() + static_cast<std::size_t>(k) * obstacles_;
    near_gap_.resize(obstacles_);
    double nearest = kInf;
    for (std::size_t j = 0; j < obstacles_; ++j) {
      // An empty region (radius -infinity) is infinitely far: gap_m() would say so too.
      near_gap_[j] = at_k[j].radius_m == -kInf ? kInf : at_k[j].gap_m(state.position) - at_k[j].margin_m;
      nearest = std::min(nearest, near_gap_[j]);
    }
    // No rollout point's slack exceeds nearest + reach; a region whose slack is certainly above
    // that at every point is never the minimum.
    for (std::size_t j = 0; j < obstacles_; ++j) {
      if (near_gap_[j] - reach <= nearest + reach + 1e-6) {
        near_.regions.push_back(near_region(at_k[j]));
      }
    }
    near_.begin[static_cast<std::size_t>(k) + 1] = near_.regions.size();
  }
}

void SafetyFilter::select_danger(const VehicleState& state) const {
  if (!restart(danger_, state)) {
    return;
  }
  const double moving_need = listed_moving_need_m();
  const Position& p = state.position;
  for (int k = 0; k < steps_; ++k) {
    const double reach = danger_.reach_m[static_cast<std::size_t>(k)];
    const PredictedObstacle* at_k = predicted_.data() + static_cast<std::size_t>(k) * obstacles_;
    for (std::size_t j = 0; j < obstacles_; ++j) {
      const PredictedObstacle& o = at_k[j];
      // A point within reach of the origin is at least gap - reach from the region: it can break
      // the margin only where gap - margin - reach < moving_need. First the segment's bounding box
      // grown by that much (no square root, no division; empty regions never pass).
      const double within = reach + moving_need + o.margin_m + o.radius_m + 1e-6;
      if (!(within > 0.0) || p.x() < std::min(o.a.x(), o.b.x()) - within ||
          p.x() > std::max(o.a.x(), o.b.x()) + within || p.y() < std::min(o.a.y(), o.b.y()) - within ||
          p.y() > std::max(o.a.y(), o.b.y()) + within) {
        continue;
      }
      if (o.gap_m(p) - o.margin_m - reach - moving_need <= 1e-6) {
        danger_.regions.push_back(near_region(o));
      }
    }
    danger_.begin[static_cast<std::size_t>(k) + 1] = danger_.regions.size();
  }
}

SafetyFilter::Slack SafetyFilter::hold_slack(const VehicleState& state, const VehicleCommand& command) const {
  return rollout<false>(state, command, Continuation::kHold);
}

bool SafetyFilter::hold_is_safe(const VehicleState& state, const VehicleCommand& command) const {
  return rollout<true>(state, command, Continuation::kHold).safe();
}

// Orders rollouts when none is safe: first never touch a static obstacle, then never touch a
// moving one, then keep the static margin (static obstacles are certain, a moving one's
// prediction is not), then keep as much of the moving margin as possible.
std::array<double, 6> SafetyFilter::order_keys(const Slack& s) const {
  const auto& sp = params_.safety;
  const double touch = 0.5 * sp.filter_buffer_m;
  // The margins with half the buffer: the rollouts' coarse steps may be off by a few millimetres.
  const double half_buffer = 0.5 * sp.filter_buffer_m;
  // Last but one: out of the static buffer at the end, so that a vehicle pushed into it (where
  // every rollout's first point is within it, and none is safe) drives out instead of standing.
  return {std::min(0.0, s.static_m + sp.static_margin_m - touch),
          std::min(0.0, s.moving_m + sp.moving_margin_m - touch),
          std::min(0.0, s.static_m + half_buffer),
          std::min(0.0, s.moving_m + half_buffer),
          std::min(0.0, s.static_end_m),
          s.moving_m};
}

bool SafetyFilter::better(const Slack& a, const Slack& b) const {
  const std::array<double, 6> a_keys = order_keys(a);
  const std::array<double, 6> b_keys = order_keys(b);
  for (std::size_t k = 0; k < a_keys.size(); ++k) {
    if (std::abs(a_keys[k] - b_keys[k]) > 1e-9) {
      return a_keys[k] > b_keys[k];
    }
  }
  return false;
}

// The first four keys only fall as points are added: once one of them is below the bound's (the
// keys before it level), the rollout's own can only end below too, or fall below earlier.
bool SafetyFilter::cannot_beat(const Slack& partial, const Slack& bound) const {
  const std::array<double, 6> p = order_keys(partial);
  const std::array<double, 6> b = order_keys(bound);
  for (std::size_t k = 0; k < 4; ++k) {
    if (std::abs(p[k] - b[k]) > 1e-9) {
      return p[k] < b[k];
    }
  }
  return false;
}

// The command rolled out over the filter horizon: held (kHold), held for the first step then
// braking to a stop (kBrake), or turning on the spot until the heading is within 30 degrees and
// only then driving (kTurnThenGo, how a vehicle facing a wall gets away along it). Deciding, it
// stops as soon as the rollout is unsafe (enough to find safe commands).
template <bool kDecide>
SafetyFilter::Slack SafetyFilter::rollout(const VehicleState& state, const VehicleCommand& command, Continuation how,
                                          const Slack* bound) const {
  const auto& sp = params_.safety;
  // The comfort pass asks for filter_comfort_m more from the moving obstacles, and of the
  // alternatives to the desired command as much more from the static ones too.
  const double static_need = params_.vehicle.footprint_radius_m + sp.static_margin_m + sp.filter_buffer_m +
                             (room_ == Room::kMovingAndStatic ? sp.filter_comfort_m : 0.0);
  const double moving_need = params_.vehicle.footprint_radius_m + sp.filter_buffer_m +
                             (room_ != Room::kNone ? sp.filter_comfort_m : 0.0);  // plus each one's margin
  if (kDecide) {
    select_danger(state);
  } else {
    select_near(state);
  }
  const RegionLists& lists = kDecide ? danger_ : near_;
  VehicleState s = state;
  Slack slack{kInf, kInf, kInf};
  // The direction of the last coarse step's heading: once the heading has turned to the command,
  // it stays, and its cosine and sine need not be computed again.
  double dir_heading = kInf;
  Position dir = Position::Zero();
  // The last point whose static slack was computed exactly, and that slack.
  Position exact_at(kInf, kInf);
  double exact_slack = kInf;
  for (int k = 0; k < steps_; ++k) {
    if (bound != nullptr && k > 0 && cannot_beat(slack, *bound)) {
      return Slack{-kInf, -kInf, -kInf};
    }
    VehicleCommand c = command;
    if (how == Continuation::kBrake && k > 0) {
      c.speed_mps = 0.0;
    } else if (how == Continuation::kTurnThenGo &&
               std::abs(wrap_angle(c.heading_rad - s.heading_rad)) > params_.safety.filter_turn_gate_rad) {
      c.speed_mps = 0.0;
    }
    if (k == 0) {
      // Exactly the next step: step_vehicle, with the direction from the cache.
      const Position from = s.position;
      s = turn_and_accelerate(s, c, speed_.limit(s, c, params_.dt_s), params_.vehicle, params_.dt_s);
      s.position = from + s.speed_mps * params_.dt_s * direction(s.heading_rad);
    } else {
      // Coarser steps move by the mean speed over the step (constant acceleration), which never
      // under-estimates a braking distance of the fine semi-implicit steps the vehicle really takes.
      const VehicleState before = s;
      s = turn_and_accelerate(s, c, speed_.limit(s, c, sp.filter_step_s), params_.vehicle, sp.filter_step_s);
      if (s.heading_rad != dir_heading) {
        dir_heading = s.heading_rad;
        dir = direction(dir_heading);
      }
      s.position = before.position + 0.5 * (before.speed_mps + s.speed_mps) * sp.filter_step_s * dir;
    }
    const auto ku = static_cast<std::size_t>(k);
    if (kDecide && (s.position - state.position).norm() <= lists.reach_m[ku]) {
      // Only whether some region breaks the margin: the same test, on the regions that can.
      for (std::size_t j = lists.begin[ku]; j < lists.begin[ku + 1]; ++j) {
        const NearRegion& o = lists.regions[j];
        if (o.beyond(s.position, o.breaks_within_m)) {
          continue;
        }
        const double d2 = o.squared_distance(s.position);
        if (d2 > o.breaks_within_m * o.breaks_within_m) {
          continue;
        }
        slack.moving_m = std::min(slack.moving_m, (std::sqrt(d2) - o.radius_m) - o.margin_m - moving_need);
        if (slack.moving_m < 0.0) {
          break;
        }
      }
    } else if ((s.position - state.position).norm() <= lists.reach_m[ku]) {
      for (std::size_t j = lists.begin[ku]; j < lists.begin[ku + 1]; ++j) {
        const NearRegion& o = lists.regions[j];
        // Farther than the distance that would give the present minimum: no square root needed.
        // (1e-9 m more than that covers the rounding of both sides.) Beyond the segment's bounding
        // circle by more than that, not even the distance to the segment.
        const double reach_m = slack.moving_m + moving_need + o.margin_m + o.radius_m + 1e-9;
        if (reach_m > 0.0 && o.beyond(s.position, reach_m)) {
          continue;
        }
        const double d2 = o.squared_distance(s.position);
        if (reach_m > 0.0 && d2 > reach_m * reach_m) {
          continue;
        }
        slack.moving_m = std::min(slack.moving_m, (std::sqrt(d2) - o.radius_m) - o.margin_m - moving_need);
      }
    } else {  // never, unless the vehicle model changes: then every region
      for (std::size_t j = 0; j < obstacles_; ++j) {
        const PredictedObstacle& o = predicted_[ku * obstacles_ + j];
        slack.moving_m = std::min(slack.moving_m, o.gap_m(s.position) - o.margin_m - moving_need);
      }
    }
    // The exact static slack only where it can matter: a new minimum, the last point (static_end_m),
    // the point the rollout stops at. Elsewhere the floor shows it changes nothing. A vehicle that
    // stands keeps the slack it had.
    const bool last = k + 1 == steps_;
    if (kDecide && slack.moving_m < 0.0) {
      break;  // unsafe: the static slack need not be known
    }
    if (s.position != exact_at) {
      // Deciding, the exact slack is needed only where the floor is below the margin.
      const double keep = kDecide ? 0.0 : slack.static_m;
      if ((kDecide || !last) && field_.clearance_floor_m(s.position) - static_need >= keep) {
        continue;
      }
      exact_at = s.position;
      exact_slack = field_.clearance_m(s.position) - static_need;
    }
    slack.static_end_m = exact_slack;
    slack.static_m = std::min(slack.static_m, exact_slack);
    if (kDecide && !slack.safe()) {
      break;
    }
  }
  return slack;
}

// A command is as safe as the best of its continuations; `command` becomes that continuation's
// first step (what the vehicle will really be told to do now).
SafetyFilter::Slack SafetyFilter::best_continuation(const VehicleState& state, VehicleCommand& command,
                                                    const Slack* bound) const {
  Slack best = rollout<false>(state, command, Continuation::kHold, bound);
  if (best.safe()) {
    return best;
  }
  Continuation best_how = Continuation::kHold;
  if (command.speed_mps <= 0.0) {
    return best;  // braking or turning first would do the same
  }
  const bool turning =
      std::abs(wrap_angle(command.heading_rad - state.heading_rad)) > params_.safety.filter_turn_gate_rad;
  for (const Continuation how : {Continuation::kBrake, Continuation::kTurnThenGo}) {
    if (how == Continuation::kTurnThenGo && !turning) {
      continue;  // already within the turn gate: the same as holding
    }
    const Slack s = rollout<false>(state, command, how, bound);
    if (s.safe() || better(s, best)) {
      best = s;
      best_how = how;
      if (s.safe()) {
        break;
      }
    }
  }
  if (best_how == Continuation::kTurnThenGo &&
      std::abs(wrap_angle(command.heading_rad - state.heading_rad)) > params_.safety.filter_turn_gate_rad) {
    command.speed_mps = 0.0;
  }
  return best;
}

bool SafetyFilter::safe(const VehicleState& state, VehicleCommand& command, bool* held_breaks_moving) const {
  // Deciding, a rollout checks a point's moving regions before its cells and stops at the first
  // breach: its moving slack is below 0 exactly when the breach is a moving one.
  const Slack held = rollout<true>(state, command, Continuation::kHold);
  if (held_breaks_moving != nullptr) {
    *held_breaks_moving = held.moving_m < 0.0;
  }
  if (held.safe()) {
    return true;
  }
  if (command.speed_mps <= 0.0) {
    return false;  // braking or turning first would do the same
  }
  if (rollout<true>(state, command, Continuation::kBrake).safe()) {
    return true;
  }
  if (std::abs(wrap_angle(command.heading_rad - state.heading_rad)) <= params_.safety.filter_turn_gate_rad) {
    return false;  // already within the turn gate: the same as holding
  }
  if (rollout<true>(state, command, Continuation::kTurnThenGo).safe()) {
    command.speed_mps = 0.0;  // turn first
    return true;
  }
  return false;
}

std::size_t SafetyFilter::build_fan(const VehicleCommand& desired, double vmax) {
  // The fan, cheapest deviation first: the first safe candidate is the closest safe one.
  const int half_fan = params_.safety.filter_fan_headings / 2;
  fan_.resize(static_cast<std::size_t>(params_.safety.filter_fan_headings) * 4 + 2);
  std::size_t n = 0;
  if (has_last_) {
    // The last command, held and braked: last step's plan, still safe unless the world changed,
    // which a fan around today's desired heading need not contain.
    const double dh = std::abs(wrap_angle(last_.heading_rad - desired.heading_rad));
    fan_[n++] = {dh + std::abs(last_.speed_mps - desired.speed_mps) / std::max(vmax, 1e-9), last_};
    fan_[n++] = {dh + std::abs(desired.speed_mps) / std::max(vmax, 1e-9), VehicleCommand{last_.heading_rad, 0.0}};
  }
  const double speeds[4] = {desired.speed_mps, 0.5 * vmax, vmax, 0.0};
  for (int k = -(half_fan - 1); k <= half_fan; ++k) {
    const double dh = k * kPi / static_cast<double>(half_fan);
    for (int j = 0; j < 4; ++j) {
      if (j > 0 && std::abs(speeds[j] - desired.speed_mps) < 1e-9) {
        continue;  // same as the desired speed
      }
      const double v = speeds[j];
      fan_[n++] = {std::abs(dh) + std::abs(v - desired.speed_mps) / std::max(vmax, 1e-9),
                   VehicleCommand{wrap_angle(desired.heading_rad + dh), v}};
    }
  }
  std::stable_sort(fan_.begin(), fan_.begin() + static_cast<std::ptrdiff_t>(n),
                   [](const FanCandidate& a, const FanCandidate& b) { return a.cost < b.cost; });
  return n;
}

VehicleCommand SafetyFilter::filter(const VehicleState& state, const VehicleCommand& desired, double vmax,
                                    bool& overridden) {
  overridden = false;
  VehicleCommand first = desired;
  const bool desired_safe = safe(state, first, &yielded_to_moving_);
  VehicleCommand best = first;
  bool found = false;
  std::size_t n = 0;
  const auto& sp = params_.safety;
  // The fan's first safe candidate, cheapest first (rollouts stop at the first unsafe point).
  auto first_safe_in_fan = [&](VehicleCommand& out) {
    for (std::size_t i = 0; i < n; ++i) {
      VehicleCommand c = fan_[i].command;
      if (safe(state, c)) {
        out = c;
        return true;
      }
    }
    return false;
  };
  // The comfort pass, when some moving obstacle's region is within reach (the first safe()
  // selected them): the closest command that keeps the comfort room from them too. The desired
  // command is judged by the moving obstacles alone (a passage narrower than the room between
  // static obstacles must not stop the vehicle); an alternative, which the vehicle would take only
  // for the room, must keep it from the static ones as well (making room from a moving obstacle
  // must not squeeze it against a static one).
  if (sp.filter_comfort_m > 0.0 && !danger_.regions.empty()) {
    room_ = Room::kMoving;
    VehicleCommand c = desired;
    if (desired_safe && safe(state, c)) {
      best = c;
      found = true;
    } else {
      // Leaving a safe desired command for more room from a moving obstacle is yielding to it (a
      // wait, not a local minimum).
      yielded_to_moving_ = yielded_to_moving_ || desired_safe;
      room_ = Room::kMovingAndStatic;
      n = build_fan(desired, vmax);
      found = first_safe_in_fan(best);
    }
    room_ = Room::kNone;
  }
  if (!found && desired_safe) {
    best = first;
    found = true;
  }
  if (!found) {
    if (n == 0) {
      n = build_fan(desired, vmax);
    }
    found = first_safe_in_fan(best);
  }
  found_safe_ = found;
  // None is safe: whole rollouts, and the best by the fallback order.
  if (!found) {
    best = desired;
    Slack best_slack = best_continuation(state, best);
    for (std::size_t i = 0; i < n; ++i) {
      VehicleCommand c = fan_[i].command;
      // Rollouts that cannot beat the best so far stop early (a branch and bound: the same choice).
      const Slack slack = best_continuation(state, c, &best_slack);
      if (better(slack, best_slack)) {
        best = c;
        best_slack = slack;
      }
    }
  }
  overridden = best.heading_rad != desired.heading_rad || best.speed_mps != desired.speed_mps;
  last_ = best;
  has_last_ = true;
  return best;
}

}  // namespace ridgeline::planning
