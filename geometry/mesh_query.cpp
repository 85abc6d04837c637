#include "geometry/mesh_query.hpp"

#include <algorithm>
#include <cmath>

namespace fiberdem::geometry {

double winding_number(const TriangleMesh& mesh, const Vec3& p) {
    double omega = 0.0;
    for (const auto& t : mesh.triangles) {
        const Vec3 a = mesh.vertices[std::size_t(t[0])] - p;
        const Vec3 b = mesh.vertices[std::size_t(t[1])] - p;
        const Vec3 c = mesh.vertices[std::size_t(t[2])] - p;
        const double la = a.norm(), lb = b.norm(), lc = c.norm();
        // tan(Omega / 2) = a . (b x c) / (|a||b||c| + (a.b)|c| + (a.c)|b| + (b.c)|a|)
        const double numerator = a.dot(b.cross(c));
        const double denominator = la * lb * lc + a.dot(b) * lc + a.dot(c) * lb + b.dot(c) * la;
        omega += 2.0 * std::atan2(numerator, denominator);
    }
    return omega / (4.0 * pi);
}

MeshQuery::MeshQuery(TriangleMesh mesh) : mesh_(std::move(mesh)) {
    lo_ = Vec3::Constant(INFINITY);
    hi_ = Vec3::Constant(-INFINITY);
    for (const Vec3& v : mesh_.vertices) lo_ = lo_.cwiseMin(v), hi_ = hi_.cwiseMax(v);
    // Cells about the mean triangle extent: each triangle touches O(1) cells.
    double extent = 0.0;
    for (const auto& t : mesh_.triangles) {
        const Vec3& a = mesh_.vertices[std::size_t(t[0])];
        const Vec3& b = mesh_.vertices[std::size_t(t[1])];
        const Vec3& c = mesh_.vertices[std::size_t(t[2])];
        extent += (a.cwiseMax(b).cwiseMax(c) - a.cwiseMin(b).cwiseMin(c)).maxCoeff();
    }
    if (!mesh_.triangles.empty()) extent /= double(mesh_.triangles.size());
    // At least 1/128 of the mesh size, so that one large triangle covers at most 128^2 cells.
    h_ = std::max({extent, (hi_ - lo_).maxCoeff() / 128.0, 1e-12});
    for (std::size_t t = 0; t < mesh_.triangles.size(); ++t) {
        const auto& tri = mesh_.triangles[t];
        const Vec3& a = mesh_.vertices[std::size_t(tri[0])];
        const Vec3& b = mesh_.vertices[std::size_t(tri[1])];
        const Vec3& c = mesh_.vertices[std::size_t(tri[2])];
        const Cell c0 = cell_of(a.cwiseMin(b).cwiseMin(c));
        const Cell c1 = cell_of(a.cwiseMax(b).cwiseMax(c));
        for (std::int64_t i = c0.i; i <= c1.i; ++i)
            for (std::int64_t j = c0.j; j <= c1.j; ++j)
                for (std::int64_t k = c0.k; k <= c1.k; ++k) cells_[Cell{i, j, k}].push_back(t);
    }
}

MeshQuery::Cell MeshQuery::cell_of(const Vec3& x) const {
    return Cell{std::int64_t(std::floor(x.x() / h_)), std::int64_t(std::floor(x.y() / h_)),
                std::int64_t(std::floor(x.z() / h_))};
}

bool MeshQuery::closer_than(const Vec3& p, double r) const {
    const Vec3 reach = Vec3::Constant(r);
    if (((p + reach).array() < lo_.array()).any() || ((p - reach).array() > hi_.array()).any())
        return false;
    const Cell c0 = cell_of(p - reach), c1 = cell_of(p + reach);
    const double r2 = r * r;
    for (std::int64_t i = c0.i; i <= c1.i; ++i) {
        for (std::int64_t j = c0.j; j <= c1.j; ++j) {
            for (std::int64_t k = c0.k; k <= c1.k; ++k) {
                const auto it = cells_.find(Cell{i, j, k});
                if (it == cells_.end()) continue;
                for (const std::size_t t : it->second) {
                    const auto& tri = mesh_.triangles[t];
                    const Vec3 q = closest_point_on_triangle(p, mesh_.vertices[std::size_t(tri[0])],
                                                             mesh_.vertices[std::size_t(tri[1])],
                                                             mesh_.vertices[std::size_t(tri[2])])
                                       .q;
                    if ((q - p).squaredNorm() < r2) return true;
                }
            }
        }
    }
    return false;
}

bool MeshQuery::inside(const Vec3& p) const {
    if ((p.array() < lo_.array()).any() || (p.array() > hi_.array()).any()) return false;
    return std::abs(winding_number(mesh_, p)) > 0.5;
}

}  // namespace fiberdem::geometry
