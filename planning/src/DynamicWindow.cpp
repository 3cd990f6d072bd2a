#include "ridgeline/planning/DynamicWindow.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "ridgeline/grid/Units.hpp"

namespace ridgeline::planning {

DynamicWindow::DynamicWindow(const DwaParams& params, const VehicleParams& vehicle, const StaticField& field,
                             double static_margin_m)
    : params_(params), vehicle_(vehicle), field_(field), static_margin_m_(static_margin_m) {}

namespace {

// The pose after `t` seconds on the arc of speed v and turn rate w from (p, h).
Position arc_point(const Position& p, double h, double v, double w, double t) {
  if (std::abs(w) < 1e-9) {
    return p + v * t * Position(std::cos(h), std::sin(h));
  }
  const double r = v / w;
  return p + r * Position(std::sin(h + w * t) - std::sin(h), -std::cos(h + w * t) + std::cos(h));
}

}  // namespace

VehicleCommand DynamicWindow::plan(const VehicleState& state, const Position& target, double dt_s,
                                   const std::vector<double>& times_s, const std::vector<PredictedObstacle>& predicted,
                                   std::size_t regions, double vmax) const {
  const double r0 = vehicle_.footprint_radius_m;
  const double v_lo = std::max(0.0, state.speed_mps - vehicle_.max_accel_mps2 * dt_s);
  const double v_hi = std::min(vmax, state.speed_mps + vehicle_.max_accel_mps2 * dt_s);
  const double w_max = vehicle_.max_turn_rate_radps;
  const int nv = std::max(2, params_.speed_samples);
  const int nw = std::max(2, params_.turn_samples);
  const std::size_t n = regions;
  if (predicted.size() < times_s.size() * n) {
    throw std::invalid_argument("DynamicWindow::plan: fewer predictions than rollout times x regions");
  }
  // Admissible: an arc that keeps the margins, or, where the vehicle is inside one already (the
  // start), that does not go deeper.
  double slack_now = field_.clearance_m(state.position) - r0 - static_margin_m_;
  for (std::size_t j = 0; j < n; ++j) {
    slack_now = std::min(slack_now, predicted[j].gap_m(state.position) - r0 - predicted[j].margin_m);
  }
  const double admissible = std::min(0.0, slack_now);
  double best = -std::numeric_limits<double>::infinity();
  VehicleCommand chosen{state.heading_rad, 0.0};
  bool any = false;
  double least_bad = -std::numeric_limits<double>::infinity();
  VehicleCommand escape{state.heading_rad, 0.0};
  for (int a = 0; a < nv; ++a) {
    const double v = v_lo + (v_hi - v_lo) * a / (nv - 1);
    for (int b = 0; b < nw; ++b) {
      const double w = -w_max + 2.0 * w_max * b / (nw - 1);
      // Along the arc: the smallest static gap beyond the margin until the arc first breaks it (Fox
      // et al.: an arc is admissible when the vehicle can stop before that point), and the smallest
      // moving gap beyond the margin over the whole horizon (obstacles keep coming: no stopping
      // makes up for it).
      double static_slack = std::numeric_limits<double>::infinity();
      double moving_slack = std::numeric_limits<double>::infinity();
      double break_s = std::numeric_limits<double>::infinity();
      Position end = state.position;
      for (std::size_t k = 0; k < times_s.size(); ++k) {
        const Position p = arc_point(state.position, state.heading_rad, v, w, times_s[k]);
        const double gap = field_.clearance_m(p) - r0 - static_margin_m_;
        static_slack = std::min(static_slack, gap);
        if (gap < admissible) {
          break_s = times_s[k];
          break;
        }
        end = p;
        for (std::size_t j = 0; j < n; ++j) {
          moving_slack = std::min(moving_slack, predicted[k * n + j].gap_m(p) - r0 - predicted[k * n + j].margin_m);
        }
      }
      const bool stoppable = v * v <= 2.0 * vehicle_.max_accel_mps2 * v * break_s;
      const double worst = std::min(static_slack, moving_slack);
      if (worst > least_bad) {
        least_bad = worst;
        escape = VehicleCommand{wrap_angle(state.heading_rad + w * dt_s), v};
      }
      if (!stoppable || moving_slack < admissible) {
        continue;  // not admissible
      }
      // Heading: how straight the arc's end faces the target, and how close it gets to it (the goal
      // distance of ROS's DWA), half each.
      const double end_heading = state.heading_rad + w * times_s.back();
      const Position to_target = target - end;
      const double error =
          to_target.norm() > 1e-9 ? std::abs(wrap_angle(std::atan2(to_target.y(), to_target.x()) - end_heading)) : 0.0;
      const double reach = (target - state.position).norm() + vmax * times_s.back();
      const double heading = 0.5 * (1.0 - error / kPi) + 0.5 * (reach > 0.0 ? 1.0 - to_target.norm() / reach : 1.0);
      // Clearance (Fox et al.'s dist(v, w)): how far the arc runs before it would break the static
      // margin, capped; an arc that stays clear scores full.
      const double room = std::isfinite(break_s) ? v * break_s : params_.clearance_cap_m;
      const double clearance = std::clamp(room, 0.0, params_.clearance_cap_m) / params_.clearance_cap_m;
      const double velocity = vmax > 0.0 ? v / vmax : 0.0;
      const double g =
          params_.heading_weight * heading + params_.clearance_weight * clearance + params_.velocity_weight * velocity;
      if (g > best) {
        best = g;
        chosen = VehicleCommand{wrap_angle(state.heading_rad + w * dt_s), v};
        any = true;
      }
    }
  }
  if (!any) {
    chosen = escape;  // no admissible arc: the one that keeps the most of the margins
  }
  return chosen;
}

}  // namespace ridgeline::planning
