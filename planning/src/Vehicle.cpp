#include "ridgeline/planning/Vehicle.hpp"
#include "ridgeline/grid/Bilinear.hpp"
#include "ridgeline/grid/Slope.hpp"
#include "ridgeline/grid/Units.hpp"

#include <algorithm>
#include <cmath>

namespace ridgeline::planning {

namespace {}  // namespace

double wrap_angle(double a) {
  // Already within one turn (nearly always): what fmod would give, without it (fmod of x in
  // (0, 2 pi) is x exactly; of 2 pi, 0, which the branch below turns back into 2 pi).
  if (const double x = a + kPi; x > 0.0 && x <= 2.0 * kPi) {
    return x - kPi;
  }
  a = std::fmod(a + kPi, 2.0 * kPi);
  if (a <= 0.0) {
    a += 2.0 * kPi;
  }
  return a - kPi;
}

VehicleState turn_and_accelerate(const VehicleState& state, const VehicleCommand& command, double speed_limit_mps,
                                 const VehicleParams& params, double dt_s) {
  VehicleState next = state;
  const double max_turn = params.max_turn_rate_radps * dt_s;
  const double turn = std::clamp(wrap_angle(command.heading_rad - state.heading_rad), -max_turn, max_turn);
  next.heading_rad = wrap_angle(state.heading_rad + turn);
  const double target =
      std::clamp(command.speed_mps, 0.0, std::max(0.0, std::min(speed_limit_mps, params.max_speed_mps)));
  const double max_dv = params.max_accel_mps2 * dt_s;
  next.speed_mps = std::max(0.0, state.speed_mps + std::clamp(target - state.speed_mps, -max_dv, max_dv));
  return next;
}

VehicleState step_vehicle(const VehicleState& state, const VehicleCommand& command, double speed_limit_mps,
                          const VehicleParams& params, double dt_s) {
  VehicleState next = turn_and_accelerate(state, command, speed_limit_mps, params, dt_s);
  next.position =
      state.position + next.speed_mps * dt_s * Position(std::cos(next.heading_rad), std::sin(next.heading_rad));
  return next;
}

double slope_speed_factor(double slope_deg, const VehicleParams& params) {
  if (!(slope_deg > params.slope_slowdown_start_deg)) {
    return 1.0;
  }
  if (slope_deg >= params.max_slope_deg || params.max_slope_deg <= params.slope_slowdown_start_deg) {
    return params.min_slope_speed_factor;
  }
  const double f =
      (slope_deg - params.slope_slowdown_start_deg) / (params.max_slope_deg - params.slope_slowdown_start_deg);
  return 1.0 - f * (1.0 - params.min_slope_speed_factor);
}

double speed_on_slope_mps(double slope_deg, const VehicleParams& params) {
  return params.max_speed_mps * slope_speed_factor(slope_deg, params);
}

double move_energy_j(double length_m, double dz_m, const VehicleParams& params) {
  const double lift = dz_m > 0.0 ? dz_m : params.descent_recovery_fraction * dz_m;
  return params.mass_kg * kGravity_mps2 * std::max(0.0, params.rolling_resistance_coeff * length_m + lift);
}

Status validate_terrain_limits(const VehicleParams& p) {
  struct Check {
    bool ok;
    const char* message;
  };
  auto angle = [](double v) { return std::isfinite(v) && v > 0.0 && v <= 90.0; };
  auto non_negative = [](double v) { return std::isfinite(v) && v >= 0.0; };
  const Check checks[] = {
      {angle(p.max_climb_deg), "vehicle.max_climb_deg must be in (0, 90]"},
      {angle(p.max_descent_deg), "vehicle.max_descent_deg must be in (0, 90]"},
      {angle(p.max_roll_deg), "vehicle.max_roll_deg must be in (0, 90]"},
      {non_negative(p.safe_climb_deg), "vehicle.safe_climb_deg must be finite and >= 0"},
      {non_negative(p.safe_descent_deg), "vehicle.safe_descent_deg must be finite and >= 0"},
      {non_negative(p.safe_roll_deg), "vehicle.safe_roll_deg must be finite and >= 0"},
      {std::isfinite(p.mass_kg) && p.mass_kg > 0.0, "vehicle.mass_kg must be finite and > 0"},
      {non_negative(p.rolling_resistance_coeff), "vehicle.rolling_resistance_coeff must be finite and >= 0"},
      {non_negative(p.descent_recovery_fraction) && p.descent_recovery_fraction <= 1.0,
       "vehicle.descent_recovery_fraction must be in [0, 1]"},
      {std::isfinite(p.max_speed_mps) && p.max_speed_mps > 0.0, "vehicle.max_speed_mps must be finite and > 0"},
      {p.min_slope_speed_factor > 0.0 && p.min_slope_speed_factor <= 1.0,
       "vehicle.min_slope_speed_factor must be in (0, 1]"},
  };
  for (const auto& c : checks) {
    if (!c.ok) {
      return Error{ErrorCode::kInvalidArgument, c.message};
    }
  }
  return {};
}

TerrainSampler::TerrainSampler(const grid::LayeredGrid& layers) : geometry_(layers.geometry()) {
  if (layers.has("elevation")) {
    elevation_ = layers.layer("elevation");
  }
  if (layers.has("slope")) {
    slope_ = layers.layer("slope");
  } else if (!elevation_.empty()) {
    // The slope layer the terrain pipeline would give (Horn's method), 0 where the elevation is
    // unknown [deg].
    slope_ = grid::compute_slope_deg(geometry_, elevation_);
    for (float& v : slope_) {
      v = std::isnan(v) ? 0.0F : v;
    }
  }
}

double TerrainSampler::bilinear(const std::vector<float>& layer, const Position& p) const {
  return grid::bilinear_stencil_at(geometry_, p).apply([&](std::size_t i) {
    const float val = layer[i];
    return std::isnan(val) ? 0.0 : static_cast<double>(val);
  });
}

double TerrainSampler::elevation_m(const Position& p) const {
  return elevation_.empty() ? 0.0 : bilinear(elevation_, p);
}

double TerrainSampler::slope_deg(const Position& p) const { return slope_.empty() ? 0.0 : bilinear(slope_, p); }

Attitude TerrainSampler::attitude(const Position& p, double heading_rad) const {
  if (elevation_.empty()) {
    return {};
  }
  const double h = 0.5 * geometry_.resolution_m;
  const Position along(std::cos(heading_rad), std::sin(heading_rad));
  const Position across(-along.y(), along.x());
  const double ahead = (bilinear(elevation_, p + h * along) - bilinear(elevation_, p - h * along)) / (2.0 * h);
  const double side = (bilinear(elevation_, p + h * across) - bilinear(elevation_, p - h * across)) / (2.0 * h);
  return {std::atan(ahead) * kRadToDeg, std::atan(std::abs(side)) * kRadToDeg};
}

double speed_on_attitude_mps(const Attitude& attitude, const VehicleParams& params) {
  if (attitude.pitch_deg > params.max_climb_deg || -attitude.pitch_deg > params.max_descent_deg ||
      attitude.roll_deg > params.max_roll_deg) {
    return 0.0;
  }
  return speed_on_slope_mps(std::abs(attitude.pitch_deg), params);
}

}  // namespace ridgeline::planning
