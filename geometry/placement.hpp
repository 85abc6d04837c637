#pragma once
// Placement of fiber sources and walls: scale, rotate, translate; copies on a lattice, or N
// copies at random positions and orientations inside a box or a closed surface mesh, rejected
// when they overlap a sphere already placed or a wall. Reproducible from a seed.

#include <array>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <unordered_map>
#include <vector>

#include "geometry/discretise.hpp"
#include "geometry/mesh_query.hpp"
#include "lib/wall/triangle_mesh.hpp"

namespace fiberdem::geometry {

/// x -> rotation (scale x) + translation: scale [-] about the origin first, then the rotation
/// about the origin, then the translation [m].
struct Placement {
    double scale = 1.0;
    Quat rotation = Quat::Identity();  ///< world_from_file
    Vec3 translation = Vec3::Zero();   ///< [m]

    Vec3 apply(const Vec3& x) const { return rotation * (scale * x) + translation; }
};

/// A rigid motion x -> rotation x + translation.
struct RigidTransform {
    Quat rotation = Quat::Identity();
    Vec3 translation = Vec3::Zero();  ///< [m]

    Vec3 apply(const Vec3& x) const { return rotation * x + translation; }
};

/// Rotation by `angle` [rad] about `axis` (any nonzero length; right-handed).
Quat rotation_axis_angle(const Vec3& axis, double angle);

/// Intrinsic Euler rotation: `sequence` of three axes from "XYZ" (e.g. "ZYX", "ZXZ"; no axis
/// twice in a row), angles [rad] in order: R = R_s0(a0) R_s1(a1) R_s2(a2), each about the
/// already rotated body axis. Returns nullopt for an invalid sequence.
std::optional<Quat> rotation_euler(const std::string& sequence, const Vec3& angles);

/// Moves a chain rigidly: centres, frames (world_from_body turned with it), velocities and
/// angular velocities.
void apply(const RigidTransform& t, SphereChain& chain);
/// Moves a mesh: every vertex. A placement keeps the winding (scale > 0).
void apply(const Placement& p, TriangleMesh& mesh);

/// Translations i step_x + j step_y + k step_z for i < counts[0], j < counts[1], k < counts[2]
/// (i fastest), the first being the identity.
std::vector<RigidTransform> lattice_copies(const std::array<int, 3>& counts,
                                           const std::array<Vec3, 3>& steps);

/// Spheres already placed, in a hash grid, for overlap rejection.
class SphereGrid {
  public:
    /// cell [m] > 0: about the largest sphere diameter.
    explicit SphereGrid(double cell);
    void insert(const Vec3& x, double r);
    /// True when a sphere of radius r [m] at x [m] overlaps a stored one: |x - x_i| < r + r_i.
    bool overlaps(const Vec3& x, double r) const;
    std::size_t size() const { return n_; }

  private:
    struct Key {
        std::int64_t i, j, k;
        bool operator==(const Key&) const = default;
    };
    struct KeyHash {
        std::size_t operator()(const Key& c) const {
            return std::size_t(std::uint64_t(c.i) * 73856093u ^ std::uint64_t(c.j) * 19349663u ^
                               std::uint64_t(c.k) * 83492791u);
        }
    };
    Key key(const Vec3& x) const;
    double h_;
    double r_max_ = 0.0;
    std::size_t n_ = 0;
    std::unordered_map<Key, std::vector<std::pair<Vec3, double>>, KeyHash> cells_;
};

/// A half-space wall for insertion: spheres must stay at least r on the side of the normal.
struct HalfSpace {
    Vec3 point;   ///< [m]
    Vec3 normal;  ///< unit, into the domain
};

/// Where random copies go.
struct InsertionRegion {
    Vec3 lo = Vec3::Zero(), hi = Vec3::Zero();  ///< a box [m] (used when mesh is null)
    std::shared_ptr<const MeshQuery> mesh;      ///< a closed surface: inside it
    std::string description;                    ///< "box [..] .. [..]", for messages
};

/// What is in the way of a new copy.
struct Obstacles {
    SphereGrid* spheres = nullptr;  ///< every sphere placed so far; accepted copies are added
    std::vector<HalfSpace> planes;
    std::vector<std::shared_ptr<const MeshQuery>> meshes;  ///< wall meshes: keep r away
};

struct RandomCopies {
    std::size_t count = 0;
    std::uint64_t seed = 1;
    std::size_t max_attempts = 1000;  ///< tries per copy before giving up
};

struct RandomInsertion {
    std::vector<RigidTransform> transforms;  ///< one per copy placed, in order
    std::size_t attempts = 0;                ///< tries in all
    std::string stopped;  ///< empty when all were placed; otherwise why it stopped
};

/// Places copies of a body of spheres (centres [m], radii [m], as the source was placed)
/// one after the other: each try turns the body by a uniformly random rotation about its
/// centroid (the mean centre) and moves the centroid to a uniformly random point of the
/// region's bounding box; it is accepted when every sphere lies inside the region (a box:
/// entirely; a mesh: centre inside and the surface at least r away), keeps r from every plane
/// and wall mesh, and overlaps no sphere placed so far (|x_i - x_j| >= r_i + r_j). Accepted
/// copies are added to obstacles.spheres. Deterministic for a seed: a 64-bit Mersenne twister
/// (std::mt19937_64, fully specified by the C++ standard) with its own conversion to doubles.
RandomInsertion insert_random(const std::vector<Vec3>& centres, const std::vector<double>& radii,
                              const InsertionRegion& region, const RandomCopies& copies,
                              Obstacles& obstacles);

}  // namespace fiberdem::geometry
