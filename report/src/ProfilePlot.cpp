#include "ProfilePlot.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "Html.hpp"

namespace ridgeline::report {
namespace {

constexpr double kWidth = 960.0;
constexpr double kLeft = 78.0;
constexpr double kRight = 24.0;
constexpr double kTop = 44.0;
constexpr double kPanelHeight = 150.0;
constexpr double kGap = 40.0;
constexpr double kBottom = 58.0;

// An axis range extended to whole multiples of a 1-2-5 tick step.
struct Axis {
  double lo{0.0};
  double hi{1.0};
  double step{0.2};
  int decimals{1};
};

Axis nice_axis(double lo, double hi, int target_ticks = 5) {
  if (!(hi - lo > 1e-9 * std::max(1.0, std::fabs(hi)))) {
    const double pad = std::max(1.0, 0.05 * std::fabs(lo));
    lo -= pad;
    hi += pad;
  }
  const double raw = (hi - lo) / target_ticks;
  const double exponent = std::floor(std::log10(raw));
  const double magnitude = std::pow(10.0, exponent);
  const double norm = raw / magnitude;
  const double factor = norm < 1.5 ? 1.0 : norm < 3.0 ? 2.0 : norm < 7.0 ? 5.0 : 10.0;
  Axis axis;
  axis.step = factor * magnitude;
  axis.lo = std::floor(lo / axis.step + 1e-9) * axis.step;
  axis.hi = std::ceil(hi / axis.step - 1e-9) * axis.step;
  const int step_exponent = static_cast<int>(std::floor(std::log10(axis.step) + 1e-9));
  axis.decimals = std::max(0, -step_exponent);
  return axis;
}

std::string fixed(double v, int decimals) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.*f", decimals, v);
  std::string s(buffer);
  if (s == "-0" || s.rfind("-0.", 0) == 0) {  // no "-0.0" tick labels
    const bool all_zero = s.find_first_not_of("-0.") == std::string::npos;
    if (all_zero) {
      s.erase(0, 1);
    }
  }
  return s;
}

std::string px(double v) { return fixed(v, 1); }

std::vector<double> ticks_of(const Axis& axis) {
  std::vector<double> ticks;
  const int n = static_cast<int>(std::lround((axis.hi - axis.lo) / axis.step));
  for (int i = 0; i <= n; ++i) {
    ticks.push_back(axis.lo + i * axis.step);
  }
  return ticks;
}

}  // namespace

std::vector<std::size_t> decimate_min_max(const std::vector<double>& y, std::size_t max_points) {
  std::vector<std::size_t> kept;
  const std::size_t n = y.size();
  std::size_t finite = 0;
  for (const double v : y) {
    finite += std::isfinite(v) ? 1 : 0;
  }
  if (finite <= std::max<std::size_t>(max_points, 2)) {
    for (std::size_t i = 0; i < n; ++i) {
      if (std::isfinite(y[i])) {
        kept.push_back(i);
      }
    }
    return kept;
  }
  const std::size_t buckets = std::max<std::size_t>(max_points / 2, 1);
  for (std::size_t b = 0; b < buckets; ++b) {
    const std::size_t begin = b * n / buckets;
    const std::size_t end = (b + 1) * n / buckets;
    std::size_t lo = end;
    std::size_t hi = end;
    for (std::size_t i = begin; i < end; ++i) {
      if (!std::isfinite(y[i])) {
        continue;
      }
      if (lo == end || y[i] < y[lo]) {
        lo = i;
      }
      if (hi == end || y[i] > y[hi]) {
        hi = i;
      }
    }
    if (lo == end) {
      continue;
    }
    kept.push_back(std::min(lo, hi));
    if (hi != lo) {
      kept.push_back(std::max(lo, hi));
    }
  }
  return kept;
}

std::string render_profile_plot(const std::vector<double>& x, const std::vector<PlotSeries>& series,
                                const std::string& x_label, std::size_t max_points,
                                const std::vector<PlotMarker>& markers) {
  const std::size_t panels = std::max<std::size_t>(series.size(), 1);
  std::vector<std::pair<std::string, std::string>> marker_kinds;
  for (const PlotMarker& m : markers) {
    if (std::none_of(marker_kinds.begin(), marker_kinds.end(), [&](const auto& k) { return k.first == m.label; })) {
      marker_kinds.emplace_back(m.label, m.color);
    }
  }
  // A second legend row for the markers.
  const double plot_top = kTop + (marker_kinds.empty() ? 0.0 : 22.0);
  const double plot_width = kWidth - kLeft - kRight;
  const double height = plot_top + panels * kPanelHeight + (panels - 1) * kGap + kBottom;

  double x_max = 0.0;
  for (const double v : x) {
    if (std::isfinite(v)) {
      x_max = std::max(x_max, v);
    }
  }
  const Axis x_axis = nice_axis(0.0, x_max > 0.0 ? x_max : 1.0, 8);
  const auto to_px_x = [&](double v) { return kLeft + plot_width * (v - x_axis.lo) / (x_axis.hi - x_axis.lo); };

  std::string svg = "<svg class=\"plot\" role=\"img\" viewBox=\"0 0 " + px(kWidth) + " " + px(height) + "\" width=\"" +
                    px(kWidth) + "\" height=\"" + px(height) + "\" font-family=\"sans-serif\" font-size=\"12\">\n";
  svg += "<rect x=\"0\" y=\"0\" width=\"" + px(kWidth) + "\" height=\"" + px(height) + "\" fill=\"#ffffff\"/>\n";

  // Legend.
  svg += "<g class=\"legend\">\n";
  for (std::size_t i = 0; i < series.size(); ++i) {
    const double lx = kLeft + 220.0 * static_cast<double>(i);
    svg += "<line x1=\"" + px(lx) + "\" y1=\"18\" x2=\"" + px(lx + 28) + "\" y2=\"18\" stroke=\"" +
           escape_markup(series[i].color) + "\" stroke-width=\"3\"/>";
    svg += "<text x=\"" + px(lx + 34) + "\" y=\"22\">" + escape_markup(series[i].label) + " [" +
           escape_markup(series[i].unit) + "]</text>\n";
  }
  double lx = kLeft;
  for (const auto& [label, color] : marker_kinds) {
    svg += "<line x1=\"" + px(lx + 14) + "\" y1=\"32\" x2=\"" + px(lx + 14) + "\" y2=\"48\" stroke=\"" +
           escape_markup(color) + "\" stroke-width=\"1.5\" stroke-dasharray=\"4 3\"/>";
    svg += "<text x=\"" + px(lx + 34) + "\" y=\"44\">" + escape_markup(label) + "</text>\n";
    lx += 50.0 + 7.0 * static_cast<double>(label.size());
  }
  svg += "</g>\n";

  for (std::size_t p = 0; p < series.size(); ++p) {
    const PlotSeries& s = series[p];
    const double top = plot_top + p * (kPanelHeight + kGap);
    const double bottom = top + kPanelHeight;
    double lo = std::numeric_limits<double>::infinity();
    double hi = -std::numeric_limits<double>::infinity();
    for (const double v : s.y) {
      if (std::isfinite(v)) {
        lo = std::min(lo, v);
        hi = std::max(hi, v);
      }
    }
    const bool has_data = lo <= hi;
    const Axis y_axis = has_data ? nice_axis(lo, hi) : nice_axis(0.0, 1.0);
    const auto to_px_y = [&](double v) { return bottom - kPanelHeight * (v - y_axis.lo) / (y_axis.hi - y_axis.lo); };

    svg += "<g class=\"panel\">\n";
    // Grid lines and y ticks.
    for (const double t : ticks_of(y_axis)) {
      const double yy = to_px_y(t);
      svg += "<line x1=\"" + px(kLeft) + "\" y1=\"" + px(yy) + "\" x2=\"" + px(kLeft + plot_width) + "\" y2=\"" +
             px(yy) + "\" stroke=\"#e4e4e4\"/>";
      svg += "<line x1=\"" + px(kLeft - 5) + "\" y1=\"" + px(yy) + "\" x2=\"" + px(kLeft) + "\" y2=\"" + px(yy) +
             "\" stroke=\"#333333\"/>";
      svg += "<text x=\"" + px(kLeft - 8) + "\" y=\"" + px(yy + 4) + "\" text-anchor=\"end\">" +
             fixed(t, y_axis.decimals) + "</text>\n";
    }
    // x ticks under every panel.
    for (const double t : ticks_of(x_axis)) {
      const double xx = to_px_x(t);
      svg += "<line x1=\"" + px(xx) + "\" y1=\"" + px(bottom) + "\" x2=\"" + px(xx) + "\" y2=\"" + px(bottom + 5) +
             "\" stroke=\"#333333\"/>";
      svg += "<text x=\"" + px(xx) + "\" y=\"" + px(bottom + 18) + "\" text-anchor=\"middle\">" +
             fixed(t, x_axis.decimals) + "</text>\n";
    }
    svg += "<rect x=\"" + px(kLeft) + "\" y=\"" + px(top) + "\" width=\"" + px(plot_width) + "\" height=\"" +
           px(kPanelHeight) + "\" fill=\"none\" stroke=\"#333333\"/>\n";
    for (const PlotMarker& m : markers) {
      if (!std::isfinite(m.x) || m.x < x_axis.lo || m.x > x_axis.hi) {
        continue;
      }
      const double xx = to_px_x(m.x);
      svg += "<line x1=\"" + px(xx) + "\" y1=\"" + px(top) + "\" x2=\"" + px(xx) + "\" y2=\"" + px(bottom) +
             "\" stroke=\"" + escape_markup(m.color) + "\" stroke-width=\"1\" stroke-dasharray=\"4 3\"><title>" +
             escape_markup(m.label + " at " + fixed(m.x, 1) + " m") + "</title></line>\n";
    }
    svg += "<text transform=\"translate(" + px(18) + "," + px(top + kPanelHeight / 2) +
           ") rotate(-90)\" text-anchor=\"middle\">" + escape_markup(s.label) + " [" + escape_markup(s.unit) +
           "]</text>\n";
    if (has_data) {
      svg += "<polyline fill=\"none\" stroke=\"" + escape_markup(s.color) +
             "\" stroke-width=\"1.5\" stroke-linejoin=\"round\" points=\"";
      bool first = true;
      for (const std::size_t i : decimate_min_max(s.y, max_points)) {
        if (i >= x.size() || !std::isfinite(x[i])) {
          continue;
        }
        svg += first ? "" : " ";
        svg += px(to_px_x(x[i])) + "," + px(to_px_y(s.y[i]));
        first = false;
      }
      svg += "\"/>\n";
    } else {
      svg += "<text x=\"" + px(kLeft + plot_width / 2) + "\" y=\"" + px(top + kPanelHeight / 2) +
             "\" text-anchor=\"middle\" fill=\"#888888\">no data</text>\n";
    }
    svg += "</g>\n";
  }
  const double axis_title_y = plot_top + panels * kPanelHeight + (panels - 1) * kGap + 44.0;
  svg += "<text x=\"" + px(kLeft + plot_width / 2) + "\" y=\"" + px(axis_title_y) + "\" text-anchor=\"middle\">" +
         escape_markup(x_label) + "</text>\n";
  svg += "</svg>\n";
  return svg;
}

}  // namespace ridgeline::report
