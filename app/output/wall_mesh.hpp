#pragma once
// A triangle surface of the walls, as written to walls.vtu (DESIGN.md §6).

#include <array>
#include <vector>

#include "lib/math.hpp"

namespace fiberdem::app {

/// Triangulated walls: shared vertices [m], triangles as three indices into `vertices`
/// (counter-clockwise seen from the side the outward normal points to), and for each triangle the
/// index of the wall it belongs to.
struct WallMesh {
    std::vector<Vec3> vertices;                 ///< [m]
    std::vector<std::array<int, 3>> triangles;  ///< indices into vertices
    std::vector<int> wall_id;                   ///< one per triangle
};

}  // namespace fiberdem::app
