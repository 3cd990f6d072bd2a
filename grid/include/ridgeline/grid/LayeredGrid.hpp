#pragma once

#include <map>
#include <string>
#include <utility>
#include <vector>

#include "ridgeline/grid/GridGeometry.hpp"

namespace ridgeline::grid {

/**
 * A grid geometry with named float layers (`elevation`, `slope`, ...), as in grid_map.
 * Every layer has geometry.cell_count() values, row-major; NaN marks an unknown cell.
 */
class LayeredGrid {
 public:
  LayeredGrid() = default;
  explicit LayeredGrid(const GridGeometry& geometry) : geometry_(geometry) {}

  const GridGeometry& geometry() const { return geometry_; }
  //! Sets the CRS of the geometry (the cells stay as they are).
  void set_crs(Crs crs) { geometry_.crs = std::move(crs); }

  //! Adds (or resets) a layer filled with `fill`, and returns it.
  std::vector<float>& add(const std::string& name, float fill);
  //! Adds (or replaces) a layer with these values (geometry().cell_count() of them), moved in
  //! without a fill or a copy, and returns it.
  std::vector<float>& add(const std::string& name, std::vector<float>&& values);
  bool has(const std::string& name) const { return layers_.count(name) != 0; }
  //! The layer called `name`; throws std::out_of_range if there is none (a programming error).
  std::vector<float>& layer(const std::string& name) { return layers_.at(name); }
  const std::vector<float>& layer(const std::string& name) const { return layers_.at(name); }
  void erase(const std::string& name) { layers_.erase(name); }
  std::vector<std::string> names() const;

  float at(const std::string& name, const Index& c) const { return layer(name)[geometry_.linear(c)]; }

 private:
  GridGeometry geometry_;
  std::map<std::string, std::vector<float>> layers_;
};

}  // namespace ridgeline::grid
