#pragma once
// Joining curve pieces (CAD curves, mesh line elements) end to end into fibers: the graph of
// pieces between end points, split into open paths and closed loops.

#include <optional>
#include <vector>

#include "lib/math.hpp"

namespace fiberdem::geometry {

/// A piece between two end points, given as vertex ids in [0, n_vertices).
struct ChainEdge {
    int a = 0;  ///< start vertex
    int b = 0;  ///< end vertex (a == b: a closed piece, a loop on its own)
};

/// One fiber: its pieces in order, each walked forwards (a -> b) or reversed (b -> a).
struct Chain {
    std::vector<std::size_t> edges;
    std::vector<bool> reversed;
    bool closed = false;
};

/// A vertex where three or more pieces meet, and the pieces (edge indices) that meet there.
struct Branching {
    int vertex = 0;
    std::vector<std::size_t> edges;
};

struct ChainResult {
    std::vector<Chain> chains;
    std::optional<Branching> branching;  ///< set (and chains empty) when a vertex branches
};

/// Splits the edges into paths and loops. Deterministic order: chains come in the order of
/// their smallest edge index; an open path runs so that its smallest edge is walked forwards,
/// a loop starts at the start of its smallest edge and walks it forwards. A vertex of degree
/// >= 3 (a loop edge counts twice) is a branching and is reported instead (the smallest such
/// vertex).
ChainResult chain_edges(const std::vector<ChainEdge>& edges, int n_vertices);

/// Vertex ids for points: points closer than `tolerance` [m] (transitively) share an id; ids
/// are dense and numbered in order of first appearance. O(n) expected (hash grid).
std::vector<int> merge_points(const std::vector<Vec3>& points, double tolerance, int& n_ids);

}  // namespace fiberdem::geometry
