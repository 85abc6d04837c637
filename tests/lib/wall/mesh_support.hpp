#pragma once
// Triangle meshes for the mesh-wall tests: a flat grid with vertices shared by 3, 4 or 6
// triangles, and an axis-aligned box (an obstacle or a container).

#include <algorithm>
#include <array>
#include <vector>

#include "lib/math.hpp"
#include "lib/wall/triangle_mesh.hpp"

namespace fiberdem::test {

// A flat n x n grid of squares of side h in the plane through `origin` spanned by u, v, each
// square split into two triangles along alternating diagonals (so that vertices are shared by
// 3, 4 or 6 triangles). Winding gives the normal u x v.
inline TriangleMesh grid_mesh(int n, double h, const Vec3& origin, const Vec3& u, const Vec3& v) {
    TriangleMesh m;
    for (int j = 0; j <= n; ++j)
        for (int i = 0; i <= n; ++i) m.vertices.push_back(origin + h * (i * u + j * v));
    auto id = [n](int i, int j) { return j * (n + 1) + i; };
    for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i) {
            const int a = id(i, j), b = id(i + 1, j), c = id(i + 1, j + 1), d = id(i, j + 1);
            if ((i + j) % 2 == 0) {
                m.triangles.push_back({a, b, c});
                m.triangles.push_back({a, c, d});
            } else {
                m.triangles.push_back({a, b, d});
                m.triangles.push_back({b, c, d});
            }
        }
    return m;
}

// The axis-aligned box [lo, hi], each face a 2 x 2 grid (8 triangles per face); normals outwards
// (outward = true: an obstacle) or inwards (a container).
inline TriangleMesh box_mesh(const Vec3& lo, const Vec3& hi, bool outward) {
    TriangleMesh m;
    const Vec3 s = hi - lo;
    // Each face: origin corner and two edge vectors whose cross product points outwards.
    const std::vector<std::array<Vec3, 3>> faces = {
        {lo, Vec3(0, s.y(), 0), Vec3(s.x(), 0, 0)},                            // z = lo, -z
        {Vec3(lo.x(), lo.y(), hi.z()), Vec3(s.x(), 0, 0), Vec3(0, s.y(), 0)},  // z = hi, +z
        {lo, Vec3(s.x(), 0, 0), Vec3(0, 0, s.z())},                            // y = lo, -y
        {Vec3(lo.x(), hi.y(), lo.z()), Vec3(0, 0, s.z()), Vec3(s.x(), 0, 0)},  // y = hi, +y
        {lo, Vec3(0, 0, s.z()), Vec3(0, s.y(), 0)},                            // x = lo, -x
        {Vec3(hi.x(), lo.y(), lo.z()), Vec3(0, s.y(), 0), Vec3(0, 0, s.z())},  // x = hi, +x
    };
    for (const auto& f : faces) {
        // 3 x 3 vertices per face; shared vertices are merged below.
        const int base = static_cast<int>(m.vertices.size());
        for (int j = 0; j <= 2; ++j)
            for (int i = 0; i <= 2; ++i)
                m.vertices.push_back(f[0] + 0.5 * i * f[1] + 0.5 * j * f[2]);
        for (int j = 0; j < 2; ++j)
            for (int i = 0; i < 2; ++i) {
                const int a = base + j * 3 + i, b = a + 1, c = a + 4, d = a + 3;
                m.triangles.push_back({a, b, c});
                m.triangles.push_back({a, c, d});
            }
    }
    // Merge coincident vertices so that edges and corners are shared between faces.
    std::vector<int> remap(m.vertices.size());
    std::vector<Vec3> unique;
    for (std::size_t k = 0; k < m.vertices.size(); ++k) {
        int found = -1;
        for (std::size_t u = 0; u < unique.size() && found < 0; ++u)
            if ((unique[u] - m.vertices[k]).norm() < 1e-12) found = static_cast<int>(u);
        if (found < 0) {
            found = static_cast<int>(unique.size());
            unique.push_back(m.vertices[k]);
        }
        remap[k] = found;
    }
    m.vertices = unique;
    for (auto& t : m.triangles) {
        for (int& v : t) v = remap[static_cast<std::size_t>(v)];
        if (!outward) std::swap(t[1], t[2]);
    }
    return m;
}

}  // namespace fiberdem::test
