#pragma once
// Private to ridgeline::render: a triangle model for the vehicle, loaded with terrain::read_mesh.

#include <string>
#include <vector>

#include <Eigen/Core>

#include "ridgeline/terrain/Expected.hpp"

namespace ridgeline::render::detail {

//! One material's triangles: interleaved position (3) + normal (3) floats, three vertices each.
struct ModelPart {
  std::vector<float> vertices;
  Eigen::Vector3f color{0.8F, 0.8F, 0.8F};
};

/**
 * A model normalised to its footprint: x in [-0.5, 0.5] (forward), y in [-0.5, 0.5] (left),
 * z from 0 (the ground) up, z in units of the mean of the x and y extents, so that scaling x by
 * the vehicle's length and y by its width gives the vehicle's footprint.
 */
struct VehicleModel {
  std::vector<ModelPart> parts;
  float height{0.5F};  //!< normalised height (z extent)
};

/**
 * Loads any mesh terrain::read_mesh reads (OBJ with MTL colours, glTF, ...; y-up formats turned
 * z-up as there): one part per material, smooth normals from the triangles. assimp runs in
 * read_mesh's child process, so a model it crashes on is an Error that names the file.
 */
Expected<VehicleModel> load_vehicle_model(const std::string& path);
//! A plain box with a dark nose, for when no model file is available.
VehicleModel box_vehicle_model();

}  // namespace ridgeline::render::detail
