#include "lib/wall/triangle_grid.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <limits>
#include <utility>

#include "lib/wall/triangle_closest_point.hpp"

namespace fiberdem {

TriangleGrid::TriangleGrid(const TriangleMesh& mesh, double reach, std::size_t max_cells) {
    assert(reach > 0.0);
    if (mesh.triangles.empty()) return;
    Vec3 lo = Vec3::Constant(std::numeric_limits<double>::infinity());
    Vec3 hi = -lo;
    for (const Vec3& v : mesh.vertices) {
        lo = lo.cwiseMin(v);
        hi = hi.cwiseMax(v);
    }
    lo -= Vec3::Constant(reach);
    hi += Vec3::Constant(reach);
    const Vec3 extent = hi - lo;
    // Cells at least 2 reach wide, fewer than max_cells in all.
    double h = 2.0 * reach;
    h = std::max(h, std::cbrt(extent.prod() / static_cast<double>(max_cells)));
    for (;;) {
        for (int k = 0; k < 3; ++k)
            dims_[k] = std::max<std::size_t>(1, static_cast<std::size_t>(std::ceil(extent[k] / h)));
        if (dims_[0] * dims_[1] * dims_[2] <= max_cells) break;
        h *= 1.1;
    }
    lo_ = lo;
    h_ = h;
    inv_h_ = 1.0 / h;

    // A triangle goes into a cell when it comes within reach of the cell: the distance from the
    // cell centre to the triangle is at most reach + the half diagonal.
    const double limit = reach + 0.5 * std::sqrt(3.0) * h;
    std::vector<std::pair<std::uint32_t, std::int32_t>> entries;  // (cell, triangle)
    for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
        const auto& tri = mesh.triangles[t];
        const Vec3& a = mesh.vertices[tri[0]];
        const Vec3& b = mesh.vertices[tri[1]];
        const Vec3& c = mesh.vertices[tri[2]];
        const Vec3 t_lo = a.cwiseMin(b).cwiseMin(c) - Vec3::Constant(reach);
        const Vec3 t_hi = a.cwiseMax(b).cwiseMax(c) + Vec3::Constant(reach);
        std::array<std::size_t, 3> c_lo{}, c_hi{};
        for (int k = 0; k < 3; ++k) {
            c_lo[k] =
                static_cast<std::size_t>(std::max(0.0, std::floor((t_lo[k] - lo_[k]) * inv_h_)));
            c_hi[k] = std::min(dims_[k] - 1,
                               static_cast<std::size_t>(std::floor((t_hi[k] - lo_[k]) * inv_h_)));
        }
        for (std::size_t iz = c_lo[2]; iz <= c_hi[2]; ++iz)
            for (std::size_t iy = c_lo[1]; iy <= c_hi[1]; ++iy)
                for (std::size_t ix = c_lo[0]; ix <= c_hi[0]; ++ix) {
                    const Vec3 centre =
                        lo_ + h * Vec3(static_cast<double>(ix) + 0.5, static_cast<double>(iy) + 0.5,
                                       static_cast<double>(iz) + 0.5);
                    const Vec3 q = closest_point_on_triangle(centre, a, b, c).q;
                    if ((q - centre).squaredNorm() <= limit * limit)
                        entries.emplace_back(
                            static_cast<std::uint32_t>((iz * dims_[1] + iy) * dims_[0] + ix),
                            static_cast<std::int32_t>(t));
                }
    }
    std::sort(entries.begin(), entries.end());
    const std::size_t cells = dims_[0] * dims_[1] * dims_[2];
    cell_start_.assign(cells + 1, 0);
    triangles_.resize(entries.size());
    for (std::size_t k = 0; k < entries.size(); ++k) {
        ++cell_start_[entries[k].first + 1];
        triangles_[k] = entries[k].second;
    }
    for (std::size_t c = 0; c < cells; ++c) cell_start_[c + 1] += cell_start_[c];
}

}  // namespace fiberdem
