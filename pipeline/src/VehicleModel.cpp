#include "ridgeline/pipeline/VehicleModel.hpp"

#include <fstream>
#include <utility>

#include "ridgeline/terrain/TerrainIo.hpp"

namespace ridgeline::pipeline {
namespace {

bool readable(const std::string& path) {
  std::ifstream in(path);
  return static_cast<bool>(in);
}

}  // namespace

Expected<std::shared_ptr<const TriangleMesh>> load_vehicle_model(const std::string& path) {
  std::string model_path = path;
  if (model_path.empty()) {
    // The source tree's model, else the installed copy (cmake --install puts it in share/).
    model_path = readable(RIDGELINE_DEFAULT_VEHICLE_MODEL) ? std::string(RIDGELINE_DEFAULT_VEHICLE_MODEL)
                                                           : std::string(RIDGELINE_INSTALLED_VEHICLE_MODEL);
    if (!readable(model_path)) {
      return std::shared_ptr<const TriangleMesh>();
    }
  } else if (!readable(model_path)) {
    return Error{ErrorCode::kIo, path + ": cannot open the vehicle model"};
  }
  // The limits of the terrain options (--import-timeout, --max-points) do not apply here.
  Expected<TriangleMesh> mesh = terrain::read_mesh(model_path);
  if (!mesh) {
    return Error{mesh.error().code, "cannot load the vehicle model: " + mesh.error().message};
  }
  return std::shared_ptr<const TriangleMesh>(std::make_shared<TriangleMesh>(std::move(*mesh)));
}

}  // namespace ridgeline::pipeline
