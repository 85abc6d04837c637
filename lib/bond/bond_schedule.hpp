#pragma once
// Which bonds each thread of a team evaluates. Thread t evaluates every bond that touches one
// of its own spheres (team_range) and adds only its own spheres' parts: a bond whose two spheres
// lie in two threads' ranges is evaluated by both, and each adds its half. No thread writes
// another's sphere, so the bonds need no barrier, lock or buffer, and every sphere receives its
// bonds' forces bond by bond in bond order on any number of threads: the sums are bitwise
// independent of the thread count (docs/performance.md).

#include <cstdint>
#include <utility>
#include <vector>

#include "lib/state/bonds.hpp"

namespace fiberdem {

struct BondSchedule {
    /// Bonds are evaluated in groups of this many consecutive bonds (group g: bonds 8g ... 8g+7),
    /// one evaluation in eight lanes or two in four (lib/bond/bond_term.cpp): a group is
    /// evaluated the same way whichever thread does it, so a bond shared by two threads gives
    /// both the same bits.
    static constexpr std::size_t group = 8;

    std::size_t spheres = 0;        ///< the sphere count the ranges were made for
    std::size_t team = 0;           ///< the team size they were made for
    std::uint64_t cut_version = 0;  ///< and the team's cut (team_cut)
    /// Per thread: ascending, disjoint runs [first, last) of the groups that hold a bond with a
    /// sphere in the thread's range. Fibers stored in sphere order give one run per thread.
    std::vector<std::vector<std::pair<std::uint32_t, std::uint32_t>>> runs;

    /// O(bonds + team).
    static BondSchedule of(const Bonds& bonds, std::size_t spheres, std::size_t team);
    /// Per block of parallel_block spheres: 1 when a thread's runs hold a bond with a sphere of
    /// the block that is not in the thread's range (the thread reads that sphere). O(bonds).
    std::vector<std::uint8_t> read_by_others(const Bonds& bonds) const;
};

}  // namespace fiberdem
