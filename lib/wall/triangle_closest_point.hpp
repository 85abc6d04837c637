#pragma once
// Closest point of a triangle to a point, with the feature (face, edge or vertex) it lies on:
// Ericson, Real-Time Collision Detection (2005), §5.1.5, ClosestPtPointTriangle. The region tests
// run in a fixed order (vertex a, vertex b, edge ab, vertex c, edge ac, edge bc, face), so a
// point on a boundary between regions goes to the first of them, the same way for every
// triangle that shares the feature.

#include <cstdint>

#include "lib/math.hpp"

namespace fiberdem {

/// Where on a triangle (a, b, c) the closest point lies. Edges are numbered by their first
/// local vertex: edge 0 = ab, edge 1 = bc, edge 2 = ca.
enum class TriangleRegion : std::uint8_t {
    face,
    vertex_a,
    vertex_b,
    vertex_c,
    edge_ab,
    edge_bc,
    edge_ca
};

struct TriangleClosest {
    Vec3 q;                 ///< closest point [m]
    TriangleRegion region;  ///< the feature q lies on
};

/// About 40 flops on the common paths; no division except on edges and the face.
inline TriangleClosest closest_point_on_triangle(const Vec3& p, const Vec3& a, const Vec3& b,
                                                 const Vec3& c) {
    const Vec3 ab = b - a, ac = c - a, ap = p - a;
    const double d1 = ab.dot(ap), d2 = ac.dot(ap);
    if (d1 <= 0.0 && d2 <= 0.0) return {a, TriangleRegion::vertex_a};
    const Vec3 bp = p - b;
    const double d3 = ab.dot(bp), d4 = ac.dot(bp);
    if (d3 >= 0.0 && d4 <= d3) return {b, TriangleRegion::vertex_b};
    const double vc = d1 * d4 - d3 * d2;
    if (vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0)
        return {a + (d1 / (d1 - d3)) * ab, TriangleRegion::edge_ab};
    const Vec3 cp = p - c;
    const double d5 = ab.dot(cp), d6 = ac.dot(cp);
    if (d6 >= 0.0 && d5 <= d6) return {c, TriangleRegion::vertex_c};
    const double vb = d5 * d2 - d1 * d6;
    if (vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0)
        return {a + (d2 / (d2 - d6)) * ac, TriangleRegion::edge_ca};
    const double va = d3 * d6 - d5 * d4;
    if (va <= 0.0 && (d4 - d3) >= 0.0 && (d5 - d6) >= 0.0)
        return {b + ((d4 - d3) / ((d4 - d3) + (d5 - d6))) * (c - b), TriangleRegion::edge_bc};
    const double denom = 1.0 / (va + vb + vc);
    return {a + ab * (vb * denom) + ac * (vc * denom), TriangleRegion::face};
}

}  // namespace fiberdem
