// Plane and rectangle walls against STYLE.md §7: the normal force is minus the gradient of the
// Hertz energy in the sphere centre (plane, rectangle face, edge and corner), the tangential
// force and torque minus the spring energy's gradient in the contact point's slip, a rigid
// rotation of walls and spheres rotates every force and keeps the energy, permuting the spheres
// changes only labels, and the force on each wall is minus the spheres' force.

#include <catch2/catch.hpp>
#include <cmath>
#include <vector>

#include "lib/wall/plane_wall.hpp"
#include "tests/lib/term_checks.hpp"
#include "tests/lib/test_support.hpp"

using namespace fiberdem;
using namespace fiberdem::test;

namespace {

constexpr double radius = 1.0e-3;   // [m]
constexpr double density = 2500.0;  // [kg/m^3]
constexpr double dt = 1.0e-6;       // [s]
// e = 1: no dashpots, the force is the elastic one alone.
const ContactMaterial elastic{1.0e7, 0.3, 1.0, 0.5};
const ContactMaterial damped_wall{2.0e7, 0.25, 0.6, 0.4};
const std::vector<ContactMaterial> damped_spheres{{1.0e7, 0.3, 0.5, 0.3}, {3.0e7, 0.4, 0.7, 0.5}};

PlaneWallTerm term(const std::vector<PlaneWall>& walls, const std::vector<ContactMaterial>& m) {
    return PlaneWallTerm(walls, m, 1.0);
}

const Vec3 tilted = Vec3(0.3, -0.4, 1.0).normalized();
const Vec3 in_plane = tilted.unitOrthogonal();

// A tilted plane through the origin, and a rectangle 4 mm x 2 mm centred at (0.01, 0, 0).
std::vector<PlaneWall> walls(const ContactMaterial& m) {
    return {PlaneWall{Vec3::Zero(), tilted, m},
            rectangle_wall(Vec3(0.01, 0.0, 0.0), tilted, in_plane, 2.0e-3, 1.0e-3, m)};
}

// The point of the tilted plane (through the origin) nearest to x.
Vec3 on_the_plane(const Vec3& x) { return x - x.dot(tilted) * tilted; }

// Where a sphere overlapping by delta touches: the plane's face, and the rectangle's face, an
// edge (beyond half_u along the axis) and a corner, each from the +normal side.
struct Touch {
    const char* what;
    Vec3 centre;
};
std::vector<Touch> touches(double delta) {
    const Vec3 v = tilted.cross(in_plane);
    const Vec3 rc(0.01, 0.0, 0.0);
    const double d = radius - delta;
    const Vec3 out = (in_plane + 0.3 * tilted).normalized();  // from an edge, outwards and up
    const Vec3 corner_dir = (in_plane + v + tilted).normalized();
    const Vec3 on_plane = on_the_plane(Vec3(-0.01, 0.002, 0.0));
    return {{"plane face", on_plane + d * tilted},
            {"rectangle face", rc + 0.5e-3 * in_plane - 0.3e-3 * v + d * tilted},
            {"rectangle edge", rc + 2.0e-3 * in_plane + 0.2e-3 * v + d * out},
            {"rectangle corner", rc + 2.0e-3 * in_plane + 1.0e-3 * v + d * corner_dir}};
}

Particles one_sphere(const Vec3& x) {
    Particles p;
    p.add(x, radius, density, 0, 0);
    return p;
}

// Spheres near both walls (some touching, some not), moving and spinning, two materials.
Particles scattered(Random& rng) {
    Particles p;
    const Vec3 v = tilted.cross(in_plane);
    for (int k = 0; k < 24; ++k) {
        // Half at the plane (its point nearest to x = -1 cm), half at the rectangle's centre.
        const Vec3 base = k < 12 ? on_the_plane(Vec3(-0.01, 0.0, 0.0)) : Vec3(0.01, 0.0, 0.0);
        const Vec3 x = base + rng.uniform(-2.5e-3, 2.5e-3) * in_plane +
                       rng.uniform(-1.5e-3, 1.5e-3) * v + rng.uniform(0.97, 1.01) * radius * tilted;
        p.add(x, radius, density, k, k % 2);
        p.velocity[k] = rng.vector(0.2);
        p.angular_velocity[k] = rng.vector(200.0);
    }
    return p;
}

struct WallEvaluation {
    Evaluation e;
    std::vector<Vec3> wall_forces;
};

// Two evaluations of a fresh term, the spheres moved by v dt between them.
WallEvaluation two_steps(const std::vector<PlaneWall>& w, Particles p) {
    PlaneWallTerm t = term(w, damped_spheres);
    evaluate(t, p, dt);
    for (std::size_t k = 0; k < p.size(); ++k) p.position[k] += dt * p.velocity[k];
    WallEvaluation out{evaluate(t, p, dt, dt), {}};
    out.wall_forces = t.wall_forces();
    return out;
}

std::vector<PlaneWall> rotated(std::vector<PlaneWall> w, const Mat3& R, const Vec3& c) {
    for (PlaneWall& x : w) {
        x.point = c + R * (x.point - c);
        x.normal = R * x.normal;
        x.axis = R * x.axis;
        x.motion.velocity = R * x.motion.velocity;
        x.motion.angular_velocity = R * x.motion.angular_velocity;
        x.motion.centre = c + R * (x.motion.centre - c);
    }
    return w;
}

// The walls of walls(m), moving: translating and turning about a point off them.
std::vector<PlaneWall> moving(std::vector<PlaneWall> w) {
    for (PlaneWall& x : w)
        x.motion = WallMotion{Vec3(0.0, 0.1, -0.05), Vec3(1.0, 0.0, 2.0), Vec3(0.002, -0.001, 0.0)};
    return w;
}

}  // namespace

TEST_CASE(
    "plane wall: the normal force is minus the gradient of the Hertz energy, at faces, "
    "edges and corners",
    "[wall][gradient]") {
    // h = 1e-4 delta: truncation (h / delta)^2 ~ 1e-8 of the force, round-off ~1e-12.
    constexpr double fd_tolerance = 1e-6;
    constexpr double round_off = 1e-14;  // torque of a force through the centre, r F
    for (const double delta : {2e-6, 3e-5}) {
        for (const Touch& touch : touches(delta)) {
            INFO(touch.what << ", delta = " << delta);
            check_force_is_energy_gradient([&] { return term(walls(elastic), {elastic}); },
                                           one_sphere(touch.centre), dt, 1e-4 * delta, fd_tolerance,
                                           round_off, radius);
        }
    }
}

TEST_CASE(
    "plane wall: tangential force and torque are minus the spring energy's gradient in "
    "the slip",
    "[wall][gradient]") {
    // As for sphere contacts: from xi = 0, one evaluation's spring energy 1/2 k_t |v_t dt|^2 is
    // quadratic in the velocities; exact central differences but for the round-off of the
    // Hertz energy over h.
    constexpr double fd_tolerance = 1e-7;
    Random rng(241);
    const double delta = 2e-5;
    for (const Touch& touch : touches(delta)) {
        INFO(touch.what);
        Particles p0 = one_sphere(touch.centre);
        const double v = 0.01 * delta / dt;  // sticking: k_t |xi| < mu F_n
        p0.velocity[0] = rng.vector(v);
        p0.angular_velocity[0] = rng.vector(v / radius);
        const Vec3 n = [&] {  // the contact normal: the direction of the Hertz force
            PlaneWallTerm t = term(walls(elastic), {elastic});
            return evaluate(t, one_sphere(touch.centre), dt).ft.force[0].normalized();
        }();
        check_slip_is_spring_gradient([&] { return term(walls(elastic), {elastic}); }, p0, n, dt,
                                      1e-3 * v, fd_tolerance, radius);
    }
}

TEST_CASE("plane wall: a rigid rotation of walls and spheres rotates forces and keeps the energy",
          "[wall][invariance]") {
    constexpr double round_off = 1e-12;  // a few flops per contact, on rotated inputs
    Random rng(242);
    const Particles p = scattered(rng);
    const bool move = GENERATE(false, true);
    INFO((move ? "moving" : "fixed") << " walls");
    const std::vector<PlaneWall> w = move ? moving(walls(damped_wall)) : walls(damped_wall);
    const WallEvaluation e0 = two_steps(w, p);
    REQUIRE(e0.e.energy.potential > 0.0);
    const double F = max_norm(e0.e.ft.force), T = max_norm(e0.e.ft.torque);
    for (int trial = 0; trial < 3; ++trial) {
        const Mat3 R = rng.rotation().toRotationMatrix();
        const Vec3 c = rng.vector(0.01);
        const WallEvaluation e1 = two_steps(rotated(w, R, c), rotated(p, R, c));
        for (std::size_t k = 0; k < p.size(); ++k) {
            CHECK((e1.e.ft.force[k] - R * e0.e.ft.force[k]).norm() <= round_off * F);
            CHECK((e1.e.ft.torque[k] - R * e0.e.ft.torque[k]).norm() <= round_off * T);
        }
        for (std::size_t k = 0; k < w.size(); ++k)
            // A sum of the 24 spheres' forces, each within round_off F (measured 1.2e-12 F).
            CHECK((e1.wall_forces[k] - R * e0.wall_forces[k]).norm() <= round_off * F * 24.0);
        CHECK(e1.e.energy.potential == Approx(e0.e.energy.potential).epsilon(round_off));
        CHECK(e1.e.energy.dissipation == Approx(e0.e.energy.dissipation).epsilon(1e-9));
        CHECK(e1.e.energy.work == Approx(e0.e.energy.work).epsilon(1e-9));
    }
    if (move) CHECK(e0.e.energy.work != 0.0);
}

TEST_CASE("plane wall: permuting the spheres' storage changes only the labels",
          "[wall][invariance]") {
    constexpr double round_off = 1e-13;  // the wall's force: the same sum in another order
    Random rng(243);
    const Particles p = scattered(rng);
    const std::vector<PlaneWall> w = walls(damped_wall);
    const WallEvaluation e0 = two_steps(w, p);
    const double F = max_norm(e0.e.ft.force);
    const std::vector<std::size_t> perm = permutation(p.size(), rng);
    const WallEvaluation e1 = two_steps(w, permuted(p, perm));
    for (std::size_t k = 0; k < p.size(); ++k) {
        CHECK(e1.e.ft.force[perm[k]] == e0.e.ft.force[k]);
        CHECK(e1.e.ft.torque[perm[k]] == e0.e.ft.torque[k]);
    }
    for (std::size_t k = 0; k < w.size(); ++k)
        CHECK((e1.wall_forces[k] - e0.wall_forces[k]).norm() <= round_off * F * p.size());
    CHECK(e1.e.energy.potential == Approx(e0.e.energy.potential).epsilon(round_off));
}

TEST_CASE("plane wall: the force on each wall is minus the force of the spheres touching it",
          "[wall][balance]") {
    constexpr double round_off = 1e-13;  // sums of 24 forces in another order
    Random rng(244);
    const Particles p = scattered(rng);
    const bool move = GENERATE(false, true);
    INFO((move ? "moving" : "fixed") << " walls");
    const std::vector<PlaneWall> w = move ? moving(walls(damped_wall)) : walls(damped_wall);
    for (std::size_t k = 0; k < w.size(); ++k) {
        INFO("wall " << k);
        const WallEvaluation e = two_steps({w[k]}, p);
        Vec3 on_spheres = Vec3::Zero();
        for (const Vec3& f : e.e.ft.force) on_spheres += f;
        REQUIRE(on_spheres.norm() > 0.0);
        CHECK((e.wall_forces[0] + on_spheres).norm() <= round_off * on_spheres.norm() * p.size());
    }
}
