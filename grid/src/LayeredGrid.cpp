#include "ridgeline/grid/LayeredGrid.hpp"

#include "ridgeline/grid/detail/LayerMemory.hpp"

namespace ridgeline::grid {

std::vector<float>& LayeredGrid::add(const std::string& name, float fill) {
  auto& values = layers_[name];
  detail::assign_layer(values, geometry_.cell_count(), fill);
  return values;
}

std::vector<float>& LayeredGrid::add(const std::string& name, std::vector<float>&& values) {
  auto& layer = layers_[name];
  layer = std::move(values);
  return layer;
}

std::vector<std::string> LayeredGrid::names() const {
  std::vector<std::string> out;
  out.reserve(layers_.size());
  for (const auto& entry : layers_) {
    out.push_back(entry.first);
  }
  return out;
}

}  // namespace ridgeline::grid
