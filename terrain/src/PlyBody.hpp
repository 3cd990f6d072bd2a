#pragma once
// Binary PLY point clouds read by ridgeline itself (private to ridgeline::terrain; no PCL here).

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "BlockReader.hpp"
#include "IoUtil.hpp"
#include "ridgeline/terrain/TerrainIo.hpp"

namespace ridgeline::terrain::detail {

//! Where the vertices of a binary PLY are and where x, y and z lie in their records.
struct PlyBodyLayout {
  bool big_endian{false};
  std::uint64_t vertex_offset{0};  //!< byte offset of the first vertex record in the file
  std::uint64_t vertex_count{0};
  std::uint64_t record_size{0};             //!< bytes of one vertex record
  std::uint64_t xyz_offset[3]{0, 0, 0};     //!< byte offsets of x, y and z within a record
  bool xyz_double[3]{false, false, false};  //!< float64 (else float32)
  std::vector<PlyElement> after;            //!< the elements after the vertices: their sizes are checked
  //! Drop points with a NaN coordinate silently (an organised PCD cloud, where NaN is "no return").
  bool drop_nan{false};
};

/**
 * The layout read_ply_body reads, or nullopt when the file is left to PCL's reader: ascii; no
 * single `vertex` element with float or double x, y and z; a list property in the vertex element
 * or in an element before it (the records then have no fixed size); anything PCL's PLYReader
 * reads in a way of its own (obj_info lines, `camera` or `range_grid` elements, colours other
 * than uchar red green blue [alpha] in a row, repeated names, list lengths it does not take).
 * PCL then gives exactly what it always gave, errors included.
 */
std::optional<PlyBodyLayout> ply_body_layout(const PlyHeader& header);

/**
 * Reads the vertices of `layout` into a cloud in large blocks (also the points of a binary PCD,
 * described as such a layout), with the result of PCL's reader
 * (read_ply_cloud_pcl): the same points in the same order, the same Errors for non-finite
 * coordinates (or the points dropped with options.skip_invalid_points), "no valid points".
 * The file must hold every element the header declares (the lists after the vertices are walked,
 * not kept): a shorter one is a kParse Error naming the file. Progress goes to options.progress
 * as stage "read"; a false return from it gives kCancelled. Memory: the cloud and one block.
 */
Expected<PointCloud> read_ply_body(const std::string& path, const PlyBodyLayout& layout, const LoadOptions& options);

/**
 * read_ply_cloud the way it was before read_ply_body: the header check, then PCL's PLYReader in a
 * child process for every file. The reference that read_ply_body is tested against.
 */
Expected<PointCloud> read_ply_cloud_pcl(const std::string& path, const LoadOptions& options = {});

}  // namespace ridgeline::terrain::detail
