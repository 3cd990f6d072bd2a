#include "ridgeline/planning/PotentialField.hpp"

#include <algorithm>
#include <cmath>

namespace ridgeline::planning {

Position attractive_force(const Position& rho, const ApfParams& params) {
  const double d = rho.norm();
  if (params.attraction_saturation_m > 0.0 && d > params.attraction_saturation_m) {
    return params.k_att * params.attraction_saturation_m / d * rho;
  }
  return params.k_att * rho;
}

const char* to_string(ApfVariant variant) { return variant == ApfVariant::kTraditional ? "traditional" : "improved"; }

const EnumNames<ApfVariant>& apf_variant_names() {
  static const auto table = enum_names({ApfVariant::kTraditional, ApfVariant::kImproved});
  return table;
}

Expected<ApfVariant> apf_variant_from_string(const std::string& word) {
  return parse_enum(apf_variant_names(), word, "variant");
}

namespace {
constexpr double kMinDistance = 1e-3;
}

RepulsiveForce repulsive_force(double q, const Position& away, const Position& rho, double k_rep, double lambda,
                               ApfVariant variant, double n, double rho_saturation_m) {
  RepulsiveForce f;
  q = std::max(q, kMinDistance);
  if (q >= lambda) {
    return f;
  }
  const double a = 1.0 / q - 1.0 / lambda;
  if (variant == ApfVariant::kTraditional) {
    f.rep1 = k_rep * a / (q * q) * away;
    return f;
  }
  const double r = rho.norm();
  if (rho_saturation_m > 0.0 && r > rho_saturation_m) {
    f.rep1 = k_rep * a / (q * q) * std::pow(rho_saturation_m, n) * away;
    return f;
  }
  f.rep1 = k_rep * a / (q * q) * std::pow(r, n) * away;
  if (r > 0.0) {
    f.rep2 = 0.5 * n * k_rep * a * a * std::pow(r, n - 1.0) * (rho / r);
  }
  return f;
}

double repulsive_potential(double q, const Position& rho, double k_rep, double lambda, ApfVariant variant, double n,
                           double rho_saturation_m) {
  q = std::max(q, kMinDistance);
  if (q >= lambda) {
    return 0.0;
  }
  const double a = 1.0 / q - 1.0 / lambda;
  const double u = 0.5 * k_rep * a * a;
  double r = rho.norm();
  if (rho_saturation_m > 0.0) {
    r = std::min(r, rho_saturation_m);
  }
  return variant == ApfVariant::kTraditional ? u : u * std::pow(r, n);
}

}  // namespace ridgeline::planning
