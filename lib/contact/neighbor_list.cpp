#include "lib/contact/neighbor_list.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "lib/cpu_dispatch.hpp"
#include "lib/parallel.hpp"

namespace fiberdem {

FIBERDEM_HOT_LOOP double NeighborList::farthest2(const Particles& p, std::size_t begin,
                                                 std::size_t end) const {
    // Every sphere of the block, with no early exit: a branch per sphere would keep the loop
    // from being vectorised, and a block is parallel_block spheres.
    const Vec3* __restrict x = p.position.data();
    const Eigen::Vector3f* __restrict x0 = x_at_build_.data();
    const Vec3 origin = origin_;
    double far2 = 0.0;
    for (std::size_t i = begin; i < end; ++i)
        far2 = std::max(far2, (x[i] - origin - x0[i].cast<double>()).squaredNorm());
    return far2;
}

bool NeighborList::stale(const Particles& p) const {
    if (!fits(p)) return true;
    struct Moved {
        bool any = false;
        Moved& operator+=(const Moved& o) {
            any = any || o.any;
            return *this;
        }
    };
    return parallel_reduce<Moved>(
               p.size(),
               [&](std::size_t begin, std::size_t end) { return Moved{moved_far(p, begin, end)}; })
        .any;
}

void NeighborList::build(const Particles& p, const PairExclusions& exclusions) {
    const std::size_t n = p.size();
    ++builds_;
    std::swap(row_start_, old_row_start_);
    std::swap(partner_, old_partner_);
    row_start_.assign(n + 1, 0);
    partner_.clear();
    x_at_build_.clear();
    if (n == 0) return;

    // Grid: cells at least one cut-off wide over the spheres' bounding box; coarser when the
    // spheres are spread so thin that the grid would need more than 8 cells per sphere.
    Vec3 lo = Vec3::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
    double r_max = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
        lo = lo.cwiseMin(p.position[i]);
        hi = hi.cwiseMax(p.position[i]);
        r_max = std::max(r_max, p.radius[i]);
    }
    const Vec3 extent = (hi - lo).cwiseMax(Vec3::Constant(1e-300));
    // Offsets of at most `extent` rounded to float: each coordinate is off by at most 2^-24 of
    // it (the bound is taken a little larger).
    origin_ = lo;
    x_at_build_.resize(n);
    for (std::size_t i = 0; i < n; ++i) x_at_build_[i] = (p.position[i] - lo).cast<float>();
    const double rounding = std::sqrt(3.0) * 1.01 * 0x1p-24 * extent.maxCoeff();
    allowed2_ = sqr(std::max(0.0, 0.5 * skin_ - rounding));
    // 2^-50: four units in the last place of a coordinate as large as the box's far corner,
    // with room for the spheres to move on.
    position_rounding_ = 0x1p-50 * 2.0 * (lo.cwiseAbs().maxCoeff() + extent.maxCoeff());
    const std::size_t max_cells = 8 * n + 64;
    double h = 2.0 * r_max + skin_;
    std::array<std::size_t, 3> dims{};
    for (;;) {
        for (int k = 0; k < 3; ++k)
            dims[k] = std::max<std::size_t>(1, static_cast<std::size_t>(extent[k] / h) + 1);
        if (dims[0] * dims[1] * dims[2] <= max_cells) break;
        h *= 1.26;
    }
    cell_size_ = h;
    const double inv_h = 1.0 / h;
    const std::size_t cells = dims[0] * dims[1] * dims[2];

    // Counting sort of the spheres by cell (stable: ascending index within a cell). The cell
    // arrays live only during the build.
    std::vector<std::uint32_t> cell_of(n), cell_start(cells + 1, 0);
    for (std::size_t i = 0; i < n; ++i) {
        const Vec3 s = (p.position[i] - lo) * inv_h;
        const auto ix = std::min(dims[0] - 1, static_cast<std::size_t>(s.x()));
        const auto iy = std::min(dims[1] - 1, static_cast<std::size_t>(s.y()));
        const auto iz = std::min(dims[2] - 1, static_cast<std::size_t>(s.z()));
        cell_of[i] = static_cast<std::uint32_t>((iz * dims[1] + iy) * dims[0] + ix);
        ++cell_start[cell_of[i] + 1];
    }
    for (std::size_t c = 0; c < cells; ++c) cell_start[c + 1] += cell_start[c];
    std::vector<std::int32_t> by_cell(n);
    {
        std::vector<std::uint32_t> fill(cell_start.begin(), cell_start.end() - 1);
        for (std::size_t i = 0; i < n; ++i)
            by_cell[fill[cell_of[i]]++] = static_cast<std::int32_t>(i);
    }

    // Pairs: each sphere scans the 27 cells around its own for partners j > i. Blocks of spheres
    // run on the threads, each into a list of its own; the lists are joined in block order, so
    // the result is the one-thread list.
    const std::size_t blocks = block_count(n);
    std::vector<std::vector<std::int32_t>> block_partners(blocks);
    parallel_blocks(n, [&](std::size_t begin, std::size_t end) {
        std::vector<std::int32_t>& out = block_partners[begin / parallel_block];
        for (std::size_t i = begin; i < end; ++i) {
            const std::size_t c = cell_of[i];
            const std::size_t ix = c % dims[0], iy = (c / dims[0]) % dims[1],
                              iz = c / (dims[0] * dims[1]);
            const Vec3& x_i = p.position[i];
            const double r_i = p.radius[i] + skin_;
            const bool fixed_i = p.fixed[i] != 0;
            const std::size_t row = out.size();
            for (std::size_t z = iz > 0 ? iz - 1 : 0; z <= std::min(iz + 1, dims[2] - 1); ++z)
                for (std::size_t y = iy > 0 ? iy - 1 : 0; y <= std::min(iy + 1, dims[1] - 1); ++y)
                    for (std::size_t x = ix > 0 ? ix - 1 : 0; x <= std::min(ix + 1, dims[0] - 1);
                         ++x) {
                        const std::size_t cell = (z * dims[1] + y) * dims[0] + x;
                        for (std::uint32_t k = cell_start[cell]; k < cell_start[cell + 1]; ++k) {
                            const std::int32_t j = by_cell[k];
                            if (j <= static_cast<std::int32_t>(i)) continue;
                            if (fixed_i && p.fixed[j]) continue;
                            const double cut = r_i + p.radius[j];
                            if ((p.position[j] - x_i).squaredNorm() >= cut * cut) continue;
                            if (exclusions.contains(static_cast<std::int32_t>(i), j)) continue;
                            out.push_back(j);
                        }
                    }
            std::sort(out.begin() + static_cast<std::ptrdiff_t>(row), out.end());
            row_start_[i + 1] = static_cast<std::int32_t>(out.size() - row);  // count, for now
        }
    });
    for (std::size_t i = 0; i < n; ++i) row_start_[i + 1] += row_start_[i];
    partner_.resize(static_cast<std::size_t>(row_start_[n]));
    std::size_t at = 0;
    for (const auto& part : block_partners) {
        std::copy(part.begin(), part.end(), partner_.begin() + static_cast<std::ptrdiff_t>(at));
        at += part.size();
    }
}

void NeighborList::export_state(StateArchive& out, const std::string& prefix) const {
    out.put_value<std::uint64_t>(prefix + "builds", builds_);
    out.put_value(prefix + "skin", skin_);
    out.put_value(prefix + "cell_size", cell_size_);
    out.put(prefix + "x_at_build", x_at_build_);
    out.put_value(prefix + "origin", origin_);
    out.put_value(prefix + "allowed2", allowed2_);
    out.put_value(prefix + "position_rounding", position_rounding_);
    out.put(prefix + "row_start", row_start_);
    out.put(prefix + "partner", partner_);
}

void NeighborList::import_state(const StateArchive& in, const std::string& prefix) {
    if (in.get_value<double>(prefix + "skin") != skin_)
        throw StateError("state array \"" + prefix + "skin\" differs from the scene's skin");
    builds_ = in.get_value<std::uint64_t>(prefix + "builds");
    cell_size_ = in.get_value<double>(prefix + "cell_size");
    x_at_build_ = in.get<Eigen::Vector3f>(prefix + "x_at_build");
    origin_ = in.get_value<Vec3>(prefix + "origin");
    allowed2_ = in.get_value<double>(prefix + "allowed2");
    position_rounding_ = in.get_value<double>(prefix + "position_rounding");
    row_start_ = in.get<std::int32_t>(prefix + "row_start");
    partner_ = in.get<std::int32_t>(prefix + "partner");
    // The CSR form must hold together: the contact loop trusts it.
    const std::size_t n = x_at_build_.size();
    bool ok = row_start_.size() == n + 1 && row_start_.front() == 0 &&
              static_cast<std::size_t>(row_start_.back()) == partner_.size();
    for (std::size_t i = 0; ok && i < n; ++i) {
        ok = row_start_[i] <= row_start_[i + 1];
        for (std::int32_t k = row_start_[i]; ok && k < row_start_[i + 1]; ++k)
            ok = partner_[k] > static_cast<std::int32_t>(i) &&
                 static_cast<std::size_t>(partner_[k]) < n;
    }
    if (!ok || builds_ == 0)
        throw StateError("state arrays \"" + prefix + "row_start\", \"" + prefix +
                         "partner\" are not a neighbour list of " + std::to_string(n) + " spheres");
    old_row_start_ = std::vector<std::int32_t>();
    old_partner_ = std::vector<std::int32_t>();
}

}  // namespace fiberdem
