#pragma once
// Value checks for command-line options that CLI11 lacks: its PositiveNumber and
// NonNegativeNumber let `nan` and `inf` through, and nothing refuses an empty path.
#include <CLI/CLI.hpp>

#include <cmath>
#include <cstdlib>
#include <string>

namespace ridgeline::cli {

//! The range a number option must lie in (always finite).
enum class NumberRange { kAny, kNonNegative, kPositive };

//! Refuses anything but a finite number in `range` (exit code 2, the message names the option).
inline CLI::Validator finite_number(NumberRange range = NumberRange::kAny) {
  const char* name = range == NumberRange::kPositive      ? "POSITIVE"
                     : range == NumberRange::kNonNegative ? "NONNEGATIVE"
                                                          : "FINITE";
  return CLI::Validator(
      [range](std::string& text) -> std::string {
        char* end = nullptr;
        const double v = std::strtod(text.c_str(), &end);
        if (text.empty() || *end != '\0' || !std::isfinite(v)) {
          return "must be a finite number, got '" + text + "'";
        }
        if (range == NumberRange::kPositive && !(v > 0.0)) {
          return "must be > 0, got " + text;
        }
        if (range == NumberRange::kNonNegative && v < 0.0) {
          return "must be >= 0, got " + text;
        }
        return {};
      },
      name);
}

//! Refuses an empty string (an empty --out would write into the working directory's root files).
inline CLI::Validator non_empty_path() {
  return CLI::Validator(
      [](std::string& text) -> std::string { return text.empty() ? "must not be empty" : std::string(); }, "PATH");
}

}  // namespace ridgeline::cli
