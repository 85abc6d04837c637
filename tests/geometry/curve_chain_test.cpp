#include "geometry/curve_chain.hpp"

#include <catch2/catch.hpp>

using namespace fiberdem;
using namespace fiberdem::geometry;

TEST_CASE("chain_edges: shuffled and reversed pieces of a path come out in curve order") {
    // Path 0-1-2-3-4 given as edges (2,3), (1,0), (3,4), (2,1).
    const std::vector<ChainEdge> edges{{2, 3}, {1, 0}, {3, 4}, {2, 1}};
    const ChainResult r = chain_edges(edges, 5);
    REQUIRE_FALSE(r.branching);
    REQUIRE(r.chains.size() == 1);
    const Chain& c = r.chains[0];
    CHECK_FALSE(c.closed);
    // The smallest edge (0: 2 -> 3) is walked forwards: 0-1-2-3-4 read as 1, 3, 0, 2.
    CHECK(c.edges == std::vector<std::size_t>{1, 3, 0, 2});
    CHECK(c.reversed == std::vector<bool>{true, true, false, false});
}

TEST_CASE("chain_edges: loops, a loop piece on its own, and separate paths") {
    // A triangle 0-1-2, a closed piece at vertex 3, and a path 4-5.
    const std::vector<ChainEdge> edges{{0, 1}, {3, 3}, {2, 1}, {4, 5}, {2, 0}};
    const ChainResult r = chain_edges(edges, 6);
    REQUIRE(r.chains.size() == 3);
    CHECK(r.chains[0].closed);
    CHECK(r.chains[0].edges == std::vector<std::size_t>{0, 2, 4});
    CHECK(r.chains[0].reversed == std::vector<bool>{false, true, false});
    CHECK(r.chains[1].closed);
    CHECK(r.chains[1].edges == std::vector<std::size_t>{1});
    CHECK_FALSE(r.chains[2].closed);
    CHECK(r.chains[2].edges == std::vector<std::size_t>{3});
}

TEST_CASE("chain_edges: three pieces at a vertex are a branching at that vertex") {
    const std::vector<ChainEdge> edges{{0, 1}, {1, 2}, {3, 1}, {2, 4}};
    const ChainResult r = chain_edges(edges, 5);
    REQUIRE(r.branching);
    CHECK(r.branching->vertex == 1);
    CHECK(r.branching->edges == std::vector<std::size_t>{0, 1, 2});
    CHECK(r.chains.empty());
}

TEST_CASE("merge_points: points within the tolerance share an id, in order of appearance") {
    const std::vector<Vec3> p{{0, 0, 0}, {1, 0, 0}, {1e-10, 0, 0}, {1, 5e-11, 0}, {2, 0, 0}};
    int n = 0;
    const std::vector<int> id = merge_points(p, 1e-9, n);
    CHECK(n == 3);
    CHECK(id == std::vector<int>{0, 1, 0, 1, 2});
}
