#include "ridgeline/planning/TerrainCost.hpp"
#include "ridgeline/grid/Bilinear.hpp"
#include "ridgeline/grid/Slope.hpp"
#include "ridgeline/grid/Units.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <numeric>
#include <stdexcept>
#include <string>

namespace ridgeline::planning {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// The cost grid with every cell of unknown elevation made lethal.
CostGrid block_unknown_elevation(const CostGrid& grid, const std::vector<float>& elevation_m) {
  if (!elevation_m.empty() && elevation_m.size() != grid.geometry.cell_count()) {
    throw std::invalid_argument("TerrainCost: elevation has " + std::to_string(elevation_m.size()) + " values for " +
                                std::to_string(grid.geometry.cell_count()) + " cells");
  }
  CostGrid out = grid;
  for (std::size_t i = 0; i < elevation_m.size() && i < out.cost.size(); ++i) {
    if (std::isnan(elevation_m[i])) {
      out.cost[i] = CostGrid::kLethal;
    }
  }
  return out;
}

// 0 up to safe, 1 at max (a safe above max counts as max).
double ramp(double angle_deg, double safe_deg, double max_deg) {
  const double safe = std::min(safe_deg, max_deg);
  return angle_deg <= safe ? 0.0 : (angle_deg - safe) / (max_deg - safe);
}

const VehicleParams& checked(const VehicleParams& vehicle) {
  if (Status s = validate_terrain_limits(vehicle); !s) {
    throw std::invalid_argument("TerrainCost: " + s.error().message);
  }
  return vehicle;
}

// Adds the terms of the next piece of a polyline.
void accumulate(SegmentTerms& total, const SegmentTerms& next) {
  total.length_m += next.length_m;
  total.max_climb_deg = std::max(total.max_climb_deg, next.max_climb_deg);
  total.max_descent_deg = std::max(total.max_descent_deg, next.max_descent_deg);
  total.max_roll_deg = std::max(total.max_roll_deg, next.max_roll_deg);
  total.time_s += next.time_s;
  total.energy_j += next.energy_j;
  total.cost += next.cost;
}

}  // namespace

SegmentTerms measure_path(const TerrainCost& cost, const std::vector<Index>& points) {
  SegmentTerms total;
  for (std::size_t i = 1; i < points.size(); ++i) {
    accumulate(total, cost.measure(points[i - 1], points[i]));
  }
  return total;
}

TerrainCost::TerrainCost(const CostGrid& grid, const SearchParams& params)
    : TerrainCost(grid, {}, VehicleParams{}, params) {}

TerrainCost::TerrainCost(const CostGrid& grid, std::vector<float> elevation_m, const VehicleParams& vehicle,
                         const SearchParams& params)
    : params_(params),
      vehicle_(checked(vehicle)),
      cells_(block_unknown_elevation(grid, elevation_m), params),
      elevation_(std::move(elevation_m)) {
  if (elevation_.empty()) {
    return;
  }
  grid::GradientLayers gradient = grid::central_gradient(geometry(), elevation_);
  grad_x_ = std::move(gradient.x);
  grad_y_ = std::move(gradient.y);
}

double TerrainCost::least_cost_per_m() const {
  switch (params_.objective) {
    case Objective::kDistance:
      return 1.0;
    case Objective::kTime:
      return 1.0 / vehicle_.max_speed_mps;
    case Objective::kEnergy:
      return vehicle_.mass_kg * kGravity_mps2 * vehicle_.rolling_resistance_coeff;
  }
  return 1.0;
}

double TerrainCost::climb_credit_per_m() const {
  return params_.objective == Objective::kEnergy && has_elevation()
             ? vehicle_.descent_recovery_fraction * vehicle_.mass_kg * kGravity_mps2
             : 0.0;
}

void TerrainCost::add_piece(const Piece& piece, double mean_multiplier, SegmentTerms& terms) const {
  const VehicleParams& v = vehicle_;
  const double tan_pitch = piece.dz_m / piece.length_m;
  const double pitch = std::atan(tan_pitch) * kRadToDeg;
  const double roll = std::atan(std::abs(-piece.gx * piece.uy + piece.gy * piece.ux)) * kRadToDeg;
  terms.length_m += piece.length_m;
  if (!(roll <= v.max_roll_deg) || !(pitch <= v.max_climb_deg) || !(-pitch <= v.max_descent_deg)) {
    terms.cost = kInf;
  }
  terms.max_climb_deg = std::max(terms.max_climb_deg, pitch);
  terms.max_descent_deg = std::max(terms.max_descent_deg, -pitch);
  terms.max_roll_deg = std::max(terms.max_roll_deg, std::isnan(roll) ? 90.0 : roll);
  const double ramp_pitch = pitch >= 0.0 ? ramp(pitch, v.safe_climb_deg, v.max_climb_deg)
                                         : ramp(-pitch, v.safe_descent_deg, v.max_descent_deg);
  const double ramp_roll = ramp(roll, v.safe_roll_deg, v.max_roll_deg);
  const double penalty = mean_multiplier + params_.cost_weight * (ramp_pitch + ramp_roll);
  const double time = piece.length_m * std::sqrt(1.0 + tan_pitch * tan_pitch) / speed_on_slope_mps(std::abs(pitch), v);
  const double energy = move_energy_j(piece.length_m, piece.dz_m, v);
  terms.time_s += time;
  terms.energy_j += energy;
  double quantity = piece.length_m;
  if (params_.objective == Objective::kTime) {
    quantity = time;
  } else if (params_.objective == Objective::kEnergy) {
    quantity = energy;
  }
  terms.cost += penalty * quantity;
}

bool TerrainCost::is_move(int dx, int dy) const {
  const int ax = std::abs(dx);
  const int ay = std::abs(dy);
  return ax <= 2 && ay <= 2 && ax + ay > 0 && !(ax == 2 && ay == 2) && !(ax + ay == 2 && ax != ay);
}

SegmentTerms TerrainCost::measure_move(const Index& a, int dx, int dy) const {
  SegmentTerms t;
  const GridGeometry& g = geometry();
  const Index b(a.x() + dx, a.y() + dy);
  const double length = std::hypot(static_cast<double>(dx), static_cast<double>(dy)) * g.resolution_m;
  t.length_m = length;
  t.cost = kInf;
  if (!g.contains(a) || !g.contains(b) || cells_.blocked(a) || cells_.blocked(b)) {
    return t;
  }
  const int ax = std::abs(dx);
  const int ay = std::abs(dy);
  const int sx = dx > 0 ? 1 : -1;
  const int sy = dy > 0 ? 1 : -1;
  const double ma = cells_.multiplier(a);
  const double mb = cells_.multiplier(b);
  // The cells that carry the midpoint's gradient and the cell integral along the move.
  Index around[4] = {a, b, a, b};
  int n_around = 2;
  double integral = 0.5 * length * (ma + mb);
  if (ax == 1 && ay == 1) {
    const Index s1(a.x() + sx, a.y());
    const Index s2(a.x(), a.y() + sy);
    if (!params_.allow_corner_cutting && (cells_.blocked(s1) || cells_.blocked(s2))) {
      return t;
    }
    around[2] = s1;
    around[3] = s2;
    n_around = 4;
  } else if (ax + ay == 3) {
    const Index c1 = ax == 2 ? Index(a.x() + sx, a.y()) : Index(a.x(), a.y() + sy);
    const Index c2(a.x() + sx, a.y() + sy);
    if (cells_.blocked(c1) || cells_.blocked(c2)) {
      return t;
    }
    integral = 0.25 * length * (ma + cells_.multiplier(c1) + cells_.multiplier(c2) + mb);
    around[0] = c1;
    around[1] = c2;
  }
  Piece piece{length, 0.0, 0.0, 0.0, dx * g.resolution_m / length, dy * g.resolution_m / length};
  if (has_elevation()) {
    piece.dz_m = elevation_m(b) - elevation_m(a);
    for (int k = 0; k < n_around; ++k) {
      piece.gx += grad_x_[g.linear(around[k])];
      piece.gy += grad_y_[g.linear(around[k])];
    }
    piece.gx /= n_around;
    piece.gy /= n_around;
  }
  t.length_m = 0.0;
  t.cost = 0.0;
  add_piece(piece, integral / length, t);
  return t;
}

bool TerrainCost::interpolate(double u, double v, double& z, double& gx, double& gy) const {
  const grid::BilinearStencil s = grid::bilinear_stencil(geometry(), u, v);
  z = 0.0;
  gx = 0.0;
  gy = 0.0;
  for (int k = 0; k < 4; ++k) {
    if (s.weight[k] == 0.0) {
      continue;  // a corner with no weight does not need known elevation
    }
    const std::size_t i = s.cell[k];
    if (std::isnan(elevation_[i])) {
      return false;
    }
    z += s.weight[k] * elevation_[i];
    gx += s.weight[k] * grad_x_[i];
    gy += s.weight[k] * grad_y_[i];
  }
  return true;
}

SegmentTerms TerrainCost::measure(const Index& a, const Index& b) const {
  const int dx = b.x() - a.x();
  const int dy = b.y() - a.y();
  if (dx == 0 && dy == 0) {
    SegmentTerms t;
    t.cost = geometry().contains(a) && !cells_.blocked(a) ? 0.0 : kInf;
    return t;
  }
  if (is_move(dx, dy)) {
    return measure_move(a, dx, dy);
  }
  const int k = std::gcd(std::abs(dx), std::abs(dy));
  if (is_move(dx / k, dy / k)) {
    // A straight run of k equal moves: priced as those moves.
    SegmentTerms t;
    for (int i = 0; i < k; ++i) {
      accumulate(t, measure_move(Index(a.x() + i * (dx / k), a.y() + i * (dy / k)), dx / k, dy / k));
    }
    return t;
  }
  const double res = geometry().resolution_m;
  const double length = std::hypot(static_cast<double>(dx), static_cast<double>(dy)) * res;
  SegmentTerms t;
  const double integral = cells_.segment_cost(a, b);
  if (!std::isfinite(integral)) {
    t.length_m = length;
    t.cost = kInf;
    return t;
  }
  const int n = std::max(std::abs(dx), std::abs(dy));
  const double ux = dx * res / length;
  const double uy = dy * res / length;
  double z0 = 0.0;
  double gx = 0.0;
  double gy = 0.0;
  if (has_elevation()) {
    z0 = elevation_m(a);
  }
  for (int i = 0; i < n; ++i) {
    Piece piece{length / n, 0.0, 0.0, 0.0, ux, uy};
    if (has_elevation()) {
      double z1 = 0.0;
      const double t1 = static_cast<double>(i + 1) / n;
      const double tm = (i + 0.5) / n;
      double zm = 0.0;
      const bool ok = interpolate(a.x() + t1 * dx, a.y() + t1 * dy, z1, gx, gy) &&
                      interpolate(a.x() + tm * dx, a.y() + tm * dy, zm, gx, gy);
      if (!ok) {
        t.cost = kInf;
        t.length_m = length;
        return t;
      }
      piece.dz_m = z1 - z0;
      piece.gx = gx;
      piece.gy = gy;
      z0 = z1;
    }
    add_piece(piece, integral / length, t);
  }
  return t;
}

}  // namespace ridgeline::planning
