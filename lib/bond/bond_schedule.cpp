#include "lib/bond/bond_schedule.hpp"

#include <algorithm>

#include "lib/parallel.hpp"

namespace fiberdem {

BondSchedule BondSchedule::of(const Bonds& bonds, std::size_t spheres, std::size_t team) {
    BondSchedule s;
    s.spheres = spheres;
    s.team = std::max<std::size_t>(team, 1);
    s.cut_version = team_cut().version;
    s.runs.resize(s.team);
    std::vector<std::size_t> range_end(s.team);
    for (std::size_t t = 0; t < s.team; ++t) range_end[t] = team_range(spheres, t, s.team).second;
    const auto owner = [&](std::int32_t sphere) {
        return static_cast<std::size_t>(
            std::upper_bound(range_end.begin(), range_end.end(), static_cast<std::size_t>(sphere)) -
            range_end.begin());
    };
    // Groups come in ascending order: a group extends the thread's last run or starts one.
    const auto add = [&](std::size_t t, std::uint32_t g) {
        auto& r = s.runs[t];
        if (!r.empty() && r.back().second > g) return;  // in already
        if (!r.empty() && r.back().second == g) {
            r.back().second = g + 1;
        } else {
            r.emplace_back(g, g + 1);
        }
    };
    for (std::size_t b = 0; b < bonds.size(); ++b) {
        const auto g = static_cast<std::uint32_t>(b / group);
        add(owner(bonds.i[b]), g);
        add(owner(bonds.j[b]), g);
    }
    return s;
}

std::vector<std::uint8_t> BondSchedule::read_by_others(const Bonds& bonds) const {
    std::vector<std::uint8_t> held(block_count(spheres), 0);
    for (std::size_t t = 0; t < runs.size(); ++t) {
        const auto [first, last] = team_range(spheres, t, team);
        const auto mark = [&](std::int32_t sphere) {
            const auto k = static_cast<std::size_t>(sphere);
            if (k < first || k >= last) held[k / parallel_block] = 1;
        };
        for (const auto& [g_begin, g_end] : runs[t])
            for (std::size_t b = g_begin * group;
                 b < std::min<std::size_t>(g_end * group, bonds.size()); ++b) {
                mark(bonds.i[b]);
                mark(bonds.j[b]);
            }
    }
    return held;
}

}  // namespace fiberdem
