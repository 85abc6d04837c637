#include "lib/wall/mesh_topology.hpp"

#include <algorithm>
#include <tuple>

namespace fiberdem {

MeshTopology build_topology(const TriangleMesh& mesh) {
    MeshTopology topo;
    const std::size_t T = mesh.triangles.size();
    topo.triangle_count = T;
    topo.triangle_edges.resize(T);

    // Every (triangle, local edge) as (lo, hi, triangle, local), sorted: equal edges are adjacent.
    std::vector<std::tuple<std::int32_t, std::int32_t, std::int32_t, int>> half;
    half.reserve(3 * T);
    for (std::size_t t = 0; t < T; ++t) {
        const auto& tri = mesh.triangles[t];
        for (int k = 0; k < 3; ++k) {
            const std::int32_t u = tri[k], w = tri[(k + 1) % 3];
            half.emplace_back(std::min(u, w), std::max(u, w), static_cast<std::int32_t>(t), k);
        }
    }
    std::sort(half.begin(), half.end());
    for (std::size_t k = 0; k < half.size(); ++k) {
        const auto& [lo, hi, t, local] = half[k];
        if (k == 0 || lo != std::get<0>(half[k - 1]) || hi != std::get<1>(half[k - 1])) {
            topo.edges.push_back({lo, hi});
            topo.edge_triangle_start.push_back(static_cast<std::int32_t>(k));
        }
        topo.edge_triangles.push_back(t);  // ascending within an edge: the tuples are sorted
        topo.triangle_edges[t][local] = static_cast<std::int32_t>(topo.edges.size() - 1);
    }
    topo.edge_triangle_start.push_back(static_cast<std::int32_t>(half.size()));

    // Triangles of each vertex (counting sort; ascending because t runs upwards).
    const std::size_t V = mesh.vertices.size();
    topo.vertex_triangle_start.assign(V + 1, 0);
    for (const auto& tri : mesh.triangles)
        for (int k = 0; k < 3; ++k) ++topo.vertex_triangle_start[tri[k] + 1];
    for (std::size_t v = 0; v < V; ++v)
        topo.vertex_triangle_start[v + 1] += topo.vertex_triangle_start[v];
    topo.vertex_triangles.resize(3 * T);
    std::vector<std::int32_t> fill(topo.vertex_triangle_start.begin(),
                                   topo.vertex_triangle_start.end() - 1);
    for (std::size_t t = 0; t < T; ++t)
        for (int k = 0; k < 3; ++k)
            topo.vertex_triangles[fill[mesh.triangles[t][k]]++] = static_cast<std::int32_t>(t);
    return topo;
}

}  // namespace fiberdem
