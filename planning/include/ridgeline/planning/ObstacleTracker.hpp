#pragma once
// Moving obstacles as a vehicle sees them: noisy positions within a sensor range, at a sensor rate,
// and their velocity estimated by a constant-velocity Kalman filter per obstacle.

#include <array>
#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "ridgeline/grid/Random.hpp"
#include "ridgeline/planning/MovingObstacle.hpp"

namespace ridgeline::planning {

//! The obstacle sensor and its filter (scene keys `sensing.*`, docs/simulation.md).
struct SensingParams {
  //! On (the default): the planner knows the moving obstacles only from this sensor and its
  //! tracks. Off: it reads every obstacle's true position and velocity (the paper's simulation).
  bool observed{true};
  //! Obstacles whose centre is within this distance of the vehicle are measured [m].
  double range_m{15.0};
  //! Measurements per second [Hz].
  double rate_hz{10.0};
  //! Standard deviation of the measured position, per axis; the filter assumes at least 1 cm [m].
  double position_noise_m{0.05};
  //! The filter's process noise: a white acceleration of this standard deviation [m/s^2].
  double accel_noise_mps2{1.0};
  //! A track that has not been measured for this long is dropped [s].
  double track_timeout_s{1.0};
  //! Seed of the measurement noise (runs stay repeatable bit for bit).
  std::uint64_t seed{1};
};

//! The baseline of a turn-rate estimate: the velocity now against the velocity this long ago [s].
inline constexpr double kTurnBaselineS = 0.8;
//! A track's sway is known once its trail spans this long [s] ...
inline constexpr double kSwayMinSpanS = 3.0;
//! ... and counts when the trail's band across its main direction is at least this wide [m] (a
//! straight track's band is the filtered noise, a few centimetres).
inline constexpr double kSwayMinWidthM = 0.3;
//! A swaying track's path keeps a measured position every this far [m] (Track::path) ...
inline constexpr double kWeavePathStepM = 0.2;
//! ... and is fitted again (Track::weave) after this many new ones ...
inline constexpr int kWeaveRefitPoints = 5;
//! ... a fit counting once the path spans this many of its periods.
inline constexpr double kWeaveMinPeriods = 0.7;

/**
 * The sinusoid across a line that fits `count` path points best (WeavePath: least squares across
 * the line, wavelengths 3 to 20 m, the line turned to the fit's tilt), measured with a position
 * noise of `noise_m` per axis: none when the points span less than kWeaveMinPeriods of its period,
 * its amplitude is under 0.15 m, or its RMS residual exceeds what that noise explains (1.5 times,
 * plus 2 cm) or a quarter of the amplitude. Searched near `previous`'s wavenumber (within 15 %)
 * when that one fitted.
 */
WeavePath fit_weave_path(const Position* points, int count, double noise_m, const WeavePath& previous = {});

/**
 * The rate at which the direction of motion turned from velocity `then` to velocity `now`, `dt_s`
 * apart (counter-clockwise positive) [rad/s]; 0 when either speed is below 0.2 m/s, where the
 * direction of an estimate is mostly noise.
 */
double turn_rate(const Position& now, const Position& then, double dt_s);

/**
 * One constant-velocity Kalman filter per obstacle id: state [x, y, vx, vy], measurement [x, y].
 * A new track starts at its first measurement with zero velocity and a velocity variance of
 * (2 m/s)^2; later measurements update it. Deterministic.
 */
class ObstacleTracker {
 public:
  struct Track {
    int id{0};        //!< the key given to measure() (ObstacleSensor: the obstacle's index in its list)
    double t_s{0.0};  //!< time of the state below
    Eigen::Vector4d x{Eigen::Vector4d::Zero()};
    Eigen::Matrix4d p{Eigen::Matrix4d::Identity()};
    double last_measured_s{0.0};
    int measurements{0};
    //! turn_rate() of the estimated velocity over the last kTurnBaselineS or more (0 until then).
    double turn_rate_rps{0.0};
    //! Time and estimated velocity after the latest updates, a ring (for turn_rate_rps).
    std::array<Eigen::Vector3d, 16> history{};
    int history_size{0};
    int history_next{0};
    //! Time and estimated position after the latest updates, a longer ring (for the sway).
    std::array<Eigen::Vector3d, 64> trail{};
    int trail_size{0};
    int trail_next{0};
    //! The trail's i-th newest entry (i < trail_size).
    const Eigen::Vector3d& trail_back(int i) const {
      constexpr int kTrail = static_cast<int>(std::tuple_size<decltype(trail)>::value);
      return trail[static_cast<std::size_t>((trail_next - 1 - i + kTrail) % kTrail)];
    }
    //! Where the track has been seen to turn back, the two latest distinct places (1.5 m apart):
    //! a reversal of its velocity (over kTurnBaselineS, by more than 135 degrees, at 0.3 m/s or
    //! more either way) puts the trail's farthest point along the old direction here. Kept for the
    //! id when the track is dropped: a new track of the same id starts with them.
    std::array<Position, 2> turn_points{Position::Zero(), Position::Zero()};  // Eigen leaves {} uninitialised
    int turn_point_count{0};
    //! Its speed as it came to the latest of them (the estimate kTurnBaselineS before the reversal
    //! was seen, already slowing with it): about what it goes back at, while the estimate lags the
    //! reversal [m/s]. Kept with them.
    double turn_speed_mps{0.0};
    //! The sway of the trail, updated with it: the principal direction of its positions (zero:
    //! none yet), their mean, and how far across that direction they reached from the mean [m].
    Position sway_axis{Position::Zero()};
    Position sway_centre{Position::Zero()};
    double sway_min_m{0.0};
    double sway_max_m{0.0};
    /**
     * The sway of the track across its main direction of motion (a weaving obstacle): `axis` the
     * principal direction of the positions in the trail, `low` and `high` how far the trail reached
     * to either side of it from the present position [m]. False (axis zero) until the trail spans
     * kSwayMinSpanS, or while its band is narrower than kSwayMinWidthM.
     */
    bool sway(Position& axis, double& low, double& high) const;

    //! Where it was measured, a point every kWeavePathStepM while it sways, a ring (for the weave).
    std::array<Position, 64> path{};
    int path_size{0};
    int path_next{0};
    int path_unfitted{0};  //!< points added since the last fit
    //! Its path fitted as a sinusoid across a line, refitted every kWeaveRefitPoints new points of
    //! its path while the sway counts, and dropped when a measurement strays from it (none while
    //! it does not sway).
    WeavePath weave;

    Position position() const { return x.head<2>(); }
    Position velocity() const { return x.tail<2>(); }
    //! Standard deviation of the position and of the velocity along their most uncertain axis.
    double position_sigma_m() const;
    double velocity_sigma_mps() const;
  };

  explicit ObstacleTracker(const SensingParams& params = {});

  //! Predicts the track of `id` to t_s and updates it with a measured position (or starts it).
  void measure(int id, double t_s, const Position& measured);
  //! Predicts every track to t_s and drops those not measured within track_timeout_s.
  void advance(double t_s);

  //! The tracks, in the order they were first seen; each predicted to the last advance(), or to its
  //! own last measure().
  const std::vector<Track>& tracks() const { return tracks_; }
  //! The track of `id`, or null.
  const Track* find(int id) const;

 private:
  void predict(Track& track, double t_s) const;
  void update_turn_rate(Track& track) const;
  static void update_sway(Track& track);
  void update_weave(Track& track, const Position& measured) const;
  static void update_turn_points(Track& track, const Position& velocity_then);

  SensingParams params_;
  std::vector<Track> tracks_;
  // The turning points of dropped tracks, by id (one entry per obstacle ever dropped with some).
  struct Remembered {
    int id;
    std::array<Position, 2> turn_points;
    int turn_point_count;
    double turn_speed_mps;
  };
  std::vector<Remembered> remembered_;
  //! The entry of `id` in remembered_, or its end.
  std::vector<Remembered>::iterator remembered(int id);
};

/**
 * The sensor: every 1 / rate_hz it measures the obstacles within range of the vehicle with
 * Gaussian noise and feeds the tracker. sense() is called every simulation step; it measures when a
 * sensor period has passed.
 */
class ObstacleSensor {
 public:
  explicit ObstacleSensor(const SensingParams& params = {});

  //! Measures (when due) and advances the tracks to t_s; `truth` are the obstacles' true positions.
  void sense(double t_s, const Position& vehicle, const std::vector<MovingObstacle>& obstacles,
             const std::vector<Position>& truth);

  const ObstacleTracker& tracker() const { return tracker_; }

 private:
  SensingParams params_;
  ObstacleTracker tracker_;
  Random noise_;
  double next_measurement_s_{0.0};
};

}  // namespace ridgeline::planning
