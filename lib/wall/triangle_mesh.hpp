#pragma once
// A wall given as a triangle mesh: the interface between the mesh readers (geometry/, issue 3)
// and the mesh-wall contact (lib/, issue 4). Eigen only, no I/O.
//
// Convention (normals from winding): for a triangle (v0, v1, v2) the normal
//     n = (v1 - v0) x (v2 - v0) / |(v1 - v0) x (v2 - v0)|
// points INTO the domain, i.e. towards the side where the spheres are. The readers
// (geometry/mesh_file.hpp) orient every triangle consistently with its neighbours and, for a
// closed mesh, make the normals point inwards (the spheres are inside); `flip_normals` in the
// scene reverses all of them (spheres outside a closed body).

#include <array>
#include <vector>

#include "lib/math.hpp"

namespace fiberdem {

struct TriangleMesh {
    std::vector<Vec3> vertices;                 ///< vertex positions [m]
    std::vector<std::array<int, 3>> triangles;  ///< vertex indices, winding gives the normal
};

/// Unit normal of triangle t by the winding convention above (into the domain).
inline Vec3 triangle_normal(const TriangleMesh& m, std::size_t t) {
    const auto& tri = m.triangles[t];
    const Vec3& a = m.vertices[static_cast<std::size_t>(tri[0])];
    const Vec3& b = m.vertices[static_cast<std::size_t>(tri[1])];
    const Vec3& c = m.vertices[static_cast<std::size_t>(tri[2])];
    return (b - a).cross(c - a).normalized();
}

}  // namespace fiberdem
