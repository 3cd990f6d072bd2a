#include "ridgeline/planning/ObstacleTracker.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <Eigen/LU>

namespace ridgeline::planning {

namespace {

// Square root of the larger eigenvalue of the symmetric 2x2 block of `p` at (i, i).
double largest_sigma(const Eigen::Matrix4d& p, int i) {
  const double a = p(i, i);
  const double c = p(i + 1, i + 1);
  const double b = p(i, i + 1);
  const double mean = 0.5 * (a + c);
  const double spread = std::sqrt(0.25 * (a - c) * (a - c) + b * b);
  return std::sqrt(std::max(0.0, mean + spread));
}

}  // namespace

double ObstacleTracker::Track::position_sigma_m() const { return largest_sigma(p, 0); }
double ObstacleTracker::Track::velocity_sigma_mps() const { return largest_sigma(p, 2); }

ObstacleTracker::ObstacleTracker(const SensingParams& params) : params_(params) {}

void ObstacleTracker::predict(Track& track, double t_s) const {
  const double dt = t_s - track.t_s;
  if (!(dt > 0.0)) {
    return;
  }
  // Discrete white-acceleration noise (Bar-Shalom): per axis [dt^4/4, dt^3/2; dt^3/2, dt^2] q.
  const double q = params_.accel_noise_mps2 * params_.accel_noise_mps2;
  const double a = 0.25 * dt * dt * dt * dt * q;
  const double b = 0.5 * dt * dt * dt * q;
  const double c = dt * dt * q;
  // x = F x and P = F P F^T + Q for F = [I dt I; 0 I], written out: the terms a dense product adds
  // are exact zeros, so this is its result to the bit, at a fifth of the arithmetic.
  Eigen::Vector4d& x = track.x;
  x(0) += dt * x(2);
  x(1) += dt * x(3);
  Eigen::Matrix4d& p = track.p;
  for (int j = 0; j < 4; ++j) {  // F P: rows 0 and 1 gain dt x rows 2 and 3
    p(0, j) = p(0, j) + dt * p(2, j);
    p(1, j) = p(1, j) + dt * p(3, j);
  }
  for (int i = 0; i < 4; ++i) {  // (F P) F^T: columns 0 and 1 gain dt x columns 2 and 3
    p(i, 0) = p(i, 0) + dt * p(i, 2);
    p(i, 1) = p(i, 1) + dt * p(i, 3);
  }
  p(0, 0) += a;
  p(1, 1) += a;
  p(0, 2) += b;
  p(2, 0) += b;
  p(1, 3) += b;
  p(3, 1) += b;
  p(2, 2) += c;
  p(3, 3) += c;
  track.t_s = t_s;
}

void ObstacleTracker::measure(int id, double t_s, const Position& measured) {
  auto it = std::find_if(tracks_.begin(), tracks_.end(), [id](const Track& t) { return t.id == id; });
  if (it != tracks_.end()) {
    predict(*it, t_s);  // only this one: the others wait for advance() (a sensor sweep is O(n), not O(n^2))
  }
  // The measurement variance, at least (1 cm)^2: an exact sensor would make the filter a two-point
  // difference whose velocity rings at every turn.
  const double r = std::max(params_.position_noise_m * params_.position_noise_m, 1e-4);
  if (it == tracks_.end()) {
    Track t;
    t.id = id;
    t.t_s = t_s;
    t.x << measured.x(), measured.y(), 0.0, 0.0;
    t.p = Eigen::Matrix4d::Zero();
    t.p(0, 0) = t.p(1, 1) = r;
    t.p(2, 2) = t.p(3, 3) = 4.0;  // (2 m/s)^2: the obstacles move at up to about that
    t.last_measured_s = t_s;
    t.measurements = 1;
    // The same obstacle seen again: where it was seen to turn back still holds.
    if (const auto m = remembered(id); m != remembered_.end()) {
      t.turn_points = m->turn_points;
      t.turn_point_count = m->turn_point_count;
      t.turn_speed_mps = m->turn_speed_mps;
    }
    tracks_.push_back(t);
    return;
  }
  Track& t = *it;
  // H = [I 0]: the innovation covariance is the position block plus R.
  const Eigen::Vector2d innovation = measured - t.x.head<2>();
  Eigen::Matrix2d s = t.p.topLeftCorner<2, 2>();
  s(0, 0) += r;
  s(1, 1) += r;
  const Eigen::Matrix<double, 4, 2> gain = t.p.leftCols<2>() * s.inverse();
  t.x += gain * innovation;
  const Eigen::Matrix4d p = t.p;
  t.p = p - gain * p.topRows<2>();
  t.p = 0.5 * (t.p + t.p.transpose());  // stays symmetric against rounding
  t.last_measured_s = t_s;
  ++t.measurements;
  update_turn_rate(t);
  update_sway(t);
}

bool ObstacleTracker::Track::sway(Position& axis, double& low, double& high) const {
  axis = Position::Zero();
  low = high = 0.0;
  if (sway_axis.squaredNorm() == 0.0) {
    return false;
  }
  const Position across(-sway_axis.y(), sway_axis.x());
  const double now = across.dot(position() - sway_centre);
  axis = sway_axis;
  low = std::min(0.0, sway_min_m - now);
  high = std::max(0.0, sway_max_m - now);
  return true;
}

void ObstacleTracker::update_turn_points(Track& t, const Position& then) {
  const Position now = t.velocity();
  const double speeds = now.norm() * then.norm();
  if (now.norm() < 0.3 || then.norm() < 0.3 || now.dot(then) > -0.7071 * speeds) {
    return;
  }
  // The farthest the trail got along the old direction over the last 2 s: where it turned.
  const Position dir = then.normalized();
  Position turned = t.position();
  double best = -std::numeric_limits<double>::infinity();
  for (int i = 0; i < t.trail_size; ++i) {
    const Eigen::Vector3d& s = t.trail_back(i);
    if (t.t_s - s(0) > 2.0) {
      break;
    }
    const double along = dir.dot(s.tail<2>());
    if (along > best) {
      best = along;
      turned = s.tail<2>();
    }
  }
  t.turn_speed_mps = then.norm();
  for (int i = 0; i < t.turn_point_count; ++i) {
    if ((t.turn_points[static_cast<std::size_t>(i)] - turned).norm() < 1.5) {
      t.turn_points[static_cast<std::size_t>(i)] = turned;  // the same place, seen again
      return;
    }
  }
  if (t.turn_point_count == 2) {
    t.turn_points[0] = t.turn_points[1];  // the older one goes
    t.turn_point_count = 1;
  }
  t.turn_points[static_cast<std::size_t>(t.turn_point_count++)] = turned;
}

void ObstacleTracker::update_sway(Track& t) {
  constexpr int kTrail = static_cast<int>(std::tuple_size<decltype(t.trail)>::value);
  t.trail[static_cast<std::size_t>(t.trail_next)] = Eigen::Vector3d(t.t_s, t.x(0), t.x(1));
  t.trail_next = (t.trail_next + 1) % kTrail;
  t.trail_size = std::min(t.trail_size + 1, kTrail);
  t.sway_axis = Position::Zero();
  if (t.trail_back(0)(0) - t.trail_back(t.trail_size - 1)(0) + 1e-9 < kSwayMinSpanS) {
    return;
  }
  // One pass for the mean and the scatter, about the newest position (a local origin: no
  // cancellation of large coordinates).
  const Position origin = t.trail_back(0).tail<2>();
  double sx = 0.0;
  double sy = 0.0;
  double sxx = 0.0;
  double sxy = 0.0;
  double syy = 0.0;
  for (int i = 0; i < t.trail_size; ++i) {
    const double x = t.trail_back(i)(1) - origin.x();
    const double y = t.trail_back(i)(2) - origin.y();
    sx += x;
    sy += y;
    sxx += x * x;
    sxy += x * y;
    syy += y * y;
  }
  const double n = t.trail_size;
  const Position mean = origin + Position(sx / n, sy / n);
  Eigen::Matrix2d c;
  c << sxx - sx * sx / n, sxy - sx * sy / n, sxy - sx * sy / n, syy - sy * sy / n;
  // The principal direction of the positions' scatter (of a symmetric 2x2 matrix, in closed form).
  const double angle = 0.5 * std::atan2(2.0 * c(0, 1), c(0, 0) - c(1, 1));
  const Position dir(std::cos(angle), std::sin(angle));
  const Position across(-dir.y(), dir.x());
  double lo = std::numeric_limits<double>::infinity();
  double hi = -lo;
  for (int i = 0; i < t.trail_size; ++i) {
    const double l = across.dot(t.trail_back(i).tail<2>() - mean);
    lo = std::min(lo, l);
    hi = std::max(hi, l);
  }
  if (hi - lo < kSwayMinWidthM) {
    return;
  }
  t.sway_axis = dir;
  t.sway_centre = mean;
  t.sway_min_m = lo;
  t.sway_max_m = hi;
}

double turn_rate(const Position& now, const Position& then, double dt_s) {
  if (!(dt_s > 0.0) || now.norm() < 0.2 || then.norm() < 0.2) {
    return 0.0;
  }
  return std::atan2(then.x() * now.y() - then.y() * now.x(), then.dot(now)) / dt_s;
}

// The turn rate since the newest update at least kTurnBaselineS old (a long baseline: between
// single updates a 5 cm noise turns a 1 m/s estimate by about a radian per second).
void ObstacleTracker::update_turn_rate(Track& t) const {
  constexpr int kRing = static_cast<int>(std::tuple_size<decltype(t.history)>::value);
  t.history[static_cast<std::size_t>(t.history_next)] = Eigen::Vector3d(t.t_s, t.x(2), t.x(3));
  t.history_next = (t.history_next + 1) % kRing;
  t.history_size = std::min(t.history_size + 1, kRing);
  t.turn_rate_rps = 0.0;
  for (int i = 1; i < t.history_size; ++i) {
    const Eigen::Vector3d& h = t.history[static_cast<std::size_t>((t.history_next - 1 - i + kRing) % kRing)];
    const double dt = t.t_s - h(0);
    if (dt + 1e-9 >= kTurnBaselineS) {
      t.turn_rate_rps = turn_rate(t.velocity(), Position(h(1), h(2)), dt);
      update_turn_points(t, Position(h(1), h(2)));
      return;
    }
  }
}

void ObstacleTracker::advance(double t_s) {
  for (Track& t : tracks_) {
    predict(t, t_s);
  }
  const auto stale = [&](const Track& t) { return t_s - t.last_measured_s > params_.track_timeout_s; };
  for (const Track& t : tracks_) {
    if (stale(t) && t.turn_point_count > 0) {
      const Remembered r{t.id, t.turn_points, t.turn_point_count, t.turn_speed_mps};
      if (const auto m = remembered(t.id); m != remembered_.end()) {
        *m = r;
      } else {
        remembered_.push_back(r);
      }
    }
  }
  tracks_.erase(std::remove_if(tracks_.begin(), tracks_.end(), stale), tracks_.end());
}

std::vector<ObstacleTracker::Remembered>::iterator ObstacleTracker::remembered(int id) {
  return std::find_if(remembered_.begin(), remembered_.end(), [id](const Remembered& r) { return r.id == id; });
}

const ObstacleTracker::Track* ObstacleTracker::find(int id) const {
  const auto it = std::find_if(tracks_.begin(), tracks_.end(), [id](const Track& t) { return t.id == id; });
  return it == tracks_.end() ? nullptr : &*it;
}

ObstacleSensor::ObstacleSensor(const SensingParams& params) : params_(params), tracker_(params), noise_(params.seed) {}

void ObstacleSensor::sense(double t_s, const Position& vehicle, const std::vector<MovingObstacle>& obstacles,
                           const std::vector<Position>& truth) {
  // A small tolerance: t_s is step_index * dt, the schedule a sum of periods.
  if (t_s + 1e-9 >= next_measurement_s_) {
    for (std::size_t i = 0; i < obstacles.size(); ++i) {
      const double dx = noise_.normal(0.0, params_.position_noise_m);
      const double dy = noise_.normal(0.0, params_.position_noise_m);  // drawn for every obstacle: repeatable
      if ((truth[i] - vehicle).norm() <= params_.range_m) {
        tracker_.measure(static_cast<int>(i), t_s, truth[i] + Position(dx, dy));
      }
    }
    next_measurement_s_ = t_s + 1.0 / params_.rate_hz;
  }
  tracker_.advance(t_s);
}

}  // namespace ridgeline::planning
