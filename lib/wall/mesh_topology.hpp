#pragma once
// Connectivity of a triangle mesh wall: its edges, and which triangles share each edge and each
// vertex. The mesh-wall contact uses it to count a contact on a shared edge or vertex once.

#include <array>
#include <cstdint>
#include <vector>

#include "lib/wall/triangle_mesh.hpp"

namespace fiberdem {

/// Features of a mesh are numbered together: face t is t, edge e is T + e, vertex v is T + E + v
/// (T triangles, E edges).
struct MeshTopology {
    std::size_t triangle_count = 0;
    std::vector<std::array<std::int32_t, 2>> edges;           ///< vertex pairs, lower index first
    std::vector<std::array<std::int32_t, 3>> triangle_edges;  ///< edges ab, bc, ca of each triangle
    std::vector<std::int32_t> edge_triangle_start;            ///< CSR, size edges + 1
    std::vector<std::int32_t> edge_triangles;                 ///< triangles of each edge, ascending
    std::vector<std::int32_t> vertex_triangle_start;          ///< CSR, size vertices + 1
    std::vector<std::int32_t> vertex_triangles;  ///< triangles of each vertex, ascending

    std::int32_t face_feature(std::int32_t t) const { return t; }
    std::int32_t edge_feature(std::int32_t e) const {
        return static_cast<std::int32_t>(triangle_count) + e;
    }
    std::int32_t vertex_feature(std::int32_t v) const {
        return static_cast<std::int32_t>(triangle_count + edges.size()) + v;
    }
    /// The triangle that reports a contact on edge e or vertex v: the lowest-numbered one.
    std::int32_t edge_owner(std::int32_t e) const { return edge_triangles[edge_triangle_start[e]]; }
    std::int32_t vertex_owner(std::int32_t v) const {
        return vertex_triangles[vertex_triangle_start[v]];
    }
};

/// Builds the connectivity in O(T log T). Edges shared by more than two triangles (non-manifold)
/// are allowed.
MeshTopology build_topology(const TriangleMesh& mesh);

}  // namespace fiberdem
