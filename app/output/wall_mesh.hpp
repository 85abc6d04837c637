#pragma once
// A triangle surface of the walls, as written to walls.vtu (DESIGN.md §6).

#include <array>
#include <vector>

#include "lib/math.hpp"
#include "lib/wall/wall_motion.hpp"

namespace fiberdem::app {

/// Triangulated walls: shared vertices [m], triangles as three indices into `vertices`
/// (counter-clockwise seen from the side the outward normal points to), and for each triangle the
/// index of the wall it belongs to.
struct WallMesh {
    std::vector<Vec3> vertices;                 ///< [m], at t = 0
    std::vector<std::array<int, 3>> triangles;  ///< indices into vertices
    std::vector<int> wall_id;                   ///< one per triangle
    std::vector<int> vertex_wall;               ///< the wall of each vertex (empty: all fixed)
    std::vector<WallMotion> motion;             ///< one per wall id (empty: all fixed)

    /// True when some wall moves: the walls are then written at every output step.
    bool moving() const {
        for (const WallMotion& m : motion)
            if (m.moving()) return true;
        return false;
    }

    /// The walls at time t [s]: every vertex carried by its wall's prescribed motion.
    WallMesh at(double t) const {
        WallMesh now = *this;
        for (std::size_t k = 0; k < vertices.size() && k < vertex_wall.size(); ++k) {
            const WallMotion& m = motion[static_cast<std::size_t>(vertex_wall[k])];
            if (m.moving()) now.vertices[k] = wall_pose(m, t).to_world(vertices[k]);
        }
        return now;
    }
};

}  // namespace fiberdem::app
