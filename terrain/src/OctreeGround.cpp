// Ground extraction from OctoMap OcTrees (the only file of ridgeline::terrain that includes OctoMap).
#include "ridgeline/terrain/OctreeGround.hpp"

#include <octomap/AbstractOcTree.h>
#include <octomap/OcTree.h>

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <memory>
#include <sstream>

#include "IoUtil.hpp"
#include "ridgeline/grid/AtomicFile.hpp"
#include "ridgeline/terrain/Rasterize.hpp"

namespace ridgeline::terrain {
namespace {

// OctoMap reports read errors on std::cerr; libraries must not print, so its output is captured
// while it runs.
class CaptureCerr {
 public:
  CaptureCerr() : old_(std::cerr.rdbuf(buffer_.rdbuf())) {}
  ~CaptureCerr() { std::cerr.rdbuf(old_); }
  CaptureCerr(const CaptureCerr&) = delete;
  CaptureCerr& operator=(const CaptureCerr&) = delete;
  std::string text() const {
    std::string s = buffer_.str();
    while (!s.empty() && (s.back() == '\n' || s.back() == '\r')) {
      s.pop_back();
    }
    return s;
  }

 private:
  std::ostringstream buffer_;
  std::streambuf* old_;
};

// Parts of liboctomap (built without NDEBUG on Debian) print progress with fprintf(stderr), which
// cerr redirection cannot catch: file descriptor 2 is pointed at /dev/null while they run.
class SilenceStderrFd {
 public:
  SilenceStderrFd() {
    std::fflush(stderr);
    saved_ = ::dup(2);
    const int null_fd = ::open("/dev/null", O_WRONLY);
    if (saved_ >= 0 && null_fd >= 0) {
      ::dup2(null_fd, 2);
    }
    if (null_fd >= 0) {
      ::close(null_fd);
    }
  }
  ~SilenceStderrFd() {
    std::fflush(stderr);
    if (saved_ >= 0) {
      ::dup2(saved_, 2);
      ::close(saved_);
    }
  }
  SilenceStderrFd(const SilenceStderrFd&) = delete;
  SilenceStderrFd& operator=(const SilenceStderrFd&) = delete;

 private:
  int saved_{-1};
};

struct Voxel {
  std::uint32_t cell;
  float z_lo;
  float z_hi;
};

Expected<grid::LayeredGrid> ground_of_tree(const std::string& name, const octomap::OcTree& tree,
                                           const OctreeGroundParams& params) {
  if (!(params.clearance_height_m >= 0.0) || !(params.cell_size_m >= 0.0)) {
    return Error{ErrorCode::kInvalidArgument, name + ": clearance height and cell size must be non-negative"};
  }
  // Bounds of the occupied leaves.
  Bounds3 bounds;
  bool any = false;
  std::size_t leaves = 0;
  for (auto it = tree.begin_leafs(); it != tree.end_leafs(); ++it) {
    if (!tree.isNodeOccupied(*it)) {
      continue;
    }
    const octomap::point3d c = it.getCoordinate();
    const double h = it.getSize() / 2.0;
    const Eigen::Vector3d lo(c.x() - h, c.y() - h, c.z() - h);
    const Eigen::Vector3d hi(c.x() + h, c.y() + h, c.z() + h);
    bounds.min_m = any ? bounds.min_m.cwiseMin(lo) : lo;
    bounds.max_m = any ? bounds.max_m.cwiseMax(hi) : hi;
    any = true;
    ++leaves;
  }
  if (!any) {
    return detail::parse_error(name, "the OcTree has no occupied voxels");
  }
  const double cell = params.cell_size_m > 0.0 ? params.cell_size_m : tree.getResolution();
  // Shrink by a fraction of a voxel so that the grid edges follow the voxel faces.
  Bounds3 inner = bounds;
  inner.max_m.head<2>() -= Eigen::Vector2d::Constant(1e-6 * cell);
  auto geometry = geometry_from_bounds(inner, cell, params.max_cells);
  if (!geometry) {
    return Error{geometry.error().code, name + ": " + geometry.error().message, geometry.error().limit};
  }
  const grid::GridGeometry& g = *geometry;
  std::vector<Voxel> voxels;
  voxels.reserve(leaves);
  detail::ProgressTicker ticker(params.progress, "octree", leaves);
  std::size_t done = 0;
  for (auto it = tree.begin_leafs(); it != tree.end_leafs(); ++it) {
    if (!tree.isNodeOccupied(*it)) {
      continue;
    }
    const octomap::point3d c = it.getCoordinate();
    const double h = it.getSize() / 2.0;
    // Every cell whose centre lies in the voxel's footprint, or the cell of its centre if none does.
    const grid::Index lo = g.cell_at(grid::Position(c.x() - h + 0.5 * cell, c.y() - h + 0.5 * cell));
    const grid::Index hi = g.cell_at(grid::Position(c.x() + h - 0.5 * cell, c.y() + h - 0.5 * cell));
    const Voxel proto{0, static_cast<float>(c.z() - h), static_cast<float>(c.z() + h)};
    if (lo.x() > hi.x() || lo.y() > hi.y()) {
      const grid::Index ci = g.cell_at(grid::Position(c.x(), c.y()));
      if (g.contains(ci)) {
        voxels.push_back(proto);
        voxels.back().cell = static_cast<std::uint32_t>(g.linear(ci));
      }
    } else {
      for (int y = std::max(lo.y(), 0); y <= std::min(hi.y(), g.height - 1); ++y) {
        for (int x = std::max(lo.x(), 0); x <= std::min(hi.x(), g.width - 1); ++x) {
          voxels.push_back(proto);
          voxels.back().cell = static_cast<std::uint32_t>(g.linear(grid::Index(x, y)));
        }
      }
    }
    if (!ticker.tick(++done)) {
      return detail::cancelled(name);
    }
  }
  std::sort(voxels.begin(), voxels.end(),
            [](const Voxel& a, const Voxel& b) { return a.cell != b.cell ? a.cell < b.cell : a.z_lo < b.z_lo; });
  grid::LayeredGrid grid(g);
  auto& elevation = grid.add(grid::layers::kElevation, NAN);
  auto& zmin = grid.add(grid::layers::kMin, NAN);
  auto& zmax = grid.add(grid::layers::kMax, NAN);
  auto& count = grid.add(grid::layers::kCount, 0.0F);
  auto& clutter = grid.add(grid::layers::kClutter, NAN);
  const auto clearance = static_cast<float>(params.clearance_height_m);
  for (std::size_t i = 0; i < voxels.size();) {
    std::size_t j = i;
    while (j < voxels.size() && voxels[j].cell == voxels[i].cell) {
      ++j;
    }
    const std::uint32_t c = voxels[i].cell;
    zmin[c] = voxels[i].z_lo;
    count[c] = static_cast<float>(j - i);
    float top = voxels[i].z_hi;
    float top_size = voxels[i].z_hi - voxels[i].z_lo;
    float highest = top;
    float ground = NAN;
    for (std::size_t k = i + 1; k <= j; ++k) {
      if (k < j && voxels[k].z_lo <= top + 1e-4F) {  // touching or overlapping: the same solid
        if (voxels[k].z_hi > top) {
          top = voxels[k].z_hi;
          top_size = voxels[k].z_hi - voxels[k].z_lo;
        }
        highest = std::max(highest, top);
        continue;
      }
      const float next_bottom = k < j ? voxels[k].z_lo : INFINITY;
      if (next_bottom - top >= clearance) {
        ground = top - 0.5F * top_size;  // the surface lies inside its voxel: take the centre
        break;
      }
      if (k < j) {
        top = voxels[k].z_hi;
        top_size = voxels[k].z_hi - voxels[k].z_lo;
        highest = std::max(highest, top);
      }
    }
    for (std::size_t k = i; k < j; ++k) {
      highest = std::max(highest, voxels[k].z_hi);
    }
    elevation[c] = ground;
    zmax[c] = highest;
    clutter[c] = 0.0F;
    i = j;
  }
  ticker.finish();
  return grid;
}

bool starts_with_line(const std::string& path, const std::string& prefix) {
  std::ifstream in(path, std::ios::binary);
  std::string line;
  return static_cast<bool>(std::getline(in, line)) && line.rfind(prefix, 0) == 0;
}

}  // namespace

Expected<grid::LayeredGrid> read_octree_ground(const std::string& path, const OctreeGroundParams& params) {
  {
    std::ifstream probe(path, std::ios::binary);
    if (!probe) {
      return detail::io_error(path, std::strerror(errno));
    }
  }
  const std::string ext = detail::lower_extension(path);
  std::unique_ptr<octomap::OcTree> tree;
  CaptureCerr capture;
  auto quiet = std::make_unique<SilenceStderrFd>();
  if (ext == "bt") {
    if (!starts_with_line(path, "# Octomap OcTree binary file")) {
      return detail::parse_error(path, "not an OctoMap binary file (no '# Octomap OcTree binary file' line)");
    }
    tree = std::make_unique<octomap::OcTree>(0.1);
    if (!tree->readBinary(path)) {
      return detail::parse_error(path, "OctoMap could not read the binary OcTree: " + capture.text());
    }
  } else if (ext == "ot") {
    if (!starts_with_line(path, "# Octomap OcTree file")) {
      return detail::parse_error(path, "not an OctoMap file (no '# Octomap OcTree file' line)");
    }
    std::unique_ptr<octomap::AbstractOcTree> abstract(octomap::AbstractOcTree::read(path));
    if (!abstract) {
      return detail::parse_error(path, "OctoMap could not read the OcTree: " + capture.text());
    }
    auto* as_tree = dynamic_cast<octomap::OcTree*>(abstract.get());
    if (as_tree == nullptr) {
      return Error{ErrorCode::kUnsupported,
                   path + ": the tree type '" + abstract->getTreeType() + "' is not an OcTree"};
    }
    abstract.release();
    tree.reset(as_tree);
  } else {
    return Error{ErrorCode::kUnsupported, path + ": OcTrees must be .bt or .ot files"};
  }
  if (!(tree->getResolution() > 0.0) || !std::isfinite(tree->getResolution())) {
    return detail::parse_error(path, "the OcTree's resolution is not a positive number");
  }
  if (tree->size() == 0) {
    return detail::parse_error(path, "the OcTree is empty");
  }
  quiet.reset();  // progress callbacks may print
  return ground_of_tree(path, *tree, params);
}

namespace {

Expected<std::unique_ptr<octomap::OcTree>> tree_of_cloud(const PointCloud& cloud, double resolution_m) {
  if (!(resolution_m > 0.0)) {
    return Error{ErrorCode::kInvalidArgument, "OcTree resolution must be positive"};
  }
  if (cloud.empty()) {
    return Error{ErrorCode::kInvalidArgument, "no points to insert into an OcTree"};
  }
  SilenceStderrFd quiet;
  auto tree = std::make_unique<octomap::OcTree>(resolution_m);
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    const Eigen::Vector3d p = cloud.position(i);
    tree->updateNode(octomap::point3d(static_cast<float>(p.x()), static_cast<float>(p.y()), static_cast<float>(p.z())),
                     true, true);
  }
  tree->updateInnerOccupancy();
  return tree;
}

}  // namespace

Status write_octree(const std::string& path, const PointCloud& cloud, double resolution_m) {
  auto tree = tree_of_cloud(cloud, resolution_m);
  if (!tree) {
    return Error{tree.error().code, path + ": " + tree.error().message};
  }
  AtomicFile file(path);
  CaptureCerr capture;
  SilenceStderrFd quiet;
  // writeBinary() reports on stderr; its quiet twin needs the tree in max-likelihood form first.
  (*tree)->toMaxLikelihood();
  (*tree)->prune();
  if (!(*tree)->writeBinaryConst(file.temp_path())) {
    return detail::io_error(path, "OctoMap could not write the OcTree: " + capture.text());
  }
  return file.commit();
}

Expected<grid::LayeredGrid> octree_ground_from_cloud(const PointCloud& cloud, double resolution_m,
                                                     const OctreeGroundParams& params) {
  auto tree = tree_of_cloud(cloud, resolution_m);
  if (!tree) {
    return tree.error();
  }
  return ground_of_tree("point cloud", **tree, params);
}

}  // namespace ridgeline::terrain
