#pragma once

#include <string>

#include "ridgeline/grid/EnumNames.hpp"
#include "ridgeline/grid/TypeDefs.hpp"

namespace ridgeline::planning {

using grid::Position;

/**
 * Artificial potential fields for the local planner (Chen et al., Vehicles 2025, Sec. 2.2 and 3.2;
 * see docs/simulation.md). rho is the vector from the vehicle to the (sub-)goal, q
 * the distance from the vehicle to an obstacle, lambda the obstacle's influence radius.
 */
enum class ApfVariant {
  //! Khatib (1986): U_rep = 1/2 k_rep (1/q - 1/lambda)^2; the goal is unreachable when an
  //! obstacle lies within lambda of it.
  kTraditional,
  //! Goal-distance factor (Ge and Cui 2000): U_rep = 1/2 k_rep (1/q - 1/lambda)^2 |rho|^n, whose
  //! force has the two components F_rep1 (away from the obstacle) and F_rep2 (towards the goal).
  kImproved,
};

//! "traditional", "improved".
const char* to_string(ApfVariant variant);
const EnumNames<ApfVariant>& apf_variant_names();
Expected<ApfVariant> apf_variant_from_string(const std::string& word);

struct ApfParams {
  ApfVariant variant{ApfVariant::kImproved};
  //! Attractive gain k_att: F_att = k_att * rho [1/s^2 per unit mass; forces are accelerations].
  double k_att{1.0};
  //! Repulsive gain of static obstacles k_rep [m^3/s^2 * m^-n].
  double k_rep{0.5};
  //! Influence radius lambda of static obstacles, measured from the vehicle's footprint [m].
  double influence_radius_m{1.5};
  //! Exponent n > 0 of the goal-distance factor |rho|^n (|rho| in metres) [dimensionless].
  double goal_exponent{1.0};
  /**
   * Beyond this distance the attraction keeps the magnitude k_att * d (conic instead of quadratic
   * potential, Choset et al. 2005), so that far sub-goals do not drown the repulsion; 0 keeps
   * Khatib's unbounded F_att = k_att * rho [m].
   */
  double attraction_saturation_m{3.0};
  /**
   * The goal-distance factor uses min(|rho|, this)^n: beyond it the static repulsion stops growing
   * with the distance to the sub-goal (and F_rep2 vanishes, the factor being constant there), so a
   * far sub-goal does not turn every narrow passage into a local minimum. Near the goal the
   * factor, and the goal's reachability, are the paper's. 0 keeps the literal |rho|^n [m].
   */
  double goal_factor_saturation_m{5.0};
  //! Repulsive gain and influence radius of moving obstacles (measured from both footprints).
  double k_rep_moving{4.0};
  double moving_influence_radius_m{3.0};
};

//! F_att = k_att * rho, saturated in magnitude beyond attraction_saturation_m.
Position attractive_force(const Position& rho, const ApfParams& params);

//! The repulsive force of one obstacle, in its two components (rep2 is zero for kTraditional).
struct RepulsiveForce {
  Position rep1{0.0, 0.0};  //!< from the obstacle to the vehicle
  Position rep2{0.0, 0.0};  //!< from the vehicle towards the goal
  Position total() const { return rep1 + rep2; }
};

/**
 * The repulsive force of an obstacle at distance q [m] (clamped below at 1e-3 m) with influence
 * radius lambda [m]: zero for q >= lambda, else for kTraditional
 *   F = k_rep (1/q - 1/lambda) (1/q^2) * away,
 * and for kImproved
 *   F_rep1 = k_rep (1/q - 1/lambda) (1/q^2) |rho|^n * away,
 *   F_rep2 = (n/2) k_rep (1/q - 1/lambda)^2 |rho|^(n-1) * rho/|rho|,
 * the negative gradient of U_rep when q is the distance to a point obstacle. `away` is the unit
 * vector from the obstacle to the vehicle. With rho_saturation_m > 0 and |rho| beyond it, |rho| is
 * replaced by rho_saturation_m and F_rep2 is zero (see ApfParams::goal_factor_saturation_m).
 */
RepulsiveForce repulsive_force(double q, const Position& away, const Position& rho, double k_rep, double lambda,
                               ApfVariant variant, double n, double rho_saturation_m = 0.0);

//! U_rep of the same obstacle (for tests and figures).
double repulsive_potential(double q, const Position& rho, double k_rep, double lambda, ApfVariant variant, double n,
                           double rho_saturation_m = 0.0);

}  // namespace ridgeline::planning
