#pragma once

// pi and the angle conversions, in one place for every module (instead of M_PI, which is not
// standard C++, and local copies of 180 / pi).

namespace ridgeline {

inline constexpr double kPi = 3.14159265358979323846;

//! 180 / pi and pi / 180, the factors of `x * factor` conversions (the same doubles as the
//! literals the code used before they lived here, so results stay bit for bit).
inline constexpr double kRadToDeg = 180.0 / kPi;
inline constexpr double kDegToRad = kPi / 180.0;
static_assert(kRadToDeg == 57.29577951308232 && kDegToRad == 0.017453292519943295);

//! Degrees to radians, computed as deg * pi / 180 (the order the code has always used).
constexpr double deg_to_rad(double deg) { return deg * kPi / 180.0; }
//! Radians to degrees, computed as rad * 180 / pi.
constexpr double rad_to_deg(double rad) { return rad * 180.0 / kPi; }

}  // namespace ridgeline
