#include "geometry/overlap.hpp"

#include <catch2/catch.hpp>
#include <random>

using namespace fiberdem;
using namespace fiberdem::geometry;

namespace {

/// Spheres with their fiber bookkeeping.
struct Spheres {
    std::vector<Vec3> centres;
    std::vector<double> radii;
    std::vector<std::int32_t> fiber_id, index_in_fiber;

    void add(const Vec3& x, double r, std::int32_t fiber, std::int32_t index) {
        centres.push_back(x);
        radii.push_back(r);
        fiber_id.push_back(fiber);
        index_in_fiber.push_back(index);
    }

    std::optional<Overlap> first_overlap(
        double tolerance_fraction,
        const std::vector<std::pair<std::size_t, std::size_t>>& excluded = {}) const {
        return find_first_overlap(centres, radii, fiber_id, index_in_fiber, tolerance_fraction,
                                  excluded);
    }

    /// The plain O(N^2) reference: every pair in order.
    std::optional<Overlap> first_overlap_by_all_pairs(double tolerance_fraction) const {
        for (std::size_t a = 0; a < centres.size(); ++a) {
            for (std::size_t b = a + 1; b < centres.size(); ++b) {
                const double contact = radii[a] + radii[b];
                const double distance = (centres[b] - centres[a]).norm();
                const bool bonded = fiber_id[a] == fiber_id[b] &&
                                    std::abs(index_in_fiber[a] - index_in_fiber[b]) == 1;
                if (!bonded && distance < contact * (1.0 - tolerance_fraction)) {
                    return Overlap{a, b, distance, contact};
                }
            }
        }
        return std::nullopt;
    }
};

/// n straight fibers along x, each of `length` spheres of radius r spaced 1.6 r (bonded
/// neighbours overlap, next-but-one ones do not), on a square lattice of pitch `pitch` [m].
Spheres fiber_lattice(int n_side, int length, double r, double pitch) {
    Spheres s;
    std::int32_t fiber = 0;
    for (int i = 0; i < n_side; ++i) {
        for (int j = 0; j < n_side; ++j, ++fiber) {
            for (int k = 0; k < length; ++k)
                s.add(Vec3(1.6 * r * k, i * pitch, j * pitch), r, fiber, k);
        }
    }
    return s;
}

}  // namespace

TEST_CASE("find_first_overlap: bonded neighbours are not overlaps, other close pairs are") {
    const double r = 1e-3;
    Spheres s = fiber_lattice(3, 10, r, 2.5 * r);
    CHECK_FALSE(s.first_overlap(0.0));

    // A sphere of a new fiber halfway between fibers 0 and 1 overlaps spheres 2 and 3 of each.
    s.add(Vec3(1.6 * r * 2.5, 0.0, 1.25 * r), r, 99, 0);
    const auto overlap = s.first_overlap(0.0);
    REQUIRE(overlap);
    CHECK(overlap->a == 2);
    CHECK(overlap->b == s.centres.size() - 1);
    CHECK(overlap->distance == Approx(std::hypot(0.8 * r, 1.25 * r)).epsilon(1e-14));
    CHECK(overlap->contact_distance == 2 * r);
}

TEST_CASE("find_first_overlap: the tolerance fraction shrinks the contact distance") {
    Spheres s;
    s.add(Vec3(0, 0, 0), 1.0, 0, 0);
    s.add(Vec3(0, 0, 2.5), 1.5, 1, 0);
    s.add(Vec3(0, 0, 2.5 + 2.5 * 0.995), 1.0, 2, 0);  // 0.5 % closer than touching
    // 1 and 2 overlap by 0.5 %; 0 and 1 touch exactly, which is not an overlap.
    CHECK_FALSE(s.first_overlap(0.01));
    const auto overlap = s.first_overlap(0.001);
    REQUIRE(overlap);
    CHECK(overlap->a == 1);
    CHECK(overlap->b == 2);
    CHECK(overlap->distance == Approx(2.5 * 0.995).epsilon(1e-15));
    CHECK(overlap->contact_distance == 2.5);
}

TEST_CASE("find_first_overlap: excluded pairs, such as a ring's closing bond, are skipped") {
    // A ring of 8 spheres on a circle of radius 1 with radius 0.4: neighbours overlap.
    Spheres s;
    for (int k = 0; k < 8; ++k) {
        s.add(Vec3(std::cos(pi / 4 * k), std::sin(pi / 4 * k), 0), 0.4, 5, k);
    }
    const auto closing = s.first_overlap(0.0);
    REQUIRE(closing);
    CHECK(closing->a == 0);
    CHECK(closing->b == 7);
    CHECK_FALSE(s.first_overlap(0.0, {{7, 0}}));
}

TEST_CASE("find_first_overlap: the hash grid finds the same first pair as all pairs") {
    std::mt19937_64 random(12345);
    std::uniform_real_distribution<double> position(0.0, 1.0), radius(0.005, 0.02);
    for (int trial = 0; trial < 20; ++trial) {
        Spheres s;
        // From about one overlapping pair to a dozen; fibers of 4 whose neighbours are skipped.
        const int n = 300 + 40 * trial;
        for (int i = 0; i < n; ++i) {
            const Vec3 x(3.0 * position(random), 3.0 * position(random),
                         0.3 * position(random) - 5.0);
            s.add(x, radius(random), i / 4, i % 4);
        }
        INFO("trial " << trial);
        const auto expected = s.first_overlap_by_all_pairs(0.01);
        const auto found = s.first_overlap(0.01);
        REQUIRE(bool(found) == bool(expected));
        if (found) {
            CHECK(found->a == expected->a);
            CHECK(found->b == expected->b);
            CHECK(found->distance == expected->distance);
        }
    }
}

TEST_CASE("find_first_overlap: 62500 spheres in touching fibers have no overlap") {
    // 625 fibers of 100 spheres, side by side at exactly one diameter: touching, not overlapping.
    const double r = 5e-4;
    const Spheres s = fiber_lattice(25, 100, r, 2 * r);
    REQUIRE(s.centres.size() == 62500);
    CHECK_FALSE(s.first_overlap(1e-9));
}
