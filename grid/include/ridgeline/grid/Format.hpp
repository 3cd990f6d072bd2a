#pragma once

#include <cstdio>
#include <string>

namespace ridgeline {

//! A number for a message, in at most 6 significant digits ("%g": 0.5, 1e+300, -inf, nan), never
//! the 300 digits std::to_string gives a huge double.
inline std::string compact_number(double value) {
  char text[32];
  std::snprintf(text, sizeof text, "%g", value);
  return text;
}

}  // namespace ridgeline
