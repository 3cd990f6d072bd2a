#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace ridgeline {

/**
 * A triangle mesh (vertices relative to offset_m as in PointCloud, and triangles as three vertex
 * indices, counter-clockwise seen from above for an upward-facing surface). terrain::read_mesh reads
 * one; render draws one as the vehicle model.
 */
struct TriangleMesh {
  //! A run of triangles that came from one mesh of the file, with its material's colour.
  struct Part {
    std::size_t first_triangle{0};
    std::size_t triangle_count{0};
    //! The material's diffuse colour (glTF: its base colour), RGB in [0, 1]; 0.8 grey without one.
    Eigen::Vector3f color{0.8F, 0.8F, 0.8F};
  };

  Eigen::Vector3d offset_m{0.0, 0.0, 0.0};
  std::vector<Eigen::Vector3f> vertices;
  std::vector<std::array<std::uint32_t, 3>> triangles;
  //! What the reader found doubtful, for the user (e.g. a mesh taller than wide: a y-up export?).
  std::vector<std::string> warnings;
  //! read_mesh: the file's meshes in order, covering `triangles`; empty for meshes built in memory.
  std::vector<Part> parts;

  Eigen::Vector3d position(std::size_t i) const { return offset_m + vertices[i].cast<double>(); }
};

}  // namespace ridgeline
