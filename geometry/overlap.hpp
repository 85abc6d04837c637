#pragma once
// Check that inserted spheres do not overlap (DESIGN.md §8: "overlapping inserted spheres").

#include <cstdint>
#include <optional>
#include <utility>
#include <vector>

#include "lib/math.hpp"

namespace fiberdem::geometry {

/// Two spheres a < b closer than allowed.
struct Overlap {
    std::size_t a, b;         ///< sphere indices, a < b
    double distance;          ///< centre distance |x_b - x_a| [m]
    double contact_distance;  ///< r_a + r_b, the distance at which they touch [m]
};

/// The first pair (smallest a, then smallest b) of spheres whose centre distance [m] is below
/// (r_a + r_b)(1 - tolerance_fraction). Bonded neighbours are skipped: two spheres of the same
/// fiber_id whose index_in_fiber differs by one, and every pair in `excluded` (in either order;
/// the caller lists the closing bond of each ring, last sphere to first, here).
///
/// centres [m], radii [m] > 0, fiber_id and index_in_fiber all have one entry per sphere.
/// A uniform hash grid with cells one largest diameter wide makes it O(N) expected.
std::optional<Overlap> find_first_overlap(
    const std::vector<Vec3>& centres, const std::vector<double>& radii,
    const std::vector<std::int32_t>& fiber_id, const std::vector<std::int32_t>& index_in_fiber,
    double tolerance_fraction,
    const std::vector<std::pair<std::size_t, std::size_t>>& excluded = {});

}  // namespace fiberdem::geometry
