#include "ridgeline/terrain/LayeredGrid.hpp"

#include "BlockReader.hpp"

namespace ridgeline::terrain {

std::vector<float>& LayeredGrid::add(const std::string& name, float fill) {
  auto& values = layers_[name];
  if (values.capacity() < geometry_.cell_count()) {
    values = detail::huge_page_vector(geometry_.cell_count(), fill);  // a page fault per 2 MiB, not 4 KiB
  } else {
    values.assign(geometry_.cell_count(), fill);
  }
  return values;
}

std::vector<std::string> LayeredGrid::names() const {
  std::vector<std::string> out;
  out.reserve(layers_.size());
  for (const auto& entry : layers_) {
    out.push_back(entry.first);
  }
  return out;
}

}  // namespace ridgeline::terrain
