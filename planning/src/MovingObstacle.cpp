#include "ridgeline/planning/MovingObstacle.hpp"

#include <algorithm>
#include <cmath>

namespace ridgeline::planning {

const char* to_string(MotionModel model) {
  switch (model) {
    case MotionModel::kConstantVelocity:
      return "constant_velocity";
    case MotionModel::kReciprocal:
      return "reciprocal";
    case MotionModel::kSinusoidal:
      return "sinusoidal";
  }
  return "unknown";
}

const EnumNames<MotionModel>& motion_model_names() {
  static const auto table =
      enum_names({MotionModel::kConstantVelocity, MotionModel::kReciprocal, MotionModel::kSinusoidal});
  return table;
}

Expected<MotionModel> motion_model_from_string(const std::string& word) {
  return parse_enum(motion_model_names(), word, "model");
}

namespace {

constexpr double kTwoPi = 6.283185307179586;

// Arc length along from->to at time t and its rate (+speed or -speed) for back-and-forth motion.
void reciprocal_arc(const MovingObstacle& o, double t, double length, double& s, double& rate) {
  if (length <= 0.0 || o.speed_mps <= 0.0) {
    s = 0.0;
    rate = 0.0;
    return;
  }
  const double u = std::fmod(std::max(0.0, (t + o.phase_s) * o.speed_mps), 2.0 * length);
  if (u <= length) {
    s = u;
    rate = o.speed_mps;
  } else {
    s = 2.0 * length - u;
    rate = -o.speed_mps;
  }
}

}  // namespace

Position MovingObstacle::position(double t_s) const {
  const Position d = to - from;
  const double length = d.norm();
  const Position dir = length > 0.0 ? Position(d / length) : Position(1.0, 0.0);
  switch (model) {
    case MotionModel::kConstantVelocity:
      return from + (t_s + phase_s) * speed_mps * dir;
    case MotionModel::kReciprocal: {
      double s = 0.0;
      double rate = 0.0;
      reciprocal_arc(*this, t_s, length, s, rate);
      return from + s * dir;
    }
    case MotionModel::kSinusoidal: {
      double s = 0.0;
      double rate = 0.0;
      reciprocal_arc(*this, t_s, length, s, rate);
      const Position normal(-dir.y(), dir.x());
      const double k = wavelength_m > 0.0 ? kTwoPi / wavelength_m : 0.0;
      return from + s * dir + amplitude_m * std::sin(k * s) * normal;
    }
  }
  return from;
}

Position MovingObstacle::velocity(double t_s) const {
  const Position d = to - from;
  const double length = d.norm();
  const Position dir = length > 0.0 ? Position(d / length) : Position(1.0, 0.0);
  switch (model) {
    case MotionModel::kConstantVelocity:
      return speed_mps * dir;
    case MotionModel::kReciprocal: {
      double s = 0.0;
      double rate = 0.0;
      reciprocal_arc(*this, t_s, length, s, rate);
      return rate * dir;
    }
    case MotionModel::kSinusoidal: {
      double s = 0.0;
      double rate = 0.0;
      reciprocal_arc(*this, t_s, length, s, rate);
      const Position normal(-dir.y(), dir.x());
      const double k = wavelength_m > 0.0 ? kTwoPi / wavelength_m : 0.0;
      return rate * (dir + amplitude_m * k * std::cos(k * s) * normal);
    }
  }
  return Position::Zero();
}

ClosestApproach closest_approach(const Position& rel_position, const Position& rel_velocity, double horizon_s) {
  ClosestApproach ca;
  const double vv = rel_velocity.squaredNorm();
  double t = 0.0;
  if (vv > 1e-12) {
    t = std::clamp(-rel_position.dot(rel_velocity) / vv, 0.0, std::max(horizon_s, 0.0));
  }
  ca.time_s = t;
  ca.distance_m = (rel_position + t * rel_velocity).norm();
  return ca;
}

}  // namespace ridgeline::planning
