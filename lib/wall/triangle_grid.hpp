#pragma once
// Uniform grid over a triangle mesh for the mesh-wall contact search: each cell lists every
// triangle that comes within `reach` of some point of the cell, so the one cell that contains a
// sphere centre lists every triangle the sphere (radius <= reach) can touch. O(1) per query.

#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include "lib/wall/triangle_mesh.hpp"

namespace fiberdem {

class TriangleGrid {
  public:
    TriangleGrid() = default;
    /// reach [m] > 0: the largest sphere radius. The cell size is at least 2 reach and grows so
    /// that the grid has at most max_cells cells.
    TriangleGrid(const TriangleMesh& mesh, double reach, std::size_t max_cells = 1u << 22);

    /// Triangles within reach of x [m] (and maybe a few more); empty outside the grid.
    std::span<const std::int32_t> candidates(const Vec3& x) const {
        const Vec3 s = (x - lo_) * inv_h_;
        if (!(s.x() >= 0.0 && s.y() >= 0.0 && s.z() >= 0.0)) return {};
        const auto ix = static_cast<std::size_t>(s.x()), iy = static_cast<std::size_t>(s.y()),
                   iz = static_cast<std::size_t>(s.z());
        if (ix >= dims_[0] || iy >= dims_[1] || iz >= dims_[2]) return {};
        const std::size_t cell = (iz * dims_[1] + iy) * dims_[0] + ix;
        return {triangles_.data() + cell_start_[cell], triangles_.data() + cell_start_[cell + 1]};
    }

    double cell_size() const { return h_; }
    std::size_t cell_count() const { return dims_[0] * dims_[1] * dims_[2]; }
    std::size_t entry_count() const { return triangles_.size(); }

  private:
    Vec3 lo_ = Vec3::Zero();
    double h_ = 0.0;
    double inv_h_ = 0.0;
    std::array<std::size_t, 3> dims_{0, 0, 0};
    std::vector<std::uint32_t> cell_start_;
    std::vector<std::int32_t> triangles_;
};

}  // namespace fiberdem
