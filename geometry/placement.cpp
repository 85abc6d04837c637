#include "geometry/placement.hpp"

#include <cctype>
#include <cmath>
#include <random>
#include <sstream>

namespace fiberdem::geometry {
namespace {

/// A double in [0, 1) from the top 53 bits: the same on every platform (unlike
/// std::uniform_real_distribution, whose algorithm the standard leaves open).
double uniform(std::mt19937_64& rng) { return double(rng() >> 11) * 0x1.0p-53; }

/// Uniform random rotation (K. Shoemake, Uniform random rotations, Graphics Gems III, 1992).
Quat random_rotation(std::mt19937_64& rng) {
    const double u1 = uniform(rng), u2 = uniform(rng), u3 = uniform(rng);
    const double a = std::sqrt(1.0 - u1), b = std::sqrt(u1);
    return Quat(b * std::cos(2 * pi * u3), a * std::sin(2 * pi * u2), a * std::cos(2 * pi * u2),
                b * std::sin(2 * pi * u3))
        .normalized();
}

}  // namespace

Quat rotation_axis_angle(const Vec3& axis, double angle) {
    assert(axis.norm() > 0.0);
    return Quat(Eigen::AngleAxisd(angle, axis.normalized()));
}

std::optional<Quat> rotation_euler(const std::string& sequence, const Vec3& angles) {
    if (sequence.size() != 3) return std::nullopt;
    Quat q = Quat::Identity();
    for (std::size_t k = 0; k < 3; ++k) {
        const char c = char(std::toupper(static_cast<unsigned char>(sequence[k])));
        if (c != 'X' && c != 'Y' && c != 'Z') return std::nullopt;
        if (k > 0 && std::toupper(static_cast<unsigned char>(sequence[k - 1])) == c)
            return std::nullopt;
        q = q * Quat(Eigen::AngleAxisd(angles[int(k)], Vec3::Unit(c - 'X')));
    }
    return q.normalized();
}

void apply(const RigidTransform& t, SphereChain& chain) {
    for (Vec3& x : chain.centres) x = t.apply(x);
    for (Vec3& v : chain.velocities) v = t.rotation * v;
    for (Vec3& w : chain.angular_velocities) w = t.rotation * w;
    for (Quat& q : chain.frames) q = (t.rotation * q).normalized();
}

void apply(const Placement& p, TriangleMesh& mesh) {
    assert(p.scale > 0.0);
    for (Vec3& x : mesh.vertices) x = p.apply(x);
}

std::vector<RigidTransform> lattice_copies(const std::array<int, 3>& counts,
                                           const std::array<Vec3, 3>& steps) {
    std::vector<RigidTransform> out;
    for (int k = 0; k < counts[2]; ++k)
        for (int j = 0; j < counts[1]; ++j)
            for (int i = 0; i < counts[0]; ++i)
                out.push_back(RigidTransform{
                    Quat::Identity(),
                    double(i) * steps[0] + double(j) * steps[1] + double(k) * steps[2]});
    return out;
}

SphereGrid::SphereGrid(double cell) : h_(cell > 0.0 ? cell : 1.0) {}

SphereGrid::Key SphereGrid::key(const Vec3& x) const {
    return Key{std::int64_t(std::floor(x.x() / h_)), std::int64_t(std::floor(x.y() / h_)),
               std::int64_t(std::floor(x.z() / h_))};
}

void SphereGrid::insert(const Vec3& x, double r) {
    cells_[key(x)].emplace_back(x, r);
    r_max_ = std::max(r_max_, r);
    ++n_;
}

bool SphereGrid::overlaps(const Vec3& x, double r) const {
    // Every stored centre closer than r + r_max lies within `reach` cells.
    const auto reach = std::int64_t(std::ceil((r + r_max_) / h_));
    const Key c = key(x);
    for (std::int64_t i = c.i - reach; i <= c.i + reach; ++i) {
        for (std::int64_t j = c.j - reach; j <= c.j + reach; ++j) {
            for (std::int64_t k = c.k - reach; k <= c.k + reach; ++k) {
                const auto it = cells_.find(Key{i, j, k});
                if (it == cells_.end()) continue;
                for (const auto& [y, r_y] : it->second) {
                    if ((y - x).squaredNorm() < sqr(r + r_y)) return true;
                }
            }
        }
    }
    return false;
}

RandomInsertion insert_random(const std::vector<Vec3>& centres, const std::vector<double>& radii,
                              const InsertionRegion& region, const RandomCopies& copies,
                              Obstacles& obstacles) {
    assert(centres.size() == radii.size() && !centres.empty());
    assert(obstacles.spheres != nullptr);
    RandomInsertion result;
    Vec3 centroid = Vec3::Zero();
    for (const Vec3& x : centres) centroid += x;
    centroid /= double(centres.size());
    const Vec3 lo = region.mesh ? region.mesh->lo() : region.lo;
    const Vec3 hi = region.mesh ? region.mesh->hi() : region.hi;

    std::mt19937_64 rng(copies.seed);
    std::vector<Vec3> x(centres.size());
    for (std::size_t copy = 0; copy < copies.count; ++copy) {
        // Why tries fail, for the message when none succeeds.
        std::size_t outside = 0, on_wall = 0, on_sphere = 0;
        bool placed = false;
        for (std::size_t attempt = 0; attempt < copies.max_attempts && !placed; ++attempt) {
            ++result.attempts;
            const Quat q = random_rotation(rng);
            const Vec3 p(lo.x() + uniform(rng) * (hi.x() - lo.x()),
                         lo.y() + uniform(rng) * (hi.y() - lo.y()),
                         lo.z() + uniform(rng) * (hi.z() - lo.z()));
            const RigidTransform t{q, p - q * centroid};
            // Cheap tests first: the region, then the walls, then the spheres.
            bool ok = true;
            for (std::size_t i = 0; i < centres.size() && ok; ++i) {
                x[i] = t.apply(centres[i]);
                const double r = radii[i];
                if (region.mesh) {
                    ok = region.mesh->inside(x[i]) && !region.mesh->closer_than(x[i], r);
                } else {
                    ok = (x[i].array() - r >= region.lo.array()).all() &&
                         (x[i].array() + r <= region.hi.array()).all();
                }
            }
            if (!ok) {
                ++outside;
                continue;
            }
            for (std::size_t i = 0; i < centres.size() && ok; ++i) {
                for (const HalfSpace& h : obstacles.planes) {
                    if ((x[i] - h.point).dot(h.normal) < radii[i]) ok = false;
                }
                for (const auto& m : obstacles.meshes) {
                    if (m->closer_than(x[i], radii[i])) ok = false;
                }
            }
            if (!ok) {
                ++on_wall;
                continue;
            }
            for (std::size_t i = 0; i < centres.size() && ok; ++i) {
                if (obstacles.spheres->overlaps(x[i], radii[i])) ok = false;
            }
            if (!ok) {
                ++on_sphere;
                continue;
            }
            for (std::size_t i = 0; i < centres.size(); ++i)
                obstacles.spheres->insert(x[i], radii[i]);
            result.transforms.push_back(t);
            placed = true;
        }
        if (!placed) {
            // The body's diagonal, to tell "too small" from "too full".
            Vec3 b_lo = Vec3::Constant(INFINITY), b_hi = Vec3::Constant(-INFINITY);
            for (std::size_t i = 0; i < centres.size(); ++i) {
                b_lo = b_lo.cwiseMin(centres[i] - Vec3::Constant(radii[i]));
                b_hi = b_hi.cwiseMax(centres[i] + Vec3::Constant(radii[i]));
            }
            std::ostringstream why;
            why.precision(6);
            why << "placed " << copy << " of " << copies.count << " copies in "
                << region.description << "; copy " << copy + 1 << " found no free position in "
                << copies.max_attempts << " tries (" << outside << " left the region, " << on_wall
                << " touched a wall, " << on_sphere
                << " overlapped spheres already placed; the copied fibers span "
                << (b_hi - b_lo).norm() << " m): enlarge the region, lower the number of copies "
                << "or raise max_attempts";
            result.stopped = why.str();
            break;
        }
    }
    return result;
}

}  // namespace fiberdem::geometry
