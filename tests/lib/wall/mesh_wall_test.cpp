// Triangle-mesh walls (DESIGN.md §4): connectivity by hand, the closest point of a triangle, a
// sphere hitting a triangulated plane at a face, an edge and a vertex rebounds exactly like on
// the analytic plane, each shared edge and vertex is counted once (one contact on a convex body,
// one per face in a concave corner), and a rotating mesh acts as the static mesh at its pose.

#include "lib/wall/mesh_wall.hpp"

#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <iostream>
#include <memory>
#include <vector>

#include "lib/simulation.hpp"
#include "lib/wall/plane_wall.hpp"
#include "lib/wall/triangle_closest_point.hpp"
#include "tests/lib/test_support.hpp"
#include "tests/lib/wall/mesh_support.hpp"

using namespace fiberdem;
using fiberdem::test::box_mesh;
using fiberdem::test::grid_mesh;

namespace {

constexpr double radius = 1.0e-3;   // [m]
constexpr double density = 2500.0;  // [kg/m^3]
const ContactMaterial material{1.0e7, 0.3, 0.5, 0.5};

Particles one_sphere(const Vec3& x, const Vec3& v, const Vec3& omega = Vec3::Zero()) {
    Particles p;
    p.add(x, radius, density, 0, 0);
    p.velocity[0] = v;
    p.angular_velocity[0] = omega;
    return p;
}

std::unique_ptr<MeshWallTerm> mesh_term(TriangleMesh mesh, const WallMotion& motion = {}) {
    return std::make_unique<MeshWallTerm>(
        std::vector<MeshWall>{MeshWall{std::move(mesh), material, motion}},
        std::vector<ContactMaterial>{material}, 1.0);
}

// Force and torque on each step of an impact, and the final state, for one wall term.
struct History {
    std::vector<Vec3> force, torque;
    Vec3 v_final, omega_final;
    std::vector<std::int32_t> features;  ///< mesh features touched, in order of first contact
    std::size_t most_contacts = 0;       ///< largest number of mesh contacts at one step
};

History impact(std::unique_ptr<ForceTerm> wall, const Vec3& x, const Vec3& v, const Vec3& omega,
               double dt, int steps) {
    Particles p = one_sphere(x, v, omega);
    const auto* mesh = dynamic_cast<const MeshWallTerm*>(wall.get());
    std::vector<std::unique_ptr<ForceTerm>> terms;
    terms.push_back(std::move(wall));
    Simulation sim(p, std::move(terms), dt, 0.0);
    History h;
    for (int s = 0; s < steps; ++s) {
        sim.step();
        h.force.push_back(sim.forces().force[0]);
        h.torque.push_back(sim.forces().torque[0]);
        if (mesh != nullptr) h.most_contacts = std::max(h.most_contacts, mesh->contacts(0).size());
        if (mesh != nullptr)
            for (const MeshContact& c : mesh->contacts(0))
                if (std::find(h.features.begin(), h.features.end(), c.feature) == h.features.end())
                    h.features.push_back(c.feature);
    }
    h.v_final = p.velocity[0];
    h.omega_final = p.angular_velocity[0];
    return h;
}

}  // namespace

TEST_CASE("mesh topology: a box of 2 x 2 grids has 48 triangles, 72 edges, 26 vertices",
          "[wall][mesh]") {
    const TriangleMesh m = box_mesh(Vec3::Zero(), Vec3::Ones(), true);
    const MeshTopology topo = build_topology(m);
    // Euler: V - E + F = 2 for a closed surface: 26 - 72 + 48.
    CHECK(m.triangles.size() == 48);
    CHECK(topo.edges.size() == 72);
    CHECK(m.vertices.size() == 26);
    // Closed: every edge has two triangles; a face centre vertex has 4 (2 x 2 split along one
    // diagonal gives valences 2..6), all vertex valences sum to 3 x 48.
    for (std::size_t e = 0; e < topo.edges.size(); ++e)
        CHECK(topo.edge_triangle_start[e + 1] - topo.edge_triangle_start[e] == 2);
    CHECK(topo.vertex_triangle_start.back() == 3 * 48);
    // Triangle 0's edges: its vertex pairs, lower index first.
    for (int k = 0; k < 3; ++k) {
        const auto& tri = m.triangles[0];
        const auto& e = topo.edges[topo.triangle_edges[0][k]];
        CHECK(e[0] == std::min(tri[k], tri[(k + 1) % 3]));
        CHECK(e[1] == std::max(tri[k], tri[(k + 1) % 3]));
    }
}

TEST_CASE("triangle closest point: no point of the triangle is closer, and the region is right",
          "[wall][mesh]") {
    // Against a dense barycentric sampling (spacing 1/200 of the size): the closest point is
    // never farther than the best sample, and lies on the reported feature to round-off.
    test::Random rng(7);
    const Vec3 a(0.0, 0.0, 0.0), b(1.0, 0.2, 0.1), c(0.3, 0.9, -0.2);
    for (int trial = 0; trial < 200; ++trial) {
        const Vec3 x = rng.vector(1.5) + Vec3(0.4, 0.4, 0.0);
        const TriangleClosest cp = closest_point_on_triangle(x, a, b, c);
        double best = std::numeric_limits<double>::infinity();
        for (int i = 0; i <= 200; ++i)
            for (int j = 0; i + j <= 200; ++j) {
                const Vec3 s = a + (i / 200.0) * (b - a) + (j / 200.0) * (c - a);
                best = std::min(best, (x - s).norm());
            }
        CHECK((x - cp.q).norm() <= best + 1e-12);
        // On the feature: vertices are exact, edges collinear, the face has x - q along n.
        const Vec3 n = (b - a).cross(c - a).normalized();
        switch (cp.region) {
            case TriangleRegion::vertex_a:
                CHECK(cp.q == a);
                break;
            case TriangleRegion::vertex_b:
                CHECK(cp.q == b);
                break;
            case TriangleRegion::vertex_c:
                CHECK(cp.q == c);
                break;
            case TriangleRegion::edge_ab:
                CHECK((cp.q - a).cross(b - a).norm() <= 1e-12);
                break;
            case TriangleRegion::edge_bc:
                CHECK((cp.q - b).cross(c - b).norm() <= 1e-12);
                break;
            case TriangleRegion::edge_ca:
                CHECK((cp.q - c).cross(a - c).norm() <= 1e-12);
                break;
            case TriangleRegion::face:
                CHECK((x - cp.q).cross(n).norm() <= 1e-12);
                break;
        }
    }
}

TEST_CASE(
    "mesh wall: a sphere hitting a triangulated plane at a face, an edge and a vertex "
    "rebounds exactly like on the analytic plane",
    "[wall][mesh][contact]") {
    // The same contact formula on the same plane: forces agree to the round-off of the closest
    // point (1e-15 relative per step), accumulated over the contact: 1e-9 is the bound.
    constexpr double history_tol = 1e-9;
    // A tilted plane through `origin`; grid squares of 0.4 mm.
    const Vec3 n = Vec3(0.1, -0.2, 1.0).normalized();
    const Vec3 u = n.unitOrthogonal(), v = n.cross(u);
    const double h = 0.4e-3;
    const Vec3 origin = Vec3(0.001, 0.002, -0.001) - 5.0 * h * (u + v);
    const TriangleMesh mesh = grid_mesh(10, h, origin, u, v);
    // Points on the plane: inside a triangle, on a shared edge, on a vertex of valence 6 (a
    // vertex where squares of equal diagonal parity meet), on a valence-4 vertex, on a diagonal.
    const Vec3 centre = origin + 5.0 * h * (u + v);  // grid vertex (5, 5)
    struct Case {
        const char* where;
        Vec3 point;
    };
    const std::vector<Case> cases = {
        {"face", centre + h * (0.3 * u + 0.6 * v)},
        {"edge", centre + h * (0.5 * u)},
        {"diagonal edge", centre + h * (0.5 * u + 0.5 * v)},
        {"vertex", centre},
        {"vertex of valence 4", centre + h * u},
    };
    const double v_in = 0.5;  // [m/s]
    const double dt = 2e-7;   // [s]: contact time 2.7e-4 s, 1350 steps
    for (const auto& c : cases) {
        // Normal impact, and an oblique one with spin whose contact point crosses edges.
        for (const bool oblique : {false, true}) {
            const Vec3 x0 = c.point + (radius + 1.3e-7) * n;  // not a whole number of steps away
            const Vec3 vel = -v_in * n + (oblique ? Vec3(5.0 * u + 3.0 * v) : Vec3::Zero());
            const Vec3 omega = oblique ? Vec3(2000.0 * u - 1000.0 * n) : Vec3::Zero();
            const History plane =
                impact(std::make_unique<PlaneWallTerm>(
                           std::vector<PlaneWall>{PlaneWall{c.point, n, material}},
                           std::vector<ContactMaterial>{material}, 1.0),
                       x0, vel, omega, dt, 2000);
            const History tri = impact(mesh_term(mesh), x0, vel, omega, dt, 2000);
            double F_max = 0.0, err = 0.0;
            for (std::size_t s = 0; s < plane.force.size(); ++s) {
                F_max = std::max(F_max, plane.force[s].norm());
                err = std::max(err, (tri.force[s] - plane.force[s]).norm());
                err = std::max(err, (tri.torque[s] - plane.torque[s]).norm() / radius);
            }
            INFO(c.where << (oblique ? ", oblique with spin" : ", normal"));
            REQUIRE(F_max > 0.0);
            std::cout << "[measured] mesh vs plane at a " << c.where
                      << (oblique ? " (oblique, spinning)" : " (normal)")
                      << ": max force difference / max force " << err / F_max << ", "
                      << tri.features.size() << " features touched in turn\n";
            // Never two contacts at once. The oblique contact slides 1.5 mm: across several
            // triangles, edges and vertices, taking its tangential history along. (A normal
            // impact on an edge or vertex also changes feature: round-off moves the centre's
            // foot across the tie between the features that meet there.)
            CHECK(tri.most_contacts == 1);
            if (oblique) CHECK(tri.features.size() >= 4);
            CHECK(err <= history_tol * F_max);
            CHECK((tri.v_final - plane.v_final).norm() <= history_tol * v_in);
            // It did rebound.
            CHECK(tri.v_final.dot(n) > 0.4 * v_in);
        }
    }
}

TEST_CASE("mesh wall: a convex mesh gives exactly one contact, at the true closest point",
          "[wall][mesh][contact]") {
    // Shared edges and vertices of a convex body (a box made of 48 triangles, 6 faces of 2 x 2)
    // are counted once: whatever the sphere position within reach, one contact, at the closest
    // point of the box (clamped coordinates), along the direction to the centre.
    constexpr double round_off = 1e-12;
    const Vec3 lo(0.0, 0.0, 0.0), hi(4e-3, 3e-3, 2e-3);
    auto term = mesh_term(box_mesh(lo, hi, true));
    test::Random rng(11);
    int tested = 0;
    int by_kind[3] = {0, 0, 0};  // centre beyond 1, 2, 3 of the box's slabs: face, edge, vertex
    while (tested < 2000) {
        // Around the box, within 1.2 r of it.
        const Vec3 x = lo - Vec3::Constant(1.2 * radius) +
                       Vec3(rng.uniform(0, 1) * (hi.x() - lo.x() + 2.4 * radius),
                            rng.uniform(0, 1) * (hi.y() - lo.y() + 2.4 * radius),
                            rng.uniform(0, 1) * (hi.z() - lo.z() + 2.4 * radius));
        const Vec3 q = x.cwiseMax(lo).cwiseMin(hi);
        const double dist = (x - q).norm();
        const int outside = (x.array() < lo.array()).count() + (x.array() > hi.array()).count();
        if (outside == 0 || dist >= radius || dist < 1e-6 * radius) continue;
        ++tested;
        ++by_kind[outside - 1];
        Particles p = one_sphere(x, Vec3::Zero());
        ForceTorque ft;
        ft.reset(1);
        term->compute(p, ft, StepContext{0.0, 0.0});
        REQUIRE(term->contacts(0).size() == 1);
        const Vec3 n = (x - q) / dist;
        CHECK((term->contacts(0)[0].n - n).norm() <= round_off * radius / dist);
        const double F = 4.0 / 3.0 * (1.0 / (2.0 * (1.0 - 0.09) / 1.0e7)) * std::sqrt(radius) *
                         std::pow(radius - dist, 1.5);
        CHECK((ft.force[0] - F * n).norm() <= 1e-9 * F + 1e-300);
    }
    std::cout << "[measured] convex box: 2000 positions (" << by_kind[0] << " face, " << by_kind[1]
              << " edge, " << by_kind[2] << " vertex regions), one contact each\n";
    CHECK(by_kind[1] > 100);
    CHECK(by_kind[2] > 20);
}

TEST_CASE("mesh wall: in a concave corner of a box the sphere touches each of the three faces",
          "[wall][mesh][contact]") {
    const Vec3 lo(0.0, 0.0, 0.0), hi(4e-3, 4e-3, 4e-3);
    auto term = mesh_term(box_mesh(lo, hi, false));
    // 0.9, 0.8, 0.7 r from the three faces at the corner lo (off the faces' diagonals): three
    // face contacts, none on the edges and the corner it is also close to.
    const Vec3 gaps = Vec3(0.9, 0.8, 0.7) * radius;
    Particles p = one_sphere(lo + gaps, Vec3::Zero());
    ForceTorque ft;
    ft.reset(1);
    term->compute(p, ft, StepContext{0.0, 0.0});
    REQUIRE(term->contacts(0).size() == 3);
    const double K = 4.0 / 3.0 * (1.0 / (2.0 * (1.0 - 0.09) / 1.0e7)) * std::sqrt(radius);
    auto hertz = [K](double delta) { return K * std::pow(delta, 1.5); };
    const Vec3 F_expected(hertz(radius - gaps.x()), hertz(radius - gaps.y()),
                          hertz(radius - gaps.z()));
    const double F = F_expected.norm();
    CHECK((ft.force[0] - F_expected).norm() <= 1e-12 * F);
    for (const MeshContact& c : term->contacts(0))
        CHECK(c.feature < static_cast<std::int32_t>(term->topology(0).triangle_count));
    CHECK((term->wall_forces()[0] + ft.force[0]).norm() <= 1e-12 * F);

    // Along an edge (0.9 r and 0.8 r from two faces, far from the third): two contacts.
    Particles q = one_sphere(Vec3(0.9 * radius, 0.8 * radius, 2.3e-3), Vec3::Zero());
    ft.reset(1);
    term->compute(q, ft, StepContext{0.0, 0.0});
    CHECK(term->contacts(0).size() == 2);
    CHECK((ft.force[0] - Vec3(hertz(0.1 * radius), hertz(0.2 * radius), 0.0)).norm() <= 1e-12 * F);
}

TEST_CASE("mesh wall: a rotating mesh acts as the static mesh at its current pose",
          "[wall][mesh][moving]") {
    // Round-off of the pose and of the force.
    constexpr double round_off = 1e-11;
    WallMotion motion;
    motion.angular_velocity = Vec3(0.0, 0.0, 3.0);  // a drum turning about z
    motion.centre = Vec3(0.0, 0.0, 0.0);
    const double t = 0.21;
    const TriangleMesh mesh = grid_mesh(4, 1e-3, Vec3(5e-3, -2e-3, -2e-3), Vec3::UnitY(),
                                        Vec3::UnitZ());  // the plane x = 5 mm, normal +x
    auto rotating = mesh_term(mesh, motion);
    const Mat3 R = Eigen::AngleAxisd(3.0 * t, Vec3::UnitZ()).toRotationMatrix();
    TriangleMesh moved = mesh;
    for (Vec3& x : moved.vertices) x = R * x;
    auto fixed = mesh_term(moved);

    const Vec3 x = R * Vec3(5e-3 + 0.8 * radius, 0.3e-3, 0.1e-3);
    const Vec3 v(0.1, 0.2, -0.1), omega(0.0, 50.0, 10.0);
    const Vec3 contact = x - 0.9 * radius * (R * Vec3::UnitX());
    const Vec3 v_wall = motion.angular_velocity.cross(contact);
    Particles p = one_sphere(x, v, omega), q = one_sphere(x, v - v_wall, omega);
    ForceTorque ft_p, ft_q;
    ft_p.reset(1);
    ft_q.reset(1);
    rotating->compute(p, ft_p, StepContext{t, 0.0});
    fixed->compute(q, ft_q, StepContext{0.0, 0.0});
    REQUIRE(ft_q.force[0].norm() > 0.0);
    CHECK((ft_p.force[0] - ft_q.force[0]).norm() <= round_off * ft_q.force[0].norm());
    CHECK((ft_p.torque[0] - ft_q.torque[0]).norm() <= round_off * ft_q.force[0].norm() * radius);
}
