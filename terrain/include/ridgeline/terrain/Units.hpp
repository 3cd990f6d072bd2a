#pragma once

// pi and the angle conversions, in one place for every module (instead of M_PI, which is not
// standard C++, and local copies of 180 / pi).

namespace ridgeline::terrain {

inline constexpr double kPi = 3.14159265358979323846;

//! Degrees to radians, computed as deg * pi / 180 (the order the code has always used).
constexpr double deg_to_rad(double deg) { return deg * kPi / 180.0; }
//! Radians to degrees, computed as rad * 180 / pi.
constexpr double rad_to_deg(double rad) { return rad * 180.0 / kPi; }

}  // namespace ridgeline::terrain
