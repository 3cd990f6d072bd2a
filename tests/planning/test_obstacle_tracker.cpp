// The obstacle sensor and its constant-velocity Kalman filter (ObstacleTracker.hpp).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include <Eigen/LU>

#include "ridgeline/grid/Random.hpp"
#include "ridgeline/planning/ObstacleTracker.hpp"

namespace ridgeline::planning {
namespace {

constexpr double kTwoPi = 6.283185307179586;

// Measures obstacle 0 and obstacle 1 at t with the sensor's noise (drawn y first, as gcc evaluated
// the arguments when the tests were written).
void measure_pair(ObstacleTracker& tracker, Random& noise, double sigma, double t, const MovingObstacle& first,
                  const MovingObstacle& second) {
  for (int id : {0, 1}) {
    const double ny = noise.normal(0.0, sigma);
    const double nx = noise.normal(0.0, sigma);
    tracker.measure(id, t, (id == 0 ? first : second).position(t) + Position(nx, ny));
  }
}

// An obstacle moving by `model` from `from` towards `to`.
MovingObstacle line_obstacle(MotionModel model, const Position& from, const Position& to, double speed_mps) {
  MovingObstacle o;
  o.model = model;
  o.from = from;
  o.to = to;
  o.speed_mps = speed_mps;
  return o;
}

// A reciprocal obstacle on a 10 m line at 1 m/s.
MovingObstacle shuttle_obstacle() {
  return line_obstacle(MotionModel::kReciprocal, Position(2.0, 1.0), Position(8.0, 9.0), 1.0);
}

// A sinusoidal obstacle along the diagonal at 0.8 m/s, 1 m either side, every 5 m.
MovingObstacle weaving_obstacle() {
  MovingObstacle weaving = line_obstacle(MotionModel::kSinusoidal, Position(0.0, 0.0), Position(30.0, 30.0), 0.8);
  weaving.amplitude_m = 1.0;
  weaving.wavelength_m = 5.0;
  return weaving;
}

// Measures `o` (id 0) and an obstacle going straight on from its start (id 1) at step k of 0.1 s,
// with the sensor's noise.
void measure_with_straight(ObstacleTracker& tracker, Random& noise, const SensingParams& params,
                           const MovingObstacle& o, int k) {
  MovingObstacle straight = o;
  straight.model = MotionModel::kConstantVelocity;
  measure_pair(tracker, noise, params.position_noise_m, 0.1 * k, o, straight);
}

// The shuttle and the straight one at steps [from, to].
void measure_shuttle(ObstacleTracker& tracker, Random& noise, const SensingParams& params, int from, int to) {
  for (int k = from; k <= to; ++k) {
    measure_with_straight(tracker, noise, params, shuttle_obstacle(), k);
  }
}

// An obstacle at constant velocity measured with noise at 10 Hz: the estimate converges to the
// true velocity, and its position error falls below the measurement noise.
TEST(ObstacleTracker, ConstantVelocityIsEstimatedFromNoisyPositions) {
  SensingParams params;
  params.position_noise_m = 0.1;
  ObstacleTracker tracker(params);
  Random noise(7);
  const Position p0(2.0, -1.0);
  const Position v(0.8, -0.3);
  double raw_error = 0.0;
  double filtered_error = 0.0;
  int late = 0;
  for (int k = 0; k <= 100; ++k) {
    const double t = 0.1 * k;
    const Position truth = p0 + t * v;
    const double nx = noise.normal(0.0, params.position_noise_m);
    const double ny = noise.normal(0.0, params.position_noise_m);
    const Position measured = truth + Position(nx, ny);
    tracker.measure(3, t, measured);
    if (k >= 50) {
      raw_error += (measured - truth).squaredNorm();
      filtered_error += (tracker.find(3)->position() - truth).squaredNorm();
      ++late;
    }
  }
  const ObstacleTracker::Track* track = tracker.find(3);
  ASSERT_NE(track, nullptr);
  EXPECT_EQ(track->measurements, 101);
  EXPECT_NEAR(track->velocity().x(), v.x(), 0.1);
  EXPECT_NEAR(track->velocity().y(), v.y(), 0.1);
  EXPECT_LT(std::sqrt(filtered_error / late), 0.6 * std::sqrt(raw_error / late));  // smoother than the raw data
  // Predicted ahead without a measurement, it follows the motion, less sure of it.
  const double variance = track->p(0, 0);
  tracker.advance(10.5);
  EXPECT_NEAR(tracker.find(3)->position().x(), (p0 + 10.5 * v).x(), 0.2);
  EXPECT_GT(tracker.find(3)->p(0, 0), variance);
}

// The tracker against the textbook filter written with dense matrices (F, Q, H, K as in
// Bar-Shalom), at irregular times, with predictions between measurements: the same estimate.
TEST(ObstacleTracker, IsTheTextbookConstantVelocityKalmanFilter) {
  SensingParams params;
  params.position_noise_m = 0.07;
  params.accel_noise_mps2 = 0.8;
  params.track_timeout_s = 100.0;
  ObstacleTracker tracker(params);
  Random noise(21);
  const double r = params.position_noise_m * params.position_noise_m;
  const double q = params.accel_noise_mps2 * params.accel_noise_mps2;
  Eigen::Vector4d x = Eigen::Vector4d::Zero();
  Eigen::Matrix4d p = Eigen::Matrix4d::Zero();
  double t_prev = 0.0;
  double t = 0.0;
  auto predict = [&](double to) {
    const double dt = to - t_prev;
    Eigen::Matrix4d f = Eigen::Matrix4d::Identity();
    f(0, 2) = f(1, 3) = dt;
    Eigen::Matrix4d qm = Eigen::Matrix4d::Zero();
    qm(0, 0) = qm(1, 1) = 0.25 * dt * dt * dt * dt * q;
    qm(0, 2) = qm(2, 0) = qm(1, 3) = qm(3, 1) = 0.5 * dt * dt * dt * q;
    qm(2, 2) = qm(3, 3) = dt * dt * q;
    x = f * x;
    p = f * p * f.transpose() + qm;
    t_prev = to;
  };
  for (int k = 0; k < 60; ++k) {
    t += noise.uniform(0.05, 0.3);
    const Position truth(1.0 + 0.7 * t, -2.0 + 0.4 * t + 0.1 * std::sin(t));
    const double ny = noise.normal(0.0, params.position_noise_m);  // drawn first, as gcc evaluated the arguments
    const double nx = noise.normal(0.0, params.position_noise_m);
    const Position measured = truth + Position(nx, ny);
    tracker.measure(0, t, measured);
    if (k == 0) {
      x << measured.x(), measured.y(), 0.0, 0.0;
      p.diagonal() << r, r, 4.0, 4.0;
      t_prev = t;
    } else {
      predict(t);
      Eigen::Matrix<double, 2, 4> h = Eigen::Matrix<double, 2, 4>::Zero();
      h(0, 0) = h(1, 1) = 1.0;
      const Eigen::Matrix2d s = h * p * h.transpose() + r * Eigen::Matrix2d::Identity();
      const Eigen::Matrix<double, 4, 2> gain = p * h.transpose() * s.inverse();
      x += gain * (measured - h * x);
      p = (Eigen::Matrix4d::Identity() - gain * h) * p;
    }
    if (k % 3 == 0) {  // a prediction between measurements, as every simulation step makes
      const double between = t + 0.04;
      tracker.advance(between);
      predict(between);
      t = between;
    }
    const ObstacleTracker::Track* track = tracker.find(0);
    ASSERT_NE(track, nullptr);
    for (int i = 0; i < 4; ++i) {
      ASSERT_NEAR(track->x(i), x(i), 1e-12 * (1.0 + std::abs(x(i)))) << k;
      for (int j = 0; j < 4; ++j) {
        ASSERT_NEAR(track->p(i, j), p(i, j), 1e-12 * (1.0 + std::abs(p(i, j)))) << k << " " << i << j;
      }
    }
  }
}

// A weaving obstacle (a sinusoidal one, measured with noise) shows a sway: its main direction is
// that of its line, its band the amplitude either side, and where it is in the band now; a straight
// one shows none, nor does a track younger than kSwayMinSpanS.
TEST(ObstacleTracker, SwayOfAWeavingTrackAndNoneOfAStraightOne) {
  SensingParams params;
  const MovingObstacle weaving = weaving_obstacle();
  ObstacleTracker tracker(params);
  Random noise(4);
  Position axis;
  double low = 0.0;
  double high = 0.0;
  for (int k = 0; k <= 80; ++k) {
    measure_with_straight(tracker, noise, params, weaving, k);
    if (k == 25) {
      EXPECT_FALSE(tracker.find(0)->sway(axis, low, high));  // 2.5 s: too young
    }
  }
  ASSERT_TRUE(tracker.find(0)->sway(axis, low, high));
  EXPECT_GT(std::abs(axis.dot(Position(1.0, 1.0).normalized())), 0.95);  // along its line
  // The band around the track: about 2 x the amplitude wide (6.4 s of a 5 m wavelength at 0.8 m/s
  // covers every phase), and it holds where the obstacle is now.
  EXPECT_NEAR(high - low, 2.0, 0.35);
  EXPECT_LE(low, 0.0);
  EXPECT_GE(high, 0.0);
  const Position across(-axis.y(), axis.x());
  const Position line_point =
      Position(1.0, 1.0).normalized() * Position(1.0, 1.0).normalized().dot(weaving.position(8.0));
  const double offset_now = across.dot(weaving.position(8.0) - line_point);  // where it is across its line
  EXPECT_NEAR(high + low, -2.0 * offset_now, 0.5);  // the band is centred on the line, not on the track
  EXPECT_FALSE(tracker.find(1)->sway(axis, low, high));
  EXPECT_EQ(axis, Position::Zero());
}

// Path points every 0.2 m along where `o` goes from t = 0, measured with 5 cm of noise per axis.
std::vector<Position> path_points(const MovingObstacle& o, int count, Random& noise) {
  std::vector<Position> points;
  Position last = o.position(0.0);
  for (double t = 0.0; static_cast<int>(points.size()) < count && t < 600.0; t += 0.01) {
    const Position p = o.position(t);
    if ((p - last).norm() >= kWeavePathStepM || points.empty()) {
      const double nx = noise.normal(0.0, 0.05);
      const double ny = noise.normal(0.0, 0.05);
      points.push_back(p + Position(nx, ny));
      last = p;
    }
  }
  return points;
}

// A sinusoid across a tilted line, measured with noise along 10 m of its path (more than a period
// of 5.5 m): the fit recovers its wavelength and amplitude, and its path lies within the noise of
// the true one; started from that fit, a refit finds it again. Points along a straight line, back
// and forth on one (a shuttle), a third of a period, or a noise blob fit nothing.
TEST(WeavePath, FitsASinusoidAndNothingElse) {
  MovingObstacle weaving;
  weaving.model = MotionModel::kSinusoidal;
  weaving.from = Position(3.0, 2.0);
  weaving.to = weaving.from + 30.0 * Position(std::cos(0.5), std::sin(0.5));
  weaving.speed_mps = 0.7;
  weaving.amplitude_m = 1.1;
  weaving.wavelength_m = 5.5;
  weaving.phase_s = 2.0;
  Random noise(11);
  const std::vector<Position> points = path_points(weaving, 64, noise);
  const WeavePath fit = fit_weave_path(points.data(), static_cast<int>(points.size()), 0.05);
  ASSERT_TRUE(fit.fitted());
  EXPECT_NEAR(fit.k_radpm, kTwoPi / 5.5, 0.03 * kTwoPi / 5.5);
  EXPECT_NEAR(fit.amplitude_m(), 1.1, 0.08);
  // The noise's own residual: 0.05 m x sqrt(1 + (a k)^2 / 2) = 0.067 m; the fit's limit 1.5 x that
  // + 2 cm.
  EXPECT_LT(fit.rms_m, 0.12);
  EXPECT_GT(std::abs(fit.axis.dot(Position(std::cos(0.5), std::sin(0.5)))), 0.999);
  // Where the obstacle really went, over the points' stretch: within 8 cm of the fitted path (2 cm
  // here).
  double worst = 0.0;
  for (double t = 0.0; t < 12.0; t += 0.1) {
    const Position p = weaving.position(t + 0.5);
    worst = std::max(worst, (fit.at(fit.along_m(p)) - p).norm());
  }
  EXPECT_LT(worst, 0.08);
  const WeavePath again = fit_weave_path(points.data(), static_cast<int>(points.size()), 0.05, fit);
  ASSERT_TRUE(again.fitted());
  EXPECT_NEAR(again.k_radpm, fit.k_radpm, 0.01);
  // Nothing else fits.
  MovingObstacle straight = weaving;
  straight.model = MotionModel::kConstantVelocity;
  std::vector<Position> line = path_points(straight, 64, noise);
  EXPECT_FALSE(fit_weave_path(line.data(), static_cast<int>(line.size()), 0.05).fitted());
  MovingObstacle shuttle = weaving;
  shuttle.model = MotionModel::kReciprocal;
  shuttle.to = weaving.from + 5.0 * Position(std::cos(0.5), std::sin(0.5));
  line = path_points(shuttle, 64, noise);  // 12.8 m of path on a 5 m line
  EXPECT_FALSE(fit_weave_path(line.data(), static_cast<int>(line.size()), 0.05).fitted());
  std::vector<Position> third = path_points(weaving, 16, noise);  // 3.2 m of path: under 0.4 periods
  EXPECT_FALSE(fit_weave_path(third.data(), static_cast<int>(third.size()), 0.05).fitted());
  std::vector<Position> blob;
  for (int i = 0; i < 64; ++i) {
    const double nx = noise.normal(0.0, 1.0);
    const double ny = noise.normal(0.0, 1.0);
    blob.push_back(Position(5.0 + nx, 5.0 + ny));
  }
  EXPECT_FALSE(fit_weave_path(blob.data(), static_cast<int>(blob.size()), 0.05).fitted());
  EXPECT_FALSE(fit_weave_path(points.data(), 10, 0.05).fitted());  // too few points
}

// The tracker fits a weaving track's path once it has swayed over most of a period, keeps it as
// it is measured on, and fits none to a straight track or a shuttle.
TEST(ObstacleTracker, FitsTheWeavingPathOfAWeavingTrack) {
  SensingParams params;
  const MovingObstacle weaving = weaving_obstacle();
  ObstacleTracker tracker(params);
  Random noise(5);
  int first_fit = -1;
  for (int k = 0; k <= 200; ++k) {
    measure_with_straight(tracker, noise, params, weaving, k);
    if (first_fit < 0 && tracker.find(0)->weave.fitted()) {
      first_fit = k;
    }
    if (k > 0 && k % 10 == 0) {
      EXPECT_FALSE(tracker.find(1)->weave.fitted()) << k;
    }
  }
  // Not before the sway counts (3 s) nor 0.7 of a 5 m wavelength along the line at 0.8 m/s (4.4 s);
  // here at 7.3 s, the first fit with a clear minimum and a residual the noise explains.
  EXPECT_GE(first_fit, 44);
  EXPECT_LE(first_fit, 100);
  const WeavePath& w = tracker.find(0)->weave;
  ASSERT_TRUE(w.fitted());
  EXPECT_NEAR(w.k_radpm, kTwoPi / 5.0, 0.05);
  EXPECT_NEAR(w.amplitude_m(), 1.0, 0.1);
  for (double t = 14.0; t <= 20.0; t += 0.5) {
    EXPECT_LT((w.at(w.along_m(weaving.position(t))) - weaving.position(t)).norm(), 0.1) << t;
  }
  ObstacleTracker shuttles(params);
  measure_shuttle(shuttles, noise, params, 0, 200);
  EXPECT_FALSE(shuttles.find(0)->weave.fitted());
  EXPECT_FALSE(shuttles.find(1)->weave.fitted());
}

// A reciprocal obstacle, measured with noise, is seen to turn back at both ends of its line: the
// tracker keeps both places (to within 0.3 m), and a straight one gives none.
TEST(ObstacleTracker, LearnsWhereATrackTurnsBack) {
  SensingParams params;
  const MovingObstacle shuttle = shuttle_obstacle();
  ObstacleTracker tracker(params);
  Random noise(9);
  measure_shuttle(tracker, noise, params, 0, 95);
  EXPECT_EQ(tracker.find(0)->turn_point_count, 0);   // not turned yet
  measure_shuttle(tracker, noise, params, 96, 250);  // to 25 s: out, back, out
  const ObstacleTracker::Track* track = tracker.find(0);
  ASSERT_EQ(track->turn_point_count, 2);
  std::vector<Position> ends = {track->turn_points[0], track->turn_points[1]};
  if ((ends[0] - shuttle.to).norm() > (ends[1] - shuttle.to).norm()) {
    std::swap(ends[0], ends[1]);
  }
  EXPECT_LT((ends[0] - shuttle.to).norm(), 0.3);
  EXPECT_LT((ends[1] - shuttle.from).norm(), 0.3);
  EXPECT_EQ(tracker.find(1)->turn_point_count, 0);
}

// A track dropped out of range and seen again starts with where it was seen to turn back (the
// same id: the same obstacle); another id does not.
TEST(ObstacleTracker, RemembersWhereADroppedTrackTurnedBack) {
  SensingParams params;
  const MovingObstacle shuttle = shuttle_obstacle();
  ObstacleTracker tracker(params);
  Random noise(9);
  measure_shuttle(tracker, noise, params, 0, 250);
  const std::array<Position, 2> seen = tracker.find(0)->turn_points;
  const double speed = tracker.find(0)->turn_speed_mps;
  ASSERT_EQ(tracker.find(0)->turn_point_count, 2);
  tracker.advance(25.0 + 2.0 * params.track_timeout_s);
  ASSERT_EQ(tracker.find(0), nullptr);  // dropped
  tracker.measure(0, 30.0, shuttle.position(30.0));
  tracker.measure(2, 30.0, shuttle.position(30.0));
  ASSERT_NE(tracker.find(0), nullptr);
  EXPECT_EQ(tracker.find(0)->measurements, 1);      // a new track ...
  EXPECT_EQ(tracker.find(0)->turn_point_count, 2);  // ... that knows both places
  EXPECT_EQ(tracker.find(0)->turn_points[0], seen[0]);
  EXPECT_EQ(tracker.find(0)->turn_points[1], seen[1]);
  EXPECT_EQ(tracker.find(0)->turn_speed_mps, speed);
  // About what it came to the turn at, the estimate already slowing with the turn (measured 0.74
  // m/s): coverage bounds, not derived.
  EXPECT_GT(speed, 0.5 * shuttle.speed_mps);
  EXPECT_LT(speed, 1.1 * shuttle.speed_mps);
  EXPECT_EQ(tracker.find(2)->turn_point_count, 0);
}

// The standard deviations the prediction widens by are the filter's own, and never over-confident:
// over many noisy runs the true position falls within 2 sigma about as often as a 2D Gaussian's
// does (1 - e^-2 = 86.5 %); the velocity at least as often (the filter allows for accelerations of
// accel_noise_mps2 that this obstacle does not make).
TEST(ObstacleTracker, SigmasMatchTheActualErrors) {
  SensingParams params;
  {
    ObstacleTracker fresh(params);
    fresh.measure(1, 0.0, Position(1.0, 2.0));
    EXPECT_NEAR(fresh.find(1)->position_sigma_m(), params.position_noise_m, 1e-12);
    EXPECT_NEAR(fresh.find(1)->velocity_sigma_mps(), 2.0, 1e-12);  // a new track's (2 m/s)^2
  }
  Random noise(11);
  const Position v(0.7, 0.4);
  const int runs = 400;
  int position_in = 0;
  int velocity_in = 0;
  for (int r = 0; r < runs; ++r) {
    ObstacleTracker tracker(params);
    for (int k = 0; k <= 50; ++k) {
      const double t = 0.1 * k;
      const double nx = noise.normal(0.0, params.position_noise_m);
      const double ny = noise.normal(0.0, params.position_noise_m);
      tracker.measure(0, t, t * v + Position(nx, ny));
    }
    const ObstacleTracker::Track& track = *tracker.find(0);
    position_in += (track.position() - 5.0 * v).norm() <= 2.0 * track.position_sigma_m();
    velocity_in += (track.velocity() - v).norm() <= 2.0 * track.velocity_sigma_mps();
    if (r == 0) {
      EXPECT_LT(track.position_sigma_m(), params.position_noise_m);  // better than one measurement
      EXPECT_LT(track.velocity_sigma_mps(), 0.5);
    }
  }
  EXPECT_NEAR(position_in / static_cast<double>(runs), 0.865, 0.08);
  EXPECT_GE(velocity_in / static_cast<double>(runs), 0.865 - 0.08);
}

TEST(ObstacleTracker, TurnRateOfTwoVelocities) {
  EXPECT_NEAR(turn_rate(Position(0, 1), Position(1, 0), 2.0), 0.25 * 3.14159265358979, 1e-12);  // left
  EXPECT_NEAR(turn_rate(Position(0, -1), Position(1, 0), 1.0), -0.5 * 3.14159265358979, 1e-12);
  EXPECT_EQ(turn_rate(Position(0.1, 0), Position(1, 0), 1.0), 0.0);  // too slow to have a direction
  EXPECT_EQ(turn_rate(Position(1, 0), Position(0, 1), 0.0), 0.0);
}

// A track's turn rate from its noisy estimates: an obstacle circling at 0.5 rad/s, one going
// straight, one standing (too slow to have a direction).
TEST(ObstacleTracker, TurnRateIsEstimatedFromTheTrack) {
  SensingParams params;
  ObstacleTracker tracker(params);
  Random noise(5);
  double sum[2] = {0.0, 0.0};
  double sum_sq[2] = {0.0, 0.0};
  int samples = 0;
  for (int k = 0; k <= 80; ++k) {
    const double t = 0.1 * k;
    const Position circling = 2.0 * Position(std::cos(0.5 * t), std::sin(0.5 * t));  // 1 m/s, r = 2 m
    const Position straight(0.8 * t, 5.0);
    const Position standing(-3.0, -3.0);
    const Position* truth[] = {&circling, &straight, &standing};
    for (int id = 0; id < 3; ++id) {
      const double nx = noise.normal(0.0, params.position_noise_m);
      const double ny = noise.normal(0.0, params.position_noise_m);
      tracker.measure(id, t, *truth[id] + Position(nx, ny));
    }
    if (k == 5) {
      EXPECT_EQ(tracker.find(0)->turn_rate_rps, 0.0);  // not a baseline's worth of history yet
    }
    if (k >= 30) {
      for (int id = 0; id < 2; ++id) {
        const double w = tracker.find(id)->turn_rate_rps;
        sum[id] += w;
        sum_sq[id] += w * w;
      }
      ++samples;
    }
  }
  // Over the last 5 s: unbiased, with the spread of the noise (about 0.17 rad/s at 5 cm).
  const double expected[2] = {0.5, 0.0};
  for (int id = 0; id < 2; ++id) {
    const double mean = sum[id] / samples;
    EXPECT_NEAR(mean, expected[id], 0.1) << id;
    EXPECT_LT(std::sqrt(sum_sq[id] / samples - mean * mean), 0.25) << id;
  }
  EXPECT_EQ(tracker.find(2)->turn_rate_rps, 0.0);
}

TEST(ObstacleTracker, ATurnIsFollowedAndAStaleTrackIsDropped) {
  SensingParams params;
  params.position_noise_m = 0.0;  // exact measurements: only the turn is tested
  params.track_timeout_s = 0.5;
  ObstacleTracker tracker(params);
  for (int k = 0; k <= 30; ++k) {
    tracker.measure(0, 0.1 * k, Position(0.1 * k, 0.0));  // 1 m/s along +x
  }
  EXPECT_NEAR(tracker.find(0)->velocity().x(), 1.0, 1e-3);
  for (int k = 1; k <= 30; ++k) {
    tracker.measure(0, 3.0 + 0.1 * k, Position(3.0, -0.1 * k));  // turned to -y
  }
  EXPECT_NEAR(tracker.find(0)->velocity().x(), 0.0, 0.05);
  EXPECT_NEAR(tracker.find(0)->velocity().y(), -1.0, 0.05);
  tracker.advance(6.4);
  EXPECT_NE(tracker.find(0), nullptr);
  tracker.advance(6.6);
  EXPECT_EQ(tracker.find(0), nullptr);  // 0.6 s without a measurement
}

// The sensor measures at its rate, only within range, and repeats itself for the same seed.
TEST(ObstacleSensor, MeasuresInRangeAtItsRateAndIsRepeatable) {
  SensingParams params;
  params.range_m = 5.0;
  params.rate_hz = 5.0;
  MovingObstacle near;
  near.model = MotionModel::kConstantVelocity;
  near.from = Position(3.0, 0.0);
  near.to = Position(3.0, 1.0);
  near.speed_mps = 0.5;
  MovingObstacle far = near;
  far.from = Position(30.0, 0.0);
  far.to = Position(30.0, 1.0);
  const std::vector<MovingObstacle> obstacles{near, far};
  ObstacleSensor a(params);
  ObstacleSensor b(params);
  for (int k = 0; k <= 20; ++k) {  // 2 s at dt 0.1
    const double t = 0.1 * k;
    const std::vector<Position> truth{near.position(t), far.position(t)};
    a.sense(t, Position(0.0, 0.0), obstacles, truth);
    b.sense(t, Position(0.0, 0.0), obstacles, truth);
  }
  ASSERT_EQ(a.tracker().tracks().size(), 1U);  // the far one is out of range
  const ObstacleTracker::Track& track = a.tracker().tracks()[0];
  EXPECT_EQ(track.id, 0);
  EXPECT_EQ(track.measurements, 11);  // at 5 Hz over 0..2 s: t = 0, 0.2, ..., 2.0
  EXPECT_EQ(track.x, b.tracker().tracks()[0].x);
  EXPECT_NEAR(track.velocity().y(), 0.5, 0.25);
}

}  // namespace
}  // namespace ridgeline::planning
