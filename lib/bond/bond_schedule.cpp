#include "lib/bond/bond_schedule.hpp"

#include <algorithm>

#include "lib/parallel.hpp"

namespace fiberdem {

BondSchedule BondSchedule::of(const Bonds& bonds, std::size_t spheres, std::size_t ranges) {
    BondSchedule s;
    s.spheres = spheres;
    s.ranges = std::max<std::size_t>(ranges, 1);
    s.split_version = fiberdem::split_version();
    s.runs.resize(s.ranges);
    std::vector<std::size_t> range_end(s.ranges);
    for (std::size_t t = 0; t < s.ranges; ++t) range_end[t] = range_of(spheres, t, s.ranges).end;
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

bool BondSchedule::fits(std::size_t n, std::size_t count) const {
    return spheres == n && ranges == count && split_version == fiberdem::split_version();
}

}  // namespace fiberdem
