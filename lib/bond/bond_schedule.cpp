#include "lib/bond/bond_schedule.hpp"

#include <algorithm>
#include <limits>
#include <numeric>

namespace fiberdem {

BondSchedule BondSchedule::of(const Bonds& bonds) {
    BondSchedule s;
    const std::size_t n = bonds.size();
    s.chunks = (n + chunk_size - 1) / chunk_size;
    std::vector<std::int32_t> lo(s.chunks, std::numeric_limits<std::int32_t>::max());
    std::vector<std::int32_t> hi(s.chunks, -1);
    for (std::size_t b = 0; b < n; ++b) {
        const std::size_t c = b / chunk_size;
        lo[c] = std::min({lo[c], bonds.i[b], bonds.j[b]});
        hi[c] = std::max({hi[c], bonds.i[b], bonds.j[b]});
    }
    // By ascending start, each chunk takes the first colour whose chunks all end before it starts.
    std::vector<std::uint32_t> by_start(s.chunks);
    std::iota(by_start.begin(), by_start.end(), 0u);
    std::stable_sort(by_start.begin(), by_start.end(),
                     [&](std::uint32_t a, std::uint32_t b) { return lo[a] < lo[b]; });
    std::vector<std::int32_t> colour_end;  // largest sphere index of each colour so far
    for (const std::uint32_t c : by_start) {
        std::size_t k = 0;
        while (k < colour_end.size() && colour_end[k] >= lo[c]) ++k;
        if (k == colour_end.size()) {
            colour_end.push_back(-1);
            s.colours.emplace_back();
        }
        colour_end[k] = std::max(colour_end[k], hi[c]);
        s.colours[k].push_back(c);
    }
    for (auto& chunks : s.colours) std::sort(chunks.begin(), chunks.end());
    return s;
}

}  // namespace fiberdem
