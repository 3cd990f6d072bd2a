#include "ridgeline/terrain/Traversability.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <optional>
#include <string>

#include "ridgeline/grid/DistanceTransform.hpp"
#include "ridgeline/grid/Format.hpp"
#include "ridgeline/grid/Units.hpp"
#include "ridgeline/grid/detail/LayerMemory.hpp"
#include "ridgeline/grid/detail/Parallel.hpp"
#include "ridgeline/terrain/Features.hpp"
#include "ridgeline/terrain/Rasterize.hpp"

namespace ridgeline::terrain {

const char* to_string(UnknownPolicy policy) {
  switch (policy) {
    case UnknownPolicy::kUnknown:
      return "unknown";
    case UnknownPolicy::kLethal:
      return "lethal";
    case UnknownPolicy::kCost:
      return "cost";
  }
  return "?";
}

const EnumNames<UnknownPolicy>& unknown_policy_names() {
  static const auto table = enum_names({UnknownPolicy::kUnknown, UnknownPolicy::kLethal, UnknownPolicy::kCost});
  return table;
}

Expected<UnknownPolicy> unknown_policy_from_string(const std::string& word) {
  return parse_enum(unknown_policy_names(), word, "unknown");
}

namespace {

Error invalid(const std::string& what) { return Error{ErrorCode::kInvalidArgument, "traversability: " + what}; }

// Cost of one feature value: 0 up to safe, rising linearly to 1 at max, lethal (inf) beyond.
float feature_cost(float v, double safe, double max) {
  if (std::isnan(v)) {
    return NAN;
  }
  if (v > max) {
    return grid::CostGrid::kLethal;
  }
  if (v <= safe) {
    return 0.0F;
  }
  return static_cast<float>((v - safe) / (max - safe));
}

// The median (the element at size / 2 in sorted order) of the positive counts, none if none is.
// Counts are whole numbers: a histogram finds it without a copy of the layer; other values fall
// back to nth_element on a copy.
std::optional<float> median_positive_count(const std::vector<float>& count) {
  constexpr int kBins = 4096;
  std::vector<std::size_t> histogram(kBins, 0);
  std::size_t positive = 0;
  bool whole = true;
  for (float n : count) {
    if (n > 0.0F) {
      ++positive;
      if (n != std::floor(n)) {
        whole = false;
      } else if (n < kBins) {
        ++histogram[static_cast<std::size_t>(n)];
      }  // larger whole counts lie above every bin
    }
  }
  if (positive == 0) {
    return std::nullopt;
  }
  if (whole) {
    const std::size_t rank = positive / 2;
    std::size_t below = 0;
    for (int b = 1; b < kBins; ++b) {
      below += histogram[static_cast<std::size_t>(b)];
      if (below > rank) {
        return static_cast<float>(b);
      }
    }
  }
  std::vector<float> counts;
  counts.reserve(positive);
  for (float n : count) {
    if (n > 0.0F) {
      counts.push_back(n);
    }
  }
  auto mid = counts.begin() + static_cast<std::ptrdiff_t>(counts.size() / 2);
  std::nth_element(counts.begin(), mid, counts.end());
  return *mid;
}

}  // namespace

Status validate(const TraversabilityParams& p) {
  const struct {
    const char* name;
    double safe;
    double max;
  } limits[] = {{"slope_deg", p.safe_slope_deg, p.max_slope_deg},
                {"rise_m", p.safe_rise_m, p.max_rise_m},
                {"drop_m", p.safe_drop_m, p.max_drop_m},
                {"roughness_m", p.safe_roughness_m, p.max_roughness_m},
                {"gully_depth_m", p.safe_gully_depth_m, p.max_gully_depth_m}};
  for (const auto& l : limits) {
    if (!(l.safe >= 0.0) || !(l.max > l.safe) || !std::isfinite(l.max)) {
      return invalid(std::string("need 0 <= safe_") + l.name + " < max_" + l.name + " (finite)");
    }
  }
  if (p.max_slope_deg >= 90.0) {
    return invalid("max_slope_deg must be below 90");
  }
  const double weights[] = {p.slope_weight, p.step_weight, p.roughness_weight, p.gully_weight};
  double sum = 0.0;
  for (double w : weights) {
    if (!(w >= 0.0) || !std::isfinite(w)) {
      return invalid("weights must be finite and non-negative");
    }
    sum += w;
  }
  if (!(sum > 0.0)) {
    return invalid("at least one weight must be positive");
  }
  const double lengths[] = {p.footprint_radius_m, p.clearance_height_m, p.safety_margin_m,   p.roughness_radius_m,
                            p.step_radius_m,      p.gully_max_width_m,  p.gully_min_depth_m, p.hole_fill_radius_m};
  for (double l : lengths) {
    if (!(l >= 0.0) || !std::isfinite(l)) {
      return invalid("radii, heights, widths and margins must be finite and non-negative");
    }
  }
  if (!(p.unknown_cost >= 0.0 && p.unknown_cost <= 1.0)) {
    return invalid("unknown_cost must lie in [0, 1]");
  }
  return {};
}

ResolutionReport resolve_features(const grid::LayeredGrid& grid, const TraversabilityParams& p) {
  const double c = grid.geometry().resolution_m;
  const std::string cell = "cells of " + compact_number(c) + " m";
  // Dense cells: the median sample count of the known cells reaches the in-cell plane's minimum.
  bool dense = false;
  if (grid.has(grid::layers::kCount) && grid.has(grid::layers::kPointRoughness)) {
    const std::optional<float> median = median_positive_count(grid.layer(grid::layers::kCount));
    if (median) {
      dense = is_dense_cell(*median, c, step_scale_m(p));
    }
  }
  const std::string sparse = dense ? ""
                                   : " and the samples are too few inside the cells to measure it there (the "
                                     "median cell needs " +
                                         std::to_string(RasterizeParams::kMinPlaneSamples) + ", at most " +
                                         compact_number(step_scale_m(p)) + " m apart)";
  ResolutionReport r;
  r.slope.reason = "Horn's 3x3 window over " + compact_number(2.0 * c) + " m";
  if (2.0 * c > 2.0 * p.footprint_radius_m) {
    r.slope.reason += ": steeper pitches shorter than that are averaged away";
  }
  if (c <= step_scale_m(p)) {
    r.step.reason =
        "between neighbouring cells within " + compact_number(std::max(p.step_radius_m, c * std::sqrt(2.0))) + " m";
  } else if (dense) {
    r.step.source = "points";
    r.step.reason = cell + " are coarser than footprint_radius_m (" + compact_number(step_scale_m(p)) +
                    " m): rises are measured from the samples above each cell's ground plane; drops are not resolved";
  } else {
    r.step = {false, "none",
              cell + " are coarser than footprint_radius_m (" + compact_number(step_scale_m(p)) + " m)" + sparse};
  }
  if (c <= p.roughness_radius_m) {
    r.roughness.reason =
        "plane fit over neighbouring cells within " + compact_number(std::max(p.roughness_radius_m, c)) + " m";
  } else if (dense) {
    r.roughness.source = "points";
    r.roughness.reason = cell + " are coarser than roughness_radius_m (" + compact_number(p.roughness_radius_m) +
                         " m): measured from the samples inside each cell about their plane";
  } else {
    r.roughness = {
        false, "none",
        cell + " are coarser than roughness_radius_m (" + compact_number(p.roughness_radius_m) + " m)" + sparse};
  }
  if (c <= 0.5 * p.gully_max_width_m) {
    r.gully.reason = "trenches up to gully_max_width_m (" + compact_number(p.gully_max_width_m) + " m) across";
  } else {
    r.gully = {false, "none",
               cell + " are coarser than half of gully_max_width_m (" + compact_number(p.gully_max_width_m) +
                   " m): a trench that narrow falls between cells"};
  }
  return r;
}

Expected<ResolutionReport> compute_features(grid::LayeredGrid& grid, const TraversabilityParams& p,
                                            const grid::ProgressCallback& progress) {
  const grid::GridGeometry& g = grid.geometry();
  const ResolutionReport r = resolve_features(grid, p);
  const std::vector<float>& z = grid.layer(grid::layers::kElevation);
  // Computed before any layer is added, so that a cancelled call leaves the grid as it was.
  std::optional<std::vector<float>> roughness;
  if (r.roughness.source == "grid") {
    Expected<std::vector<float>> computed = compute_roughness(g, z, p.roughness_radius_m, progress);
    if (!computed) {
      return computed.error();
    }
    roughness = std::move(*computed);
  }
  std::optional<StepLayers> step;
  if (r.step.source == "grid") {
    Expected<StepLayers> computed = compute_step(g, z, p.step_radius_m, progress);
    if (!computed) {
      return computed.error();
    }
    step = std::move(*computed);
  }
  std::optional<std::vector<float>> gully;
  if (r.gully.resolved) {
    Expected<std::vector<float>> computed =
        compute_gully_depth(g, z, p.gully_max_width_m, p.gully_min_depth_m, progress);
    if (!computed) {
      return computed.error();
    }
    gully = std::move(*computed);
  }
  grid.add(grid::layers::kSlope, grid::compute_slope_deg(g, z));
  if (roughness) {
    grid.add(grid::layers::kRoughness, std::move(*roughness));
  } else if (r.roughness.source == "points") {
    grid.add(grid::layers::kRoughness, grid::detail::copy_of(grid.layer(grid::layers::kPointRoughness)));
  } else {
    grid.add(grid::layers::kRoughness, NAN);
  }
  if (step) {
    grid.add(grid::layers::kRise, std::move(step->rise));
    grid.add(grid::layers::kDrop, std::move(step->drop));
    grid.add(grid::layers::kStep, std::move(step->step));
  } else {
    // Not measured between cells; compute_cost still counts the clutter above each cell's ground.
    grid.add(grid::layers::kRise, NAN);
    grid.add(grid::layers::kDrop, NAN);
    if (r.step.source == "points" && grid.has(grid::layers::kClutter)) {
      grid.add(grid::layers::kStep, grid::detail::copy_of(grid.layer(grid::layers::kClutter)));
    } else {
      grid.add(grid::layers::kStep, NAN);
    }
  }
  if (gully) {
    grid.add(grid::layers::kGully, std::move(*gully));
  } else {
    grid.add(grid::layers::kGully, NAN);
  }
  return r;
}

Expected<TraversabilityResult> compute_cost(const grid::LayeredGrid& grid, const TraversabilityParams& p) {
  if (Status s = validate(p); !s) {
    return s.error();
  }
  for (const char* name : {grid::layers::kElevation, grid::layers::kSlope, grid::layers::kRoughness,
                           grid::layers::kRise, grid::layers::kDrop, grid::layers::kGully}) {
    if (!grid.has(name)) {
      return invalid(std::string("the grid has no '") + name + "' layer (run compute_features first)");
    }
  }
  const grid::GridGeometry& g = grid.geometry();
  const auto& elevation = grid.layer(grid::layers::kElevation);
  const auto& slope = grid.layer(grid::layers::kSlope);
  const auto& roughness = grid.layer(grid::layers::kRoughness);
  const auto& rise = grid.layer(grid::layers::kRise);
  const auto& drop = grid.layer(grid::layers::kDrop);
  const auto& gully = grid.layer(grid::layers::kGully);
  // Clutter counts as a rise. In cells coarser than the step scale that are too sparse for an
  // in-cell plane, the samples also spread by the relief across the cell: that part (up to
  // sqrt(2) c tan(slope)) is not clutter.
  const std::vector<float>* clutter = grid.has(grid::layers::kClutter) ? &grid.layer(grid::layers::kClutter) : nullptr;
  const std::vector<float>* count = grid.has(grid::layers::kCount) ? &grid.layer(grid::layers::kCount) : nullptr;
  const bool coarse = g.resolution_m > step_scale_m(p);
  const double diagonal = std::sqrt(2.0) * g.resolution_m;
  TraversabilityResult result;
  result.cost.geometry = g;
  result.cost.cost = grid::detail::layer_of(g.cell_count(), grid::CostGrid::kFree);
  std::vector<float>& cost = result.cost.cost;
  std::vector<std::uint8_t> lethal = grid::detail::layer_of<std::uint8_t>(cost.size(), 0);
  // Rows are independent: each counts its lethal cells by cause, and the counts are summed after.
  struct Counts {
    std::size_t slope{0}, step{0}, roughness{0}, gully{0}, lethal{0};
  };
  std::vector<Counts> row_counts(static_cast<std::size_t>(g.height));
  const int w = g.width;
  grid::detail::parallel_rows(g.height, [&](int y_begin, int y_end) {
    for (int y = y_begin; y < y_end; ++y) {
      Counts counted;  // in registers, not through memory cell after cell
      for (std::size_t i = static_cast<std::size_t>(y) * w; i < static_cast<std::size_t>(y + 1) * w; ++i) {
        if (std::isnan(elevation[i])) {
          switch (p.unknown_policy) {
            case UnknownPolicy::kUnknown:
              cost[i] = grid::CostGrid::kUnknown;
              break;
            case UnknownPolicy::kLethal:
              cost[i] = grid::CostGrid::kLethal;
              lethal[i] = 1;
              ++counted.lethal;
              break;
            case UnknownPolicy::kCost:
              cost[i] = static_cast<float>(p.unknown_cost);
              break;
          }
          continue;
        }
        float up = rise[i];
        if (clutter != nullptr && !std::isnan((*clutter)[i])) {
          float above = (*clutter)[i];
          if (coarse && (count == nullptr || !is_dense_cell((*count)[i], g.resolution_m, step_scale_m(p))) &&
              !std::isnan(slope[i])) {
            // (No clutter stays none: the tangent is only taken when there is some.)
            above = above > 0.0F ? std::max(0.0F, above - static_cast<float>(diagonal * std::tan(slope[i] * kDegToRad)))
                                 : 0.0F;
          }
          up = std::isnan(up) ? above : std::max(up, above);
        }
        const float c_slope = feature_cost(slope[i], p.safe_slope_deg, p.max_slope_deg);
        const float c_rise = feature_cost(up, p.safe_rise_m, p.max_rise_m);
        const float c_drop = feature_cost(drop[i], p.safe_drop_m, p.max_drop_m);
        const float c_step = std::isnan(c_rise) ? c_drop : (std::isnan(c_drop) ? c_rise : std::max(c_rise, c_drop));
        const float c_rough = feature_cost(roughness[i], p.safe_roughness_m, p.max_roughness_m);
        const float c_gully = feature_cost(gully[i], p.safe_gully_depth_m, p.max_gully_depth_m);
        const std::pair<float, double> parts[] = {{c_slope, p.slope_weight},
                                                  {c_step, p.step_weight},
                                                  {c_rough, p.roughness_weight},
                                                  {c_gully, p.gully_weight}};
        counted.slope += std::isinf(c_slope) ? 1 : 0;
        counted.step += std::isinf(c_step) ? 1 : 0;
        counted.roughness += std::isinf(c_rough) ? 1 : 0;
        counted.gully += std::isinf(c_gully) ? 1 : 0;
        double sum = 0.0;
        double wsum = 0.0;
        bool is_lethal = false;
        for (const auto& [c, weight] : parts) {
          if (std::isinf(c)) {  // beyond a limit: lethal whatever the weights
            is_lethal = true;
            break;
          }
          if (std::isnan(c) || weight <= 0.0) {
            continue;
          }
          sum += weight * c;
          wsum += weight;
        }
        if (is_lethal) {
          cost[i] = grid::CostGrid::kLethal;
          lethal[i] = 1;
          ++counted.lethal;
        } else {
          cost[i] = wsum > 0.0 ? static_cast<float>(std::min(1.0, sum / wsum)) : 0.0F;
        }
      }
      row_counts[static_cast<std::size_t>(y)] = counted;
    }
  });
  std::size_t lethal_cells = 0;
  for (const Counts& c : row_counts) {
    result.lethal_slope += c.slope;
    result.lethal_step += c.step;
    result.lethal_roughness += c.roughness;
    result.lethal_gully += c.gully;
    lethal_cells += c.lethal;
  }
  result.lethal_before_inflation = lethal_cells;
  result.obstacle_distance_m = grid::distance_transform(g, lethal);
  const double radius = p.footprint_radius_m + p.safety_margin_m;
  if (radius > 0.0) {
    const auto limit = static_cast<float>(radius * (1.0 + 1e-9));
    const std::vector<float>& distance = result.obstacle_distance_m;
    grid::detail::parallel_rows(g.height, [&](int y_begin, int y_end) {
      for (std::size_t i = static_cast<std::size_t>(y_begin) * w; i < static_cast<std::size_t>(y_end) * w; ++i) {
        if (distance[i] <= limit) {
          cost[i] = grid::CostGrid::kLethal;
        }
      }
    });
  }
  return result;
}

}  // namespace ridgeline::terrain
