#pragma once
// Private to ridgeline::render: a triangle model for the vehicle, from any triangle mesh.

#include <vector>

#include <Eigen/Core>

#include "ridgeline/grid/Expected.hpp"
#include "ridgeline/grid/TriangleMesh.hpp"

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
 * The model of a mesh (as terrain::read_mesh gives it: OBJ with MTL colours, glTF, ...): one part
 * per material (mesh.parts; all one grey part without), smooth normals from the triangles. A mesh
 * without triangles, with a vertex index or a part out of range is kInvalidArgument.
 */
Expected<VehicleModel> vehicle_model_from_mesh(const TriangleMesh& mesh);
//! A plain box with a dark nose, for when no model file is available.
VehicleModel box_vehicle_model();

}  // namespace ridgeline::render::detail
