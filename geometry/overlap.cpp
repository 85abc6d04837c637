#include "geometry/overlap.hpp"

#include <algorithm>
#include <cmath>
#include <unordered_set>

namespace fiberdem::geometry {
namespace {

/// Key of an unordered pair of sphere indices.
std::uint64_t pair_key(std::size_t a, std::size_t b) {
    return (std::uint64_t(std::min(a, b)) << 32) ^ std::uint64_t(std::max(a, b));
}

/// Spatial hash of an integer cell (Teschner et al. 2003), reduced to a table of 2^bits buckets.
std::size_t cell_hash(std::int64_t i, std::int64_t j, std::int64_t k, std::uint64_t mask) {
    return std::size_t((std::uint64_t(i) * 73856093u ^ std::uint64_t(j) * 19349663u ^
                        std::uint64_t(k) * 83492791u) &
                       mask);
}

}  // namespace

std::optional<Overlap> find_first_overlap(
    const std::vector<Vec3>& centres, const std::vector<double>& radii,
    const std::vector<std::int32_t>& fiber_id, const std::vector<std::int32_t>& index_in_fiber,
    double tolerance_fraction, const std::vector<std::pair<std::size_t, std::size_t>>& excluded) {
    const std::size_t n = centres.size();
    assert(radii.size() == n && fiber_id.size() == n && index_in_fiber.size() == n);
    if (n < 2) return std::nullopt;

    // Cells one largest diameter wide: any pair closer than r_a + r_b is in adjacent cells.
    const double h = 2.0 * *std::max_element(radii.begin(), radii.end());
    if (!(h > 0.0)) return std::nullopt;
    const auto cell = [h](const Vec3& x) {
        assert(x.allFinite());
        return Eigen::Matrix<std::int64_t, 3, 1>((x / h).array().floor().cast<std::int64_t>());
    };

    // Buckets as a counting sort (CSR): bucket_start[q] .. bucket_start[q + 1] in `sorted`,
    // each bucket in increasing sphere index. Different cells may share a bucket; the distance
    // test below sorts them out.
    std::size_t n_buckets = 1;
    while (n_buckets < 2 * n) n_buckets *= 2;
    const std::uint64_t mask = n_buckets - 1;
    std::vector<std::size_t> bucket_of(n), bucket_start(n_buckets + 1, 0), sorted(n);
    for (std::size_t i = 0; i < n; ++i) {
        const auto c = cell(centres[i]);
        bucket_of[i] = cell_hash(c[0], c[1], c[2], mask);
        ++bucket_start[bucket_of[i] + 1];
    }
    for (std::size_t q = 0; q < n_buckets; ++q) bucket_start[q + 1] += bucket_start[q];
    std::vector<std::size_t> fill(bucket_start.begin(), bucket_start.end() - 1);
    for (std::size_t i = 0; i < n; ++i) sorted[fill[bucket_of[i]]++] = i;

    std::unordered_set<std::uint64_t> excluded_keys;
    for (const auto& [a, b] : excluded) excluded_keys.insert(pair_key(a, b));
    const auto bonded = [&](std::size_t a, std::size_t b) {
        if (fiber_id[a] == fiber_id[b] &&
            std::abs(std::int64_t(index_in_fiber[a]) - index_in_fiber[b]) == 1) {
            return true;
        }
        return !excluded_keys.empty() && excluded_keys.count(pair_key(a, b)) > 0;
    };

    // In order of a, so the first a with any overlap is the smallest; cost per sphere: 27
    // buckets of O(1) expected spheres each. Two neighbour cells rarely share a bucket, and
    // then it is only scanned twice.
    for (std::size_t a = 0; a < n; ++a) {
        const auto c = cell(centres[a]);
        std::optional<Overlap> first;
        for (int di = -1; di <= 1; ++di) {
            for (int dj = -1; dj <= 1; ++dj) {
                for (int dk = -1; dk <= 1; ++dk) {
                    const std::size_t q = cell_hash(c[0] + di, c[1] + dj, c[2] + dk, mask);
                    for (std::size_t p = bucket_start[q]; p < bucket_start[q + 1]; ++p) {
                        const std::size_t b = sorted[p];
                        if (b <= a || (first && b >= first->b)) continue;
                        const double contact = radii[a] + radii[b];
                        const double r2 = (centres[b] - centres[a]).squaredNorm();
                        if (r2 >= sqr(contact * (1.0 - tolerance_fraction)) || bonded(a, b)) {
                            continue;
                        }
                        first = Overlap{a, b, std::sqrt(r2), contact};
                    }
                }
            }
        }
        if (first) return first;
    }
    return std::nullopt;
}

}  // namespace fiberdem::geometry
