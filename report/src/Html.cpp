#include "Html.hpp"

#include <cmath>
#include <cstdio>
#include <utility>

namespace ridgeline::report {

std::string escape_markup(const std::string& text) {
  std::string out;
  out.reserve(text.size());
  for (const char c : text) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      case '\'':
        out += "&#39;";
        break;
      default:
        if (static_cast<unsigned char>(c) >= 0x20 || c == '\t' || c == '\n' || c == '\r') {
          out += c;
        }
    }
  }
  return out;
}

std::string format_number(double value) {
  if (!std::isfinite(value)) {
    return std::isnan(value) ? "\u2014" : (value > 0 ? "\u221e" : "\u2212\u221e");
  }
  // Rounded for reading (run.json keeps every digit): whole numbers as they are, four significant
  // digits below 1000, one decimal above (an easting stays 5492781.3, not 5.493e+06).
  char buffer[64];
  if (value == std::floor(value) && std::fabs(value) < 1e15) {
    std::snprintf(buffer, sizeof buffer, "%.0f", value);
  } else if (std::fabs(value) >= 1000.0 && std::fabs(value) < 1e15) {
    std::snprintf(buffer, sizeof buffer, "%.1f", value);
  } else {
    std::snprintf(buffer, sizeof buffer, "%.4g", value);
  }
  return buffer;
}

std::string unit_of_key(const std::string& key) {
  static const std::pair<const char*, const char*> kSuffixes[] = {
      {"_mps2", "m/s\u00b2"}, {"_mps", "m/s"},    {"_radps", "rad/s"}, {"_degps", "deg/s"}, {"_deg", "deg"},
      {"_rad", "rad"},        {"_us", "\u00b5s"}, {"_ms", "ms"},       {"_s", "s"},         {"_m", "m"},
      {"_m2", "m\u00b2"},     {"_hz", "Hz"},      {"_pct", "%"},       {"_kg", "kg"}};
  for (const auto& [suffix, unit] : kSuffixes) {
    const std::string s(suffix);
    if (key.size() > s.size() && key.compare(key.size() - s.size(), s.size(), s) == 0) {
      return unit;
    }
  }
  return "";
}

}  // namespace ridgeline::report
