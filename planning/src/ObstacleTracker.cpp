#include "ridgeline/planning/ObstacleTracker.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <Eigen/Cholesky>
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

// The direction of the principal axis of a scatter with second moments cxx, cxy and cyy (of a
// symmetric 2x2 matrix, in closed form) [rad].
double principal_angle(double cxx, double cxy, double cyy) { return 0.5 * std::atan2(2.0 * cxy, cxx - cyy); }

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
  update_weave(t, measured);
}

namespace {

constexpr double kTwoPi = 6.283185307179586;
constexpr int kMaxPathPoints = 256;
constexpr int kMaxWavenumbers = 256;  // of the grid searched

// A sinusoid fitted across the line through `mean` at `angle`, its wavenumber searched over
// [k_lo, k_hi]: the path (its rms), the points' span along the line, and whether the best
// wavenumber lay inside the grid (a minimum, not the grid's end).
struct AxisFit {
  WeavePath path;
  double span_m{0.0};
  bool interior{false};
  bool ok{false};
};

AxisFit fit_about_axis(const Position* points, int n, const Position& mean, double angle, double k_lo, double k_hi) {
  AxisFit out;
  const Position u(std::cos(angle), std::sin(angle));
  const Position across(-u.y(), u.x());
  std::array<double, kMaxPathPoints> s;
  std::array<double, kMaxPathPoints> l;
  double s_lo = std::numeric_limits<double>::infinity();
  double s_hi = -s_lo;
  // The sums of the basis [sin, cos, 1, s] that do not depend on the wavenumber.
  double ss = 0.0;
  double s1 = 0.0;
  double l1 = 0.0;
  double sl = 0.0;
  double ll = 0.0;
  for (int i = 0; i < n; ++i) {
    const Position d = points[i] - mean;
    s[i] = u.dot(d);
    l[i] = across.dot(d);
    s_lo = std::min(s_lo, s[i]);
    s_hi = std::max(s_hi, s[i]);
    s1 += s[i];
    ss += s[i] * s[i];
    l1 += l[i];
    sl += s[i] * l[i];
    ll += l[i] * l[i];
  }
  out.span_m = s_hi - s_lo;
  if (!(k_hi > k_lo) || !(out.span_m > 0.0)) {
    return out;
  }
  // Steps of the wavenumber that shift the phase at the span's ends by at most 0.2 rad.
  const double dk = std::min(0.05, 0.4 / out.span_m);
  struct Fit {
    Eigen::Vector4d beta{Eigen::Vector4d::Zero()};
    double sse{std::numeric_limits<double>::infinity()};
  };
  // The least-squares fit from sin(k s_i) and cos(k s_i).
  const auto solve = [&](const double* sn, const double* cs) {
    double a00 = 0.0, a01 = 0.0, a02 = 0.0, a03 = 0.0, a11 = 0.0, a12 = 0.0, a13 = 0.0, r0 = 0.0, r1 = 0.0;
    for (int i = 0; i < n; ++i) {
      a00 += sn[i] * sn[i];
      a01 += sn[i] * cs[i];
      a02 += sn[i];
      a03 += sn[i] * s[i];
      a11 += cs[i] * cs[i];
      a12 += cs[i];
      a13 += cs[i] * s[i];
      r0 += sn[i] * l[i];
      r1 += cs[i] * l[i];
    }
    Eigen::Matrix4d a;
    a << a00, a01, a02, a03, a01, a11, a12, a13, a02, a12, n, s1, a03, a13, s1, ss;
    const Eigen::Vector4d r(r0, r1, l1, sl);
    Fit f;
    const Eigen::LDLT<Eigen::Matrix4d> ldlt(a);
    if (ldlt.info() != Eigen::Success || !ldlt.isPositive()) {
      return f;
    }
    f.beta = ldlt.solve(r);
    f.sse = std::max(0.0, ll - f.beta.dot(r));
    return f;
  };
  // Every wavenumber of the grid, sin and cos by rotation (two sincos a point, not one a step).
  std::array<double, kMaxPathPoints> sn;
  std::array<double, kMaxPathPoints> cs;
  std::array<double, kMaxPathPoints> rs;
  std::array<double, kMaxPathPoints> rc;
  for (int i = 0; i < n; ++i) {
    sn[i] = std::sin(k_lo * s[i]);
    cs[i] = std::cos(k_lo * s[i]);
    rs[i] = std::sin(dk * s[i]);
    rc[i] = std::cos(dk * s[i]);
  }
  std::array<double, kMaxWavenumbers> sse;
  const int m = std::min(1 + static_cast<int>(std::ceil((k_hi - k_lo) / dk)), kMaxWavenumbers);
  int best = -1;
  for (int j = 0; j < m; ++j) {
    sse[static_cast<std::size_t>(j)] = solve(sn.data(), cs.data()).sse;
    if (best < 0 || sse[static_cast<std::size_t>(j)] < sse[static_cast<std::size_t>(best)]) {
      best = j;
    }
    for (int i = 0; i < n; ++i) {
      const double sn_next = sn[i] * rc[i] + cs[i] * rs[i];
      cs[i] = cs[i] * rc[i] - sn[i] * rs[i];
      sn[i] = sn_next;
    }
  }
  if (best < 0 || !std::isfinite(sse[static_cast<std::size_t>(best)])) {
    return out;
  }
  // The parabola's vertex through the best and its neighbours, then the fit there exactly.
  double offset = 0.0;
  out.interior = best > 0 && best + 1 < m;
  if (out.interior) {
    const double e0 = sse[static_cast<std::size_t>(best - 1)];
    const double e1 = sse[static_cast<std::size_t>(best)];
    const double e2 = sse[static_cast<std::size_t>(best + 1)];
    const double curvature = e0 - 2.0 * e1 + e2;
    if (curvature > 0.0) {
      offset = std::clamp(0.5 * (e0 - e2) / curvature, -0.5, 0.5);
    }
  }
  const double k = k_lo + (best + offset) * dk;
  for (int i = 0; i < n; ++i) {
    sn[i] = std::sin(k * s[i]);
    cs[i] = std::cos(k * s[i]);
  }
  const Fit fit = solve(sn.data(), cs.data());
  if (!std::isfinite(fit.sse)) {
    return out;
  }
  out.path.origin = mean;
  out.path.axis = u;
  out.path.k_radpm = k;
  out.path.a_m = fit.beta(0);
  out.path.b_m = fit.beta(1);
  out.path.c_m = fit.beta(2);
  out.path.d = fit.beta(3);
  out.path.rms_m = std::sqrt(fit.sse / n);
  out.ok = true;
  return out;
}

}  // namespace

WeavePath fit_weave_path(const Position* points, int count, double noise_m, const WeavePath& previous) {
  const int n = std::min(count, kMaxPathPoints);
  if (n < 16) {
    return {};
  }
  // The principal line of the points, about their mean.
  Position mean = Position::Zero();
  for (int i = 0; i < n; ++i) {
    mean += points[i];
  }
  mean /= n;
  double cxx = 0.0;
  double cxy = 0.0;
  double cyy = 0.0;
  for (int i = 0; i < n; ++i) {
    const Position d = points[i] - mean;
    cxx += d.x() * d.x();
    cxy += d.x() * d.y();
    cyy += d.y() * d.y();
  }
  double angle = principal_angle(cxx, cxy, cyy);
  constexpr double kLongestM = 20.0;
  constexpr double kShortestM = 3.0;
  // The whole range of wavelengths, or the previous fit's neighbourhood (within 15 %).
  double k_lo = kTwoPi / kLongestM;
  double k_hi = kTwoPi / kShortestM;
  const bool local = previous.fitted();
  if (local) {
    k_lo = std::max(k_lo, previous.k_radpm * 0.85);
    k_hi = std::min(k_hi, previous.k_radpm * 1.15);
    angle = std::atan2(previous.axis.y(), previous.axis.x());  // already turned to its tilt
  }
  AxisFit fit = fit_about_axis(points, n, mean, angle, k_lo, k_hi);
  // The principal line of a stretch of sinusoid that is not a whole number of periods is tilted
  // against the sinusoid's own: turned by the fitted tilt, and fitted again near the wavenumber
  // found (twice), when that fits better. A large tilt is no principal line's error but a wrong
  // wavenumber's.
  for (int pass = 0; pass < 2 && fit.ok && std::abs(fit.path.d) < 0.35 && std::abs(fit.path.d) > 0.01; ++pass) {
    const double k = fit.path.k_radpm;
    const AxisFit again = fit_about_axis(points, n, mean, angle + std::atan(fit.path.d),
                                         std::max(kTwoPi / kLongestM, 0.9 * k), std::min(kTwoPi / kShortestM, 1.1 * k));
    if (!again.ok || !(again.path.rms_m < fit.path.rms_m)) {
      break;
    }
    angle += std::atan(fit.path.d);
    const bool interior = fit.interior;
    fit = again;
    fit.interior = interior;
  }
  if (!fit.ok) {
    return {};
  }
  const WeavePath& w = fit.path;
  const double amp = w.amplitude_m();
  // The residual the sensor's noise leaves: across the path, and along it times the path's slope
  // (the RMS of a k cos(k s) is a k / sqrt 2), 1.5 times, and 2 cm for the model's own error.
  const double slope = amp * w.k_radpm;
  const double max_rms_m = 1.5 * noise_m * std::sqrt(1.0 + 0.5 * slope * slope) + 0.02;
  // A best wavenumber at the grid's end is no minimum found (the sum of squares still falls beyond
  // it), unless the grid was cut to the previous fit's neighbourhood. Less than kWeaveMinPeriods of
  // a period leaves the wavelength and the amplitude undetermined.
  if (!(fit.interior || local) || !(w.rms_m <= max_rms_m) || amp < 0.15 || w.rms_m > 0.25 * amp ||
      fit.span_m < kWeaveMinPeriods * kTwoPi / w.k_radpm) {
    return {};
  }
  return w;
}

void ObstacleTracker::update_weave(Track& t, const Position& measured) const {
  constexpr int kPath = static_cast<int>(std::tuple_size<decltype(t.path)>::value);
  // The path is kept from the first measurement, and fitted while the track sways.
  const bool sways = t.sway_axis.squaredNorm() > 0.0;
  if (!sways) {
    t.weave = WeavePath{};
  }
  const double noise = std::max(params_.position_noise_m, 0.01);
  if (t.weave.fitted()) {
    // How far the measurement lies from the path: across the axis, over the path's slope there.
    const WeavePath& w = t.weave;
    const double s = w.along_m(measured);
    const double miss = std::abs(w.lateral_m(s) - w.across_m(measured)) / std::sqrt(1.0 + w.slope(s) * w.slope(s));
    if (miss > 4.0 * noise + 3.0 * w.rms_m + 0.1) {
      t.weave = WeavePath{};  // it left the path: refitted from the points to come
    }
  }
  if (t.path_size > 0 &&
      (measured - t.path[static_cast<std::size_t>((t.path_next - 1 + kPath) % kPath)]).norm() < kWeavePathStepM) {
    return;
  }
  t.path[static_cast<std::size_t>(t.path_next)] = measured;
  t.path_next = (t.path_next + 1) % kPath;
  t.path_size = std::min(t.path_size + 1, kPath);
  if (++t.path_unfitted < kWeaveRefitPoints || !sways) {
    return;
  }
  t.path_unfitted = 0;
  t.weave = fit_weave_path(t.path.data(), t.path_size, noise, t.weave);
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
  // The principal direction of the positions' scatter.
  const double angle = principal_angle(c(0, 0), c(0, 1), c(1, 1));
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
