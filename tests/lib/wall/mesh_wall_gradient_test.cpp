// Mesh walls against STYLE.md §7: the normal force is minus the gradient of the Hertz energy in
// the sphere centre (faces, convex edges and vertices of an obstacle; a container's concave edge
// and corner, where the sphere touches two and three faces), the tangential force and torque
// minus the spring energy's gradient in the slip, a rigid rotation of meshes and spheres rotates
// every force and keeps the energy, permuting the spheres or the triangles and their vertices
// changes only labels, and the force on each wall is minus the spheres' force.

#include <array>
#include <catch2/catch.hpp>
#include <cmath>
#include <vector>

#include "lib/wall/mesh_wall.hpp"
#include "tests/lib/term_checks.hpp"
#include "tests/lib/test_support.hpp"
#include "tests/lib/wall/mesh_support.hpp"

using namespace fiberdem;
using namespace fiberdem::test;

namespace {

constexpr double radius = 1.0e-3;                     // [m]
constexpr double density = 2500.0;                    // [kg/m^3]
constexpr double dt = 1.0e-6;                         // [s]
const ContactMaterial elastic{1.0e7, 0.3, 1.0, 0.5};  // e = 1: no dashpots
const ContactMaterial damped_wall{2.0e7, 0.25, 0.6, 0.4};
const std::vector<ContactMaterial> damped_spheres{{1.0e7, 0.3, 0.5, 0.3}, {3.0e7, 0.4, 0.7, 0.5}};

// A container [0, 10 mm]^3 (normals inwards) and an obstacle [3, 7 mm]^3 inside it (outwards).
std::vector<TriangleMesh> meshes() {
    return {box_mesh(Vec3::Zero(), Vec3::Constant(10e-3), false),
            box_mesh(Vec3::Constant(3e-3), Vec3::Constant(7e-3), true)};
}

MeshWallTerm term(const std::vector<TriangleMesh>& m, const ContactMaterial& wall,
                  const std::vector<ContactMaterial>& spheres) {
    std::vector<MeshWall> w;
    for (const TriangleMesh& mesh : m) w.push_back(MeshWall{mesh, wall, {}});
    return MeshWallTerm(std::move(w), spheres, 1.0);
}

struct Touch {
    const char* what;
    Vec3 centre;
    bool one_contact;  ///< touches one feature (a face, a convex edge or vertex)
};
// Spheres overlapping by delta at each kind of feature.
std::vector<Touch> touches(double delta) {
    const double d = radius - delta;
    const Vec3 top(4.3e-3, 5.6e-3, 7e-3);      // on the obstacle's top face, off its vertices
    const Vec3 edge(4.3e-3, 7e-3, 7e-3);       // on its edge along x at y = z = 7 mm
    const Vec3 corner = Vec3::Constant(7e-3);  // its corner
    return {{"obstacle face", top + d * Vec3::UnitZ(), true},
            {"obstacle face vertex", Vec3(5e-3, 5e-3, 7e-3 + d), true},  // 4 triangles meet
            {"obstacle edge", edge + d * Vec3(0.0, 0.6, 0.8), true},
            {"obstacle corner", corner + d * Vec3(0.5, 0.6, 0.62).normalized(), true},
            {"container floor", Vec3(1.7e-3, 8.1e-3, d), false},
            {"container edge", Vec3(1.7e-3, d, d), false},
            {"container corner", Vec3(d, d, d), false}};
}

Particles one_sphere(const Vec3& x) {
    Particles p;
    p.add(x, radius, density, 0, 0);
    return p;
}

// Every touch of touches() at two overlaps, jittered, moving and spinning, two materials.
Particles scattered(Random& rng) {
    Particles p;
    int k = 0;
    for (const double delta : {1e-5, 4e-5})
        for (const Touch& t : touches(delta)) {
            p.add(t.centre + rng.vector(0.02 * radius), radius, density, k, k % 2);
            p.velocity[k] = rng.vector(0.2);
            p.angular_velocity[k] = rng.vector(200.0);
            ++k;
        }
    return p;
}

struct WallEvaluation {
    Evaluation e;
    std::vector<Vec3> wall_forces;
};

WallEvaluation two_steps(const std::vector<TriangleMesh>& m, Particles p,
                         const WallMotion& motion = {}) {
    std::vector<MeshWall> w;
    for (const TriangleMesh& mesh : m) w.push_back(MeshWall{mesh, damped_wall, motion});
    MeshWallTerm t(std::move(w), damped_spheres, 1.0);
    evaluate(t, p, dt);
    for (std::size_t k = 0; k < p.size(); ++k) p.position[k] += dt * p.velocity[k];
    WallEvaluation out{evaluate(t, p, dt, dt), t.wall_forces()};
    return out;
}

std::vector<TriangleMesh> rotated(std::vector<TriangleMesh> m, const Mat3& R, const Vec3& c) {
    for (TriangleMesh& mesh : m)
        for (Vec3& x : mesh.vertices) x = c + R * (x - c);
    return m;
}

// The same surfaces stored otherwise: vertices permuted, triangles permuted, and each
// triangle's vertices turned cyclically (the winding, hence the normal, kept).
std::vector<TriangleMesh> reordered(std::vector<TriangleMesh> m, Random& rng) {
    for (TriangleMesh& mesh : m) {
        const std::vector<std::size_t> vperm = permutation(mesh.vertices.size(), rng);
        std::vector<Vec3> vertices(mesh.vertices.size());
        for (std::size_t k = 0; k < vperm.size(); ++k) vertices[vperm[k]] = mesh.vertices[k];
        const std::vector<std::size_t> tperm = permutation(mesh.triangles.size(), rng);
        std::vector<std::array<int, 3>> triangles(mesh.triangles.size());
        for (std::size_t t = 0; t < tperm.size(); ++t) {
            std::array<int, 3> tri = mesh.triangles[t];
            for (int& v : tri) v = static_cast<int>(vperm[static_cast<std::size_t>(v)]);
            const int turn = static_cast<int>(t % 3);
            triangles[tperm[t]] = {tri[turn], tri[(turn + 1) % 3], tri[(turn + 2) % 3]};
        }
        mesh.vertices = vertices;
        mesh.triangles = triangles;
    }
    return m;
}

}  // namespace

TEST_CASE(
    "mesh wall: the normal force is minus the gradient of the Hertz energy at faces, "
    "edges and corners",
    "[wall][mesh][gradient]") {
    // h = 1e-4 delta: truncation (h / delta)^2 ~ 1e-8 of the force, round-off ~1e-12.
    constexpr double fd_tolerance = 1e-6;
    constexpr double round_off = 1e-14;  // torque of forces through the centre, r F
    for (const double delta : {2e-6, 3e-5}) {
        for (const Touch& touch : touches(delta)) {
            INFO(touch.what << ", delta = " << delta);
            check_force_is_energy_gradient([&] { return term(meshes(), elastic, {elastic}); },
                                           one_sphere(touch.centre), dt, 1e-4 * delta, fd_tolerance,
                                           round_off, radius);
        }
    }
}

TEST_CASE(
    "mesh wall: tangential force and torque are minus the spring energy's gradient in the "
    "slip",
    "[wall][mesh][gradient]") {
    // As for sphere contacts (sphere_contact_gradient_test.cpp): quadratic in the slip, exact
    // central differences but for the round-off of the Hertz energy over h. One-contact
    // touches, whose normal is the direction of the Hertz force.
    constexpr double fd_tolerance = 1e-7;
    Random rng(251);
    const double delta = 2e-5;
    for (const Touch& touch : touches(delta)) {
        if (!touch.one_contact) continue;
        INFO(touch.what);
        Particles p0 = one_sphere(touch.centre);
        const double v = 0.01 * delta / dt;  // sticking: k_t |xi| < mu F_n
        p0.velocity[0] = rng.vector(v);
        p0.angular_velocity[0] = rng.vector(v / radius);
        const Vec3 n = [&] {  // the contact normal: the direction of the Hertz force
            MeshWallTerm t = term(meshes(), elastic, {elastic});
            return evaluate(t, one_sphere(touch.centre), dt).ft.force[0].normalized();
        }();
        check_slip_is_spring_gradient([&] { return term(meshes(), elastic, {elastic}); }, p0, n, dt,
                                      1e-3 * v, fd_tolerance, radius);
    }
}

TEST_CASE("mesh wall: a rigid rotation of meshes and spheres rotates forces and keeps the energy",
          "[wall][mesh][invariance]") {
    constexpr double round_off = 1e-12;  // closest points and a contact on rotated inputs
    Random rng(252);
    const Particles p = scattered(rng);
    // Fixed, or translating and turning about a point inside the container.
    const bool move = GENERATE(false, true);
    INFO((move ? "moving" : "fixed") << " meshes");
    const WallMotion motion =
        move ? WallMotion{Vec3(0.01, 0.0, -0.02), Vec3(0.0, 0.5, 1.0), Vec3::Constant(5e-3)}
             : WallMotion{};
    const WallEvaluation e0 = two_steps(meshes(), p, motion);
    REQUIRE(e0.e.energy.potential > 0.0);
    const double F = max_norm(e0.e.ft.force), T = max_norm(e0.e.ft.torque);
    for (int trial = 0; trial < 3; ++trial) {
        const Mat3 R = rng.rotation().toRotationMatrix();
        const Vec3 c = rng.vector(0.01);
        const WallMotion turned_motion{R * motion.velocity, R * motion.angular_velocity,
                                       c + R * (motion.centre - c)};
        const WallEvaluation e1 =
            two_steps(rotated(meshes(), R, c), rotated(p, R, c), move ? turned_motion : motion);
        for (std::size_t k = 0; k < p.size(); ++k) {
            INFO("sphere " << k);
            CHECK((e1.e.ft.force[k] - R * e0.e.ft.force[k]).norm() <= round_off * F);
            CHECK((e1.e.ft.torque[k] - R * e0.e.ft.torque[k]).norm() <= round_off * T);
        }
        for (std::size_t w = 0; w < 2; ++w)
            CHECK((e1.wall_forces[w] - R * e0.wall_forces[w]).norm() <= round_off * F * p.size());
        CHECK(e1.e.energy.potential == Approx(e0.e.energy.potential).epsilon(round_off));
        CHECK(e1.e.energy.dissipation == Approx(e0.e.energy.dissipation).epsilon(1e-9));
        CHECK(e1.e.energy.work == Approx(e0.e.energy.work).epsilon(1e-9));
    }
    if (move) CHECK(e0.e.energy.work != 0.0);
}

TEST_CASE("mesh wall: permuting spheres, triangles and vertices changes only the labels",
          "[wall][mesh][invariance]") {
    // Another triangle of a shared edge or vertex may compute its contact: round-off.
    constexpr double round_off = 1e-12;
    Random rng(253);
    const Particles p = scattered(rng);
    const WallEvaluation e0 = two_steps(meshes(), p);
    const double F = max_norm(e0.e.ft.force), T = max_norm(e0.e.ft.torque);
    for (int trial = 0; trial < 3; ++trial) {
        const std::vector<std::size_t> perm = permutation(p.size(), rng);
        const WallEvaluation e1 = two_steps(reordered(meshes(), rng), permuted(p, perm));
        for (std::size_t k = 0; k < p.size(); ++k) {
            INFO("sphere " << k);
            CHECK((e1.e.ft.force[perm[k]] - e0.e.ft.force[k]).norm() <= round_off * F);
            CHECK((e1.e.ft.torque[perm[k]] - e0.e.ft.torque[k]).norm() <= round_off * T);
        }
        for (std::size_t w = 0; w < 2; ++w)
            CHECK((e1.wall_forces[w] - e0.wall_forces[w]).norm() <= round_off * F * p.size());
        CHECK(e1.e.energy.potential == Approx(e0.e.energy.potential).epsilon(round_off));
    }
}

TEST_CASE("mesh wall: the force on each wall is minus the force of the spheres touching it",
          "[wall][mesh][balance]") {
    constexpr double round_off = 1e-13;  // sums of the contact forces in another order
    Random rng(254);
    const Particles p = scattered(rng);
    const std::vector<TriangleMesh> m = meshes();
    const bool move = GENERATE(false, true);
    INFO((move ? "moving" : "fixed") << " meshes");
    const WallMotion motion =
        move ? WallMotion{Vec3(0.01, 0.0, -0.02), Vec3(0.0, 0.5, 1.0), Vec3::Constant(5e-3)}
             : WallMotion{};
    for (std::size_t w = 0; w < m.size(); ++w) {
        INFO("wall " << w);
        const WallEvaluation e = two_steps({m[w]}, p, motion);
        Vec3 on_spheres = Vec3::Zero();
        double scale = 0.0;
        for (const Vec3& f : e.e.ft.force) {
            on_spheres += f;
            scale += f.norm();
        }
        REQUIRE(scale > 0.0);
        CHECK((e.wall_forces[0] + on_spheres).norm() <= round_off * scale);
    }
}
