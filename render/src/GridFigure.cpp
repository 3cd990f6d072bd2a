#include "ridgeline/render/GridFigure.hpp"

#include <algorithm>
#include <cmath>

namespace ridgeline::render {

raster::Image draw_grid_figure(const grid::CostGrid& grid, const GridFigureContent& content,
                               const GridFigureStyle& style) {
  const auto& geo = grid.geometry;
  int s = style.cell_px;
  if (s <= 0) {
    s = std::clamp(720 / std::max({geo.width, geo.height, 1}), 1, 40);
  }
  Canvas canvas(geo.width * s, geo.height * s);
  auto px_x = [s](double cx) { return cx * s; };
  auto px_y = [s, &geo](double cy) { return (geo.height - cy) * s; };
  for (int y = 0; y < geo.height; ++y) {
    for (int x = 0; x < geo.width; ++x) {
      const float c = grid.at(grid::Index(x, y));
      Rgb color{255, 255, 255};
      if (grid::CostGrid::is_lethal(c)) {
        color = {0, 0, 0};
      } else if (content.inflated != nullptr && grid::CostGrid::is_lethal(content.inflated->at(grid::Index(x, y)))) {
        color = {150, 150, 150};
      } else if (grid::CostGrid::is_unknown(c)) {
        color = {214, 196, 170};
      } else if (c > 0.0F) {
        const auto v = static_cast<std::uint8_t>(255 - std::lround(std::min(c, 1.0F) * 140.0F));
        color = {v, v, v};
      }
      const int top = (geo.height - 1 - y) * s;
      canvas.fill_rect(x * s, top, (x + 1) * s, top + s, color);
    }
  }
  for (const std::uint32_t i : content.expanded) {
    const grid::Index c = geo.cell_of_linear(i);
    const int top = (geo.height - 1 - c.y()) * s;
    for (int y = top; y < top + s; ++y) {
      for (int x = c.x() * s; x < (c.x() + 1) * s; ++x) {
        canvas.blend(x, y, {80, 140, 230}, 0.55);
      }
    }
  }
  if (style.grid_lines && s >= 8) {
    for (int x = 0; x <= geo.width; ++x) {
      canvas.fill_rect(x * s, 0, x * s + 1, geo.height * s, {200, 200, 200});
    }
    for (int y = 0; y <= geo.height; ++y) {
      canvas.fill_rect(0, y * s, geo.width * s, y * s + 1, {200, 200, 200});
    }
  }
  const double thick = std::max(2.0, s * 0.22);
  auto polyline = [&](const std::vector<grid::Index>& cells, double width, Rgb color) {
    for (std::size_t i = 1; i < cells.size(); ++i) {
      canvas.line(px_x(cells[i - 1].x() + 0.5), px_y(cells[i - 1].y() + 0.5), px_x(cells[i].x() + 0.5),
                  px_y(cells[i].y() + 0.5), width, color);
    }
  };
  polyline(content.path, thick, {220, 30, 30});
  polyline(content.pruned, thick, {245, 200, 0});
  for (const auto& c : content.pruned) {
    canvas.disc(px_x(c.x() + 0.5), px_y(c.y() + 0.5), thick * 1.2, {245, 200, 0});
  }
  const double marker = std::max(5.0, s * 0.4);
  if (content.start != nullptr) {
    canvas.disc(px_x(content.start->x() + 0.5), px_y(content.start->y() + 0.5), marker, {220, 30, 30});
  }
  if (content.goal != nullptr) {
    canvas.disc(px_x(content.goal->x() + 0.5), px_y(content.goal->y() + 0.5), marker, {30, 60, 220});
  }
  return std::move(canvas.image());
}

}  // namespace ridgeline::render
