#pragma once
// Which bonds each range of spheres evaluates (lib/parallel.hpp). Range t evaluates every bond
// that touches one of its own spheres and adds only its own spheres' parts: a bond whose two
// spheres lie in two ranges is evaluated by both, and each adds its half. No range writes
// another's sphere, so the bonds need no second pass, lock or buffer, and every sphere receives
// its bonds' forces bond by bond in bond order on any split: the sums are bitwise independent of
// the thread count (docs/performance.md).

#include <cstdint>
#include <utility>
#include <vector>

#include "lib/state/bonds.hpp"

namespace fiberdem {

struct BondSchedule {
    /// Bonds are evaluated in groups of this many consecutive bonds (group g: bonds 8g ... 8g+7),
    /// one evaluation in eight lanes or two in four (lib/bond/bond_term.cpp): a group is
    /// evaluated the same way whichever range does it, so a bond shared by two ranges gives
    /// both the same bits.
    static constexpr std::size_t group = 8;

    std::size_t spheres = 0;          ///< the sphere count the ranges were made for
    std::size_t ranges = 0;           ///< the number of ranges
    std::uint64_t split_version = 0;  ///< and the split (lib/parallel.hpp) they were made for
    /// Per range: ascending, disjoint runs [first, last) of the groups that hold a bond with a
    /// sphere in the range. Fibers stored in sphere order give one run per range.
    std::vector<std::vector<std::pair<std::uint32_t, std::uint32_t>>> runs;

    /// For the split of `spheres` spheres into `ranges` ranges as it stands. O(bonds + ranges).
    static BondSchedule of(const Bonds& bonds, std::size_t spheres, std::size_t ranges);
    /// Whether it was made for this split.
    bool fits(std::size_t n, std::size_t count) const;
};

}  // namespace fiberdem
