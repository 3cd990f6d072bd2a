#pragma once
// The vehicle model a replay draws, read from a mesh file.

#include <memory>
#include <string>

#include "ridgeline/grid/Expected.hpp"
#include "ridgeline/terrain/PointCloud.hpp"

namespace ridgeline::pipeline {

/**
 * Reads a vehicle model for render::RenderParams::vehicle_model: any mesh terrain::read_mesh
 * reads (OBJ with MTL colours, glTF, ...). assimp runs in read_mesh's child process, so a model it
 * crashes on is an Error that names the file. An empty `path` is the default, data/models/rover.obj
 * of the source tree or its installed copy (share/ridgeline/models/), and null (a plain box) when
 * neither can be read; a `path` that cannot be opened is kIo naming it.
 */
Expected<std::shared_ptr<const TriangleMesh>> load_vehicle_model(const std::string& path);

}  // namespace ridgeline::pipeline
