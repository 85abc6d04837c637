#include "geometry/curve_chain.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <unordered_map>

namespace fiberdem::geometry {

ChainResult chain_edges(const std::vector<ChainEdge>& edges, int n_vertices) {
    // Incidence lists: every edge end at its vertex (a loop edge appears twice at one vertex).
    std::vector<std::vector<std::size_t>> incident(std::size_t(std::max(n_vertices, 0)));
    for (std::size_t e = 0; e < edges.size(); ++e) {
        assert(edges[e].a >= 0 && edges[e].a < n_vertices);
        assert(edges[e].b >= 0 && edges[e].b < n_vertices);
        incident[std::size_t(edges[e].a)].push_back(e);
        incident[std::size_t(edges[e].b)].push_back(e);
    }
    ChainResult result;
    for (std::size_t v = 0; v < incident.size(); ++v) {
        if (incident[v].size() >= 3) {
            auto list = incident[v];
            std::sort(list.begin(), list.end());
            list.erase(std::unique(list.begin(), list.end()), list.end());
            result.branching = Branching{int(v), list};
            return result;
        }
    }

    // The other edge at vertex v, or none (an end of a path).
    const auto other_edge = [&](int v, std::size_t e) -> std::optional<std::size_t> {
        const auto& list = incident[std::size_t(v)];
        for (std::size_t k = 0; k < list.size(); ++k) {
            if (list[k] != e) return list[k];
        }
        // A loop edge at v shows up twice: itself.
        if (list.size() == 2) return e;
        return std::nullopt;
    };
    const auto far_end = [&](std::size_t e, int v) {
        return edges[e].a == v ? edges[e].b : edges[e].a;
    };

    std::vector<bool> used(edges.size(), false);
    for (std::size_t first = 0; first < edges.size(); ++first) {
        if (used[first]) continue;
        // Walk backwards from the start of `first` to find a path end, or come back (a loop).
        std::size_t e = first;
        int v = edges[first].a;
        bool closed = false;
        while (true) {
            const auto prev = other_edge(v, e);
            if (!prev) break;
            if (*prev == first) {
                closed = true;
                break;
            }
            v = far_end(*prev, v);
            e = *prev;
        }
        Chain chain;
        chain.closed = closed;
        // Walk forwards from (e, v): for a loop from the start of `first`.
        if (closed) e = first, v = edges[first].a;
        while (true) {
            used[e] = true;
            chain.edges.push_back(e);
            chain.reversed.push_back(edges[e].a != v);
            v = far_end(e, v);
            const auto next = other_edge(v, e);
            if (!next || used[*next]) break;
            e = *next;
        }
        // An open path walks its smallest edge (`first`) forwards.
        if (!closed) {
            const auto it = std::find(chain.edges.begin(), chain.edges.end(), first);
            if (chain.reversed[std::size_t(it - chain.edges.begin())]) {
                std::reverse(chain.edges.begin(), chain.edges.end());
                std::reverse(chain.reversed.begin(), chain.reversed.end());
                chain.reversed.flip();
            }
        }
        result.chains.push_back(std::move(chain));
    }
    return result;
}

std::vector<int> merge_points(const std::vector<Vec3>& points, double tolerance, int& n_ids) {
    const std::size_t n = points.size();
    // Union-find over pairs closer than the tolerance, found with a hash grid of that cell size.
    std::vector<std::size_t> parent(n);
    std::iota(parent.begin(), parent.end(), 0);
    const auto find = [&](std::size_t i) {
        while (parent[i] != i) i = parent[i] = parent[parent[i]];
        return i;
    };
    const double h = tolerance > 0.0 ? tolerance : 1.0;
    struct Key {
        std::int64_t i, j, k;
        bool operator==(const Key&) const = default;
    };
    struct Hash {
        std::size_t operator()(const Key& c) const {
            return std::size_t(std::uint64_t(c.i) * 73856093u ^ std::uint64_t(c.j) * 19349663u ^
                               std::uint64_t(c.k) * 83492791u);
        }
    };
    const auto cell = [h](const Vec3& x) {
        return Key{std::int64_t(std::floor(x.x() / h)), std::int64_t(std::floor(x.y() / h)),
                   std::int64_t(std::floor(x.z() / h))};
    };
    std::unordered_map<Key, std::vector<std::size_t>, Hash> grid;
    for (std::size_t i = 0; i < n; ++i) {
        const Key c = cell(points[i]);
        for (std::int64_t di = -1; di <= 1; ++di) {
            for (std::int64_t dj = -1; dj <= 1; ++dj) {
                for (std::int64_t dk = -1; dk <= 1; ++dk) {
                    const auto it = grid.find(Key{c.i + di, c.j + dj, c.k + dk});
                    if (it == grid.end()) continue;
                    for (const std::size_t q : it->second) {
                        if ((points[q] - points[i]).norm() <= tolerance) {
                            const std::size_t ra = find(i), rb = find(q);
                            if (ra != rb) parent[std::max(ra, rb)] = std::min(ra, rb);
                        }
                    }
                }
            }
        }
        grid[c].push_back(i);
    }
    std::vector<int> id(n, -1), id_of_root(n, -1);
    n_ids = 0;
    for (std::size_t i = 0; i < n; ++i) {
        const std::size_t r = find(i);
        if (id_of_root[r] < 0) id_of_root[r] = n_ids++;
        id[i] = id_of_root[r];
    }
    return id;
}

}  // namespace fiberdem::geometry
