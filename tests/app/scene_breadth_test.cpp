// Tapered and two-material fibers, touching spacing, maxDistanceBondFactor and loose spheres
// (issue 21): the scene keys and CSV columns through app/scene.cpp and app/build_model.cpp, with
// numbers against the seed's formulas (DESIGN.md §3.1) and conservation laws.

#include <catch2/catch.hpp>
#include <cmath>
#include <iostream>
#include <string>

#include "app/build_model.hpp"
#include "app/scene.hpp"
#include "app/verify/linearised.hpp"
#include "lib/simulation.hpp"
#include "tests/app/temp_dir.hpp"

using fiberdem::test::TempDir;
using namespace fiberdem;
using namespace fiberdem::app;
using Catch::Matchers::Contains;

namespace {

/// Two fiber materials of different Y, nu and density, and no gravity.
const std::string head = R"(
[simulation]
duration = 0.01
gravity = [0.0, 0.0, 0.0]
bending = "off"

[materials.a]
density = 1000.0
fiberStiffnessYM = 1.0e7
fiberPoissonsRatio = 0.3

[materials.b]
density = 1500.0
fiberStiffnessYM = 3.0e7
fiberPoissonsRatio = 0.4
)";

/// The relative difference of two numbers.
double relative(double a, double b) { return std::abs(a / b - 1.0); }

/// The modal frequency [rad/s] of `lin` nearest to omega.
double nearest_mode(const UndampedModes& modes, double omega) {
    double best = 0.0;
    for (long k = 0; k < modes.omega().size(); ++k)
        if (std::abs(modes.omega()[k] - omega) < std::abs(best - omega)) best = modes.omega()[k];
    return best;
}

/// Linearised modal analysis: the central differences of K are Richardson-extrapolated (error
/// O(h^4) at h = 1e-4 s_0) and the eigen solve adds round-off: 1e-9 relative, as verify's pair.
constexpr double modal_tolerance = 1e-9;
/// Coefficients from a handful of operations on the inputs.
constexpr double round_off = 1e-12;

}  // namespace

TEST_CASE("unequal bonded pair: axial and shear frequencies follow the seed's formulas") {
    TempDir dir;
    // r_i = 0.5 mm of material a, r_j = 0.7 mm of b, touching: s_0 = r_i + r_j.
    dir.write("pair.csv",
              "fiber,x,y,z,radius,material\n"
              "1,0,0,0,0.5e-3,a\n"
              "1,1.2e-3,0,0,0.7e-3,b\n");
    const Scene scene = load_scene(dir.write("scene.toml", head + R"(
[[fibers]]
file = "pair.csv"
material = "a"
radius = 1.0e-3
spacing = "touching"
)"));
    Model model = build_model(scene);
    REQUIRE(model.particles.size() == 2);
    REQUIRE(model.bonds.size() == 1);
    const double r_i = 0.5e-3, r_j = 0.7e-3, s_0 = r_i + r_j;
    CHECK(model.particles.radius == std::vector<double>{r_i, r_j});
    CHECK(model.particles.material == std::vector<std::int32_t>{0, 1});
    CHECK(relative(model.bonds.s_0[0], s_0) < round_off);

    // DESIGN.md §3.1, by hand.
    const double Y_star = 1.0 / ((1.0 - 0.3 * 0.3) / 1.0e7 + (1.0 - 0.4 * 0.4) / 3.0e7);
    const double G_star =
        1.0 / (2.0 * (2.0 - 0.3) * (1.0 + 0.3) / 1.0e7 + 2.0 * (2.0 - 0.4) * (1.0 + 0.4) / 3.0e7);
    const double r_star = r_i * r_j / (r_i + r_j);
    const double A = pi * r_star * r_star;
    const double k_n = Y_star * A / s_0, k_t = G_star * A / s_0;
    const double m_i = 1000.0 * 4.0 / 3.0 * pi * std::pow(r_i, 3);
    const double m_j = 1500.0 * 4.0 / 3.0 * pi * std::pow(r_j, 3);
    const double I_i = 0.4 * m_i * r_i * r_i, I_j = 0.4 * m_j * r_j * r_j;
    const double m_star = m_i * m_j / (m_i + m_j);
    // The shear spring acts at the contact point: levers l = s_0 r / (r_i + r_j) = r (touching).
    const double l_i = s_0 * r_i / (r_i + r_j), l_j = s_0 * r_j / (r_i + r_j);
    const double omega_n = std::sqrt(k_n / m_star);
    const double omega_t =
        std::sqrt(k_t * (1.0 / m_i + 1.0 / m_j + l_i * l_i / I_i + l_j * l_j / I_j));

    const BondStiffness c = model.bonds.stiffness(0);
    CHECK(relative(c.k_n, k_n) < round_off);
    CHECK(relative(c.k_t, k_t) < round_off);
    CHECK(relative(model.bonds.coeff(0).m_star, m_star) < round_off);
    CHECK(relative(model.bonds.rest(0).l_i, l_i) < round_off);
    CHECK(relative(model.bonds.rest(0).l_j, l_j) < round_off);
    // The default maxDistanceBondFactor with touching spacing: 1.1 times the rest length.
    CHECK(relative(model.bonds.coeff(0).s_max, 1.1 * s_0) < round_off);

    auto terms = assemble_terms(scene, model);
    const Linearised lin = linearise(model.particles, terms, linearise_step * s_0, linearise_step);
    const UndampedModes modes(lin);
    const double axial = nearest_mode(modes, omega_n), shear = nearest_mode(modes, omega_t);
    std::cout << "[measured] unequal pair: axial " << axial << " rad/s (seed " << omega_n
              << ", relative " << relative(axial, omega_n) << "), shear " << shear
              << " rad/s (seed " << omega_t << ", relative " << relative(shear, omega_t) << ")\n";
    CHECK(relative(axial, omega_n) < modal_tolerance);
    CHECK(relative(shear, omega_t) < modal_tolerance);
}

TEST_CASE("tapered fiber: each bond has the coefficients of its own two spheres") {
    TempDir dir;
    // r from 1 mm to 0.5 mm along 20 mm, one material: Y* = Y / (2 (1 - nu^2)).
    dir.write("taper.csv", "fiber,x,y,z,radius\n1,0,0,0,1e-3\n1,0.02,0,0,0.5e-3\n");
    const Scene scene = load_scene(dir.write("scene.toml", head + R"(
[[fibers]]
file = "taper.csv"
material = "b"
radius = 1.0
spacing = "touching"
maxDistanceBondFactor = 1.3
)"));
    const Model model = build_model(scene);
    const Particles& p = model.particles;
    REQUIRE(model.bonds.size() == p.size() - 1);
    REQUIRE(p.size() > 10);
    const double Y_star = 3.0e7 / (2.0 * (1.0 - 0.4 * 0.4));
    for (std::size_t b = 0; b < model.bonds.size(); ++b) {
        INFO("bond " << b);
        const double r_i = p.radius[b], r_j = p.radius[b + 1];
        // r(x) = 1 mm - x / 40 along the curve, chords r_i + r_j.
        CHECK(std::abs(r_j - (1e-3 - p.position[b + 1].x() / 40.0)) < round_off * 1e-3);
        const double s_0 = r_i + r_j;
        CHECK(relative(model.bonds.s_0[b], s_0) < round_off);
        const double r_star = r_i * r_j / (r_i + r_j);
        CHECK(relative(model.bonds.stiffness(b).k_n, Y_star * pi * r_star * r_star / s_0) <
              round_off);
        CHECK(relative(model.bonds.rest(b).l_i, r_i) < round_off);
        CHECK(relative(model.bonds.coeff(b).s_max, 1.3 * s_0) < round_off);
    }
}

TEST_CASE("loose spheres and fibers together conserve linear and angular momentum") {
    TempDir dir;
    // A fiber of 6 spheres flying along +x, spinning, into a cluster of loose spheres of two
    // sizes and two materials, some spinning. No gravity, no walls: only bonds and contacts.
    dir.write("fiber.csv",
              "fiber,x,y,z,vx,vy,vz,wx,wy,wz\n"
              "1,-0.010,0.0002,0,2,0,0,0,0,50\n"
              "1,-0.005,0.0002,0,2,0,0,0,0,-50\n");
    dir.write("bed.csv",
              "x,y,z,radius,material,wx,wy,wz\n"
              "0.0015,0,0,1.0e-3,a,0,0,0\n"
              "0.0040,0.0005,0,1.2e-3,b,10,0,0\n"
              "0.0015,0.0021,0.0003,0.8e-3,b,0,0,0\n"
              "0.0060,-0.0012,0.0002,1.0e-3,a,0,20,0\n");
    const Scene scene = load_scene(dir.write("scene.toml", head + R"(
[[fibers]]
file = "fiber.csv"
material = "a"
radius = 0.5e-3
spacing = 1.0e-3

[[spheres]]
file = "bed.csv"
material = "a"
)"));
    Model model = build_model(scene);
    const Particles& p = model.particles;
    REQUIRE(model.fibers.size() == 1);
    REQUIRE(p.size() == 6 + 4);
    for (std::size_t i = 6; i < p.size(); ++i) CHECK(p.fiber_id[i] == -1);
    CHECK(p.radius[7] == 1.2e-3);
    CHECK(p.material[7] == 1);
    CHECK(p.angular_velocity[7] == Vec3(10, 0, 0));
    CHECK(p.angular_velocity[0] == Vec3(0, 0, 50));  // the spin columns of the curve file

    auto terms = assemble_terms(scene, model);
    std::vector<TimeStepLimit> limits;
    for (const auto& t : terms) {
        const auto l = t->time_step_limits(p);
        limits.insert(limits.end(), l.begin(), l.end());
    }
    const double dt = 0.5 * governing_limit(limits)->dt;
    const Momentum before = momentum(p);
    const Vec3 fiber_before = 6.0 * p.mass[0] * Vec3(2, 0, 0);
    Simulation sim(model.particles, std::move(terms), dt, energy_floor(scene, model));
    const double duration = 0.006;  // the fiber's front reaches the bed at 2 ms
    while (sim.time() < duration) sim.step();
    REQUIRE_FALSE(sim.divergence());
    const Momentum after = momentum(sim.particles());
    Vec3 fiber_after = Vec3::Zero();
    for (std::size_t i = 0; i < 6; ++i) fiber_after += p.mass[i] * p.velocity[i];
    const double scale = before.linear.norm();
    std::cout << "[measured] fiber momentum " << fiber_before.x() << " -> " << fiber_after.x()
              << " kg m/s; total drift " << (after.linear - before.linear).norm() / scale
              << " (linear), " << (after.angular - before.angular).norm()
              << " kg m^2/s (angular)\n";
    // The collisions took a large part of the fiber's momentum, so the test can fail.
    CHECK(fiber_after.x() < 0.8 * fiber_before.x());
    // Round-off of ~1e4 steps of pairwise equal and opposite forces.
    CHECK((after.linear - before.linear).norm() < 1e-12 * scale);
    CHECK((after.angular - before.angular).norm() < 1e-12 * scale * 0.01);
}

TEST_CASE("a material of loose spheres needs only the contact's modulus and ratio") {
    TempDir dir;
    dir.write("bed.csv", "x,y,z\n0,0,0.01\n");
    const Scene scene = load_scene(dir.write("scene.toml", R"([simulation]
duration = 1e-3

[materials.sand]
density = 2600.0
youngsModulus = 5e7
poissonsRatio = 0.25

[materials.straw]
density = 1000.0
fiberStiffnessYM = 1e7
fiberPoissonsRatio = 0.3
youngsModulus = 2e7

[[spheres]]
file = "bed.csv"
material = "sand"
radius = 1e-3
)"));
    REQUIRE(scene.materials.size() == 2);
    // Each pair defaults to the other: sand's bond modulus is its contact modulus, straw's
    // contact ratio its bond ratio.
    CHECK(scene.materials[0].fiber.Y == 5e7);
    CHECK(scene.materials[0].fiber.nu == 0.25);
    CHECK(scene.materials[1].contact.E == 2e7);
    CHECK(scene.materials[1].contact.nu == 0.3);
    // Neither modulus: the bond's is named as missing.
    const auto bad = dir.write("bad.toml", R"([simulation]
duration = 1e-3
[materials.sand]
density = 2600.0
poissonsRatio = 0.25
[[spheres]]
file = "bed.csv"
material = "sand"
radius = 1e-3
)");
    CHECK_THROWS_WITH(load_scene(bad),
                      Catch::Contains("materials.sand.fiberStiffnessYM: missing required key"));
}
