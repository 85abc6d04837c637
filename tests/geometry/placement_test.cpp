#include "geometry/placement.hpp"

#include <catch2/catch.hpp>
#include <cmath>
#include <cstring>

using namespace fiberdem;
using namespace fiberdem::geometry;
using Catch::Matchers::Contains;

namespace {

/// A straight fiber of n spheres of radius r [m], spacing s [m], along x from the origin.
std::vector<Vec3> straight(int n, double s) {
    std::vector<Vec3> x;
    for (int k = 0; k < n; ++k) x.emplace_back(k * s, 0, 0);
    return x;
}

/// The smallest of |x_a - x_b| - (r_a + r_b) over pairs that are not bonded neighbours
/// (consecutive spheres of one copy) [m]. O(N^2): fine for a few thousand spheres.
double min_gap(const std::vector<Vec3>& x, const std::vector<double>& r, int per_copy) {
    double gap = INFINITY;
    for (std::size_t a = 0; a < x.size(); ++a) {
        for (std::size_t b = a + 1; b < x.size(); ++b) {
            if (a / per_copy == b / per_copy && b == a + 1) continue;
            gap = std::min(gap, (x[a] - x[b]).norm() - (r[a] + r[b]));
        }
    }
    return gap;
}

struct Placed {
    std::vector<Vec3> x;
    std::vector<double> r;
    RandomInsertion result;
};

Placed place(const std::vector<Vec3>& body, double radius, const InsertionRegion& region,
             const RandomCopies& copies, const std::vector<HalfSpace>& planes = {}) {
    SphereGrid grid(2 * radius);
    Obstacles obstacles{&grid, planes, {}};
    const std::vector<double> radii(body.size(), radius);
    Placed p;
    p.result = insert_random(body, radii, region, copies, obstacles);
    for (const RigidTransform& t : p.result.transforms) {
        for (const Vec3& c : body) {
            p.x.push_back(t.apply(c));
            p.r.push_back(radius);
        }
    }
    return p;
}

}  // namespace

TEST_CASE("placement: rotations by axis-angle and intrinsic Euler angles") {
    const Quat q = rotation_axis_angle(Vec3(0, 0, 2), pi / 2);
    CHECK((q * Vec3(1, 0, 0) - Vec3(0, 1, 0)).norm() <= 1e-15);
    // ZYX (yaw, pitch, roll) = Rz(a) Ry(b) Rx(c).
    const Vec3 angles(0.3, -0.7, 1.1);
    const Quat zyx = *rotation_euler("ZYX", angles);
    const Mat3 expected =
        (Eigen::AngleAxisd(0.3, Vec3::UnitZ()) * Eigen::AngleAxisd(-0.7, Vec3::UnitY()) *
         Eigen::AngleAxisd(1.1, Vec3::UnitX()))
            .toRotationMatrix();
    CHECK((zyx.toRotationMatrix() - expected).norm() <= 1e-15);
    // ZXZ (pi/2, pi/2, 0): Rx(pi/2) takes z to -y, then Rz(pi/2) takes -y to x.
    CHECK(
        (*rotation_euler("zxz", Vec3(pi / 2, pi / 2, 0)) * Vec3(0, 0, 1) - Vec3(1, 0, 0)).norm() <=
        1e-15);
    CHECK_FALSE(rotation_euler("ZZX", angles));
    CHECK_FALSE(rotation_euler("XY", angles));
    CHECK_FALSE(rotation_euler("XYW", angles));
}

TEST_CASE("placement: scale, then rotate, then translate; chains turn their frames too") {
    const Placement p{2.0, rotation_axis_angle(Vec3::UnitZ(), pi / 2), Vec3(1, 0, 0)};
    // (1, 0, 0) -> scale (2, 0, 0) -> rotate (0, 2, 0) -> translate (1, 2, 0).
    CHECK((p.apply(Vec3(1, 0, 0)) - Vec3(1, 2, 0)).norm() <= 1e-15);

    SphereChain chain;
    chain.centres = {{0, 0, 0}, {1, 0, 0}};
    chain.frames = {Quat::Identity(), Quat::Identity()};
    chain.velocities = {{1, 0, 0}, {1, 0, 0}};
    const RigidTransform t{rotation_axis_angle(Vec3::UnitZ(), pi / 2), Vec3(0, 0, 5)};
    apply(t, chain);
    CHECK((chain.centres[1] - Vec3(0, 1, 5)).norm() <= 1e-15);
    CHECK((chain.velocities[0] - Vec3(0, 1, 0)).norm() <= 1e-15);
    // Body x (the tangent) follows the fiber.
    CHECK((chain.frames[1] * Vec3::UnitX() - Vec3(0, 1, 0)).norm() <= 1e-15);
}

TEST_CASE("placement: lattice copies step through i, then j, then k") {
    const auto t = lattice_copies({2, 3, 1}, {Vec3(1, 0, 0), Vec3(0, 2, 0), Vec3(0, 0, 3)});
    REQUIRE(t.size() == 6);
    CHECK(t[0].translation == Vec3::Zero());
    CHECK(t[1].translation == Vec3(1, 0, 0));
    CHECK(t[2].translation == Vec3(0, 2, 0));
    CHECK(t[5].translation == Vec3(1, 4, 0));
}

TEST_CASE("placement: 200 random fibers in a box do not overlap and a seed reproduces them") {
    const double r = 0.5e-3;
    const auto body = straight(10, 1e-3);
    InsertionRegion box;
    box.lo = Vec3(0, 0, 0);
    box.hi = Vec3(0.04, 0.04, 0.04);
    box.description = "the box";
    const RandomCopies copies{200, 42, 1000};
    const Placed a = place(body, r, box, copies);
    REQUIRE(a.result.stopped.empty());
    REQUIRE(a.result.transforms.size() == 200);
    CHECK(min_gap(a.x, a.r, 10) >= 0.0);
    for (const Vec3& x : a.x) {
        CHECK((x.array() - r >= box.lo.array()).all());
        CHECK((x.array() + r <= box.hi.array()).all());
    }
    // The same seed: the same positions bit for bit; another seed: others.
    const Placed b = place(body, r, box, copies);
    REQUIRE(b.x.size() == a.x.size());
    CHECK(std::memcmp(a.x.data(), b.x.data(), a.x.size() * sizeof(Vec3)) == 0);
    const Placed c = place(body, r, box, RandomCopies{200, 43, 1000});
    CHECK((c.x[0] - a.x[0]).norm() > 1e-6);
}

TEST_CASE("placement: random copies inside a closed mesh and above a plane") {
    // An octahedron |x| + |y| + |z| <= 0.02 m (outward normals); a plane z >= 0 cuts it.
    TriangleMesh m;
    const double a = 0.02;
    m.vertices = {{a, 0, 0}, {-a, 0, 0}, {0, a, 0}, {0, -a, 0}, {0, 0, a}, {0, 0, -a}};
    m.triangles = {{0, 2, 4}, {2, 1, 4}, {1, 3, 4}, {3, 0, 4},
                   {2, 0, 5}, {1, 2, 5}, {3, 1, 5}, {0, 3, 5}};
    InsertionRegion region;
    region.mesh = std::make_shared<MeshQuery>(m);
    region.description = "octahedron";
    const double r = 0.5e-3;
    const Placed p = place(straight(4, 1e-3), r, region, RandomCopies{30, 7, 2000},
                           {HalfSpace{Vec3::Zero(), Vec3::UnitZ()}});
    REQUIRE(p.result.stopped.empty());
    REQUIRE(p.x.size() == 120);
    for (const Vec3& x : p.x) {
        // Inside with at least r to the faces |x| + |y| + |z| = a (distance (a - l1) / sqrt 3).
        CHECK((a - x.cwiseAbs().sum()) / std::sqrt(3.0) >= r * (1 - 1e-12));
        CHECK(x.z() >= r);
    }
    CHECK(min_gap(p.x, p.r, 4) >= 0.0);
}

TEST_CASE("placement: when copies do not fit it says how many it placed and why it stopped") {
    InsertionRegion box;
    box.lo = Vec3(0, 0, 0);
    box.hi = Vec3(0.005, 0.005, 0.005);
    box.description = "box [0, 0, 0] .. [0.005, 0.005, 0.005] m";
    // A 10 mm fiber fits no way into a 5 mm box (diagonal 8.7 mm).
    const Placed p = place(straight(11, 1e-3), 0.5e-3, box, RandomCopies{5, 1, 100});
    CHECK(p.result.transforms.empty());
    CHECK(p.result.attempts == 100);
    CHECK_THAT(p.result.stopped,
               Contains("placed 0 of 5 copies in box [0, 0, 0] .. [0.005, 0.005, 0.005] m; copy "
                        "1 found no free position in 100 tries (100 left the region, 0 touched "
                        "a wall, 0 overlapped spheres already placed; the copied fibers span "));
}
