#pragma once
// Pairs of spheres that never collide: the two spheres of every intact bond (the bond model
// acts between them instead, DESIGN.md §4). A broken bond's pair is an ordinary contact pair.

#include <cstdint>
#include <vector>

#include "lib/state/bonds.hpp"

namespace fiberdem {

/// Partners of each sphere in CSR form: partner[start[i] .. start[i+1]).
struct PairExclusions {
    std::vector<std::int32_t> start;
    std::vector<std::int32_t> partner;

    /// Whether (i, j) is excluded; cost: the few partners of i (two in a chain).
    bool contains(std::int32_t i, std::int32_t j) const {
        if (start.empty()) return false;
        for (std::int32_t k = start[i]; k < start[i + 1]; ++k)
            if (partner[k] == j) return true;
        return false;
    }
};

/// The intact bonds of `bonds` as exclusions for n spheres (nullptr: none). O(n + bonds).
inline PairExclusions bonded_exclusions(const Bonds* bonds, std::size_t n) {
    PairExclusions ex;
    if (bonds == nullptr || bonds->size() == 0) return ex;
    ex.start.assign(n + 1, 0);
    for (std::size_t b = 0; b < bonds->size(); ++b) {
        if (!bonds->intact[b]) continue;
        ++ex.start[bonds->i[b] + 1];
        ++ex.start[bonds->j[b] + 1];
    }
    for (std::size_t i = 0; i < n; ++i) ex.start[i + 1] += ex.start[i];
    ex.partner.resize(static_cast<std::size_t>(ex.start[n]));
    std::vector<std::int32_t> fill(ex.start.begin(), ex.start.end() - 1);
    for (std::size_t b = 0; b < bonds->size(); ++b) {
        if (!bonds->intact[b]) continue;
        ex.partner[fill[bonds->i[b]]++] = bonds->j[b];
        ex.partner[fill[bonds->j[b]]++] = bonds->i[b];
    }
    return ex;
}

}  // namespace fiberdem
