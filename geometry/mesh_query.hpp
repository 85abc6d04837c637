#pragma once
// Geometric queries on a triangle mesh for insertion (not for contact, which lives in lib/):
// distance of a point to the surface, and whether a point is inside a closed surface.

#include <cstdint>
#include <unordered_map>
#include <vector>

#include "lib/wall/triangle_closest_point.hpp"
#include "lib/wall/triangle_mesh.hpp"

namespace fiberdem::geometry {

/// Generalised winding number of the closed mesh around p: the solid angle of every triangle
/// seen from p (van Oosterom and Strackee 1983) over 4 pi. For a closed mesh it is +-1 inside
/// (the sign is the orientation: -1 for inward normals) and 0 outside. Cost O(triangles).
double winding_number(const TriangleMesh& mesh, const Vec3& p);

/// A triangle mesh with a uniform grid of its triangles' bounding boxes, for distance queries.
class MeshQuery {
  public:
    /// The mesh is copied. Cells are about the mean triangle size.
    explicit MeshQuery(TriangleMesh mesh);

    /// True when some point of the surface is closer than r [m] to p [m]. Cost: the triangles
    /// in the grid cells that the box p +- r touches.
    bool closer_than(const Vec3& p, double r) const;
    /// Inside the closed surface (|winding number| > 1/2). Cost O(triangles).
    bool inside(const Vec3& p) const;

    const TriangleMesh& mesh() const { return mesh_; }
    Vec3 lo() const { return lo_; }  ///< bounding box of the vertices [m]
    Vec3 hi() const { return hi_; }

  private:
    struct Cell {
        std::int64_t i, j, k;
        bool operator==(const Cell&) const = default;
    };
    struct CellHash {
        std::size_t operator()(const Cell& c) const {
            return std::size_t(std::uint64_t(c.i) * 73856093u ^ std::uint64_t(c.j) * 19349663u ^
                               std::uint64_t(c.k) * 83492791u);
        }
    };
    Cell cell_of(const Vec3& x) const;

    TriangleMesh mesh_;
    Vec3 lo_, hi_;
    double h_ = 1.0;  ///< cell size [m]
    std::unordered_map<Cell, std::vector<std::size_t>, CellHash> cells_;
};

}  // namespace fiberdem::geometry
