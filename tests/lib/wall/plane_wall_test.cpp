// A sphere against an infinite plane wall (DESIGN.md §4, §7): the contact force is normal when
// there is no tangential motion, a dropped sphere rebounds with the restitution coefficient, and a
// sphere resting under gravity sits at the Hertz static overlap.

#include "lib/wall/plane_wall.hpp"

#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <iostream>
#include <memory>
#include <vector>

#include "lib/force/gravity.hpp"
#include "lib/simulation.hpp"

using namespace fiberdem;

namespace {

const ContactMaterial sphere_material{1.0e7, 0.3, 0.5, 0.5};
const ContactMaterial wall_material{1.0e7, 0.3, 0.5, 0.5};
constexpr double radius = 1.0e-3;   // [m]
constexpr double density = 2500.0;  // [kg/m^3]
const Vec3 g(0.0, 0.0, -9.81);      // [m/s^2]

std::unique_ptr<PlaneWallTerm> floor_term(const Vec3& normal, double v_impact) {
    return std::make_unique<PlaneWallTerm>(
        std::vector<PlaneWall>{PlaneWall{Vec3::Zero(), normal, wall_material}},
        std::vector<ContactMaterial>{sphere_material}, v_impact);
}

Particles one_sphere(const Vec3& x, const Vec3& v) {
    Particles p;
    p.add(x, radius, density, 0, 0);
    p.velocity[0] = v;
    return p;
}

}  // namespace

TEST_CASE("plane wall: without tangential motion the force on the sphere is normal",
          "[wall][contact]") {
    // Round-off of a few flops.
    constexpr double round_off = 1e-13;
    const Vec3 normal = Vec3(0.3, -0.4, 1.0).normalized();  // a tilted wall through the origin
    auto wall = floor_term(normal, 1.0);
    for (const double v_n : {-0.5, 0.0, 0.01}) {
        // Centre 0.9 r from the plane (overlap 0.1 r), moving along the normal only, no spin.
        Particles p = one_sphere(0.9 * radius * normal, v_n * normal);
        ForceTorque ft;
        ft.reset(1);
        wall->compute(p, ft, StepContext{0.0, 1e-7});
        const Vec3 F = ft.force[0];
        INFO("v_n = " << v_n);
        REQUIRE(F.norm() > 0.0);
        CHECK((F - F.dot(normal) * normal).norm() <= round_off * F.norm());
        CHECK(F.dot(normal) > 0.0);
        CHECK(ft.torque[0].norm() <= round_off * F.norm() * radius);
        CHECK((wall->wall_forces()[0] + F).norm() <= round_off * F.norm());
    }
    // Out of contact: nothing.
    Particles p = one_sphere(1.01 * radius * normal, -normal);
    ForceTorque ft;
    ft.reset(1);
    wall->compute(p, ft, StepContext{0.0, 1e-7});
    CHECK(ft.force[0] == Vec3::Zero());
}

TEST_CASE("plane wall: a sphere dropped on the wall rebounds with e = 0.5 within 5 %",
          "[wall][contact][restitution]") {
    // LIGGGHTS' damping gamma_n = -2 sqrt(5/6) beta sqrt(S_n m*) ~ delta^(1/4) gives Hertz a
    // speed-independent restitution; integrating m delta'' = -F_n(delta, delta') to convergence
    // (RK4) gives the nominal e to 1e-6. 5 % is the design's tolerance; gravity during the contact
    // (g t_c / v_in = 2e-3) and the step (t_c / 1000) account for far less.
    constexpr double restitution_tol = 0.05;
    const double v_in = 1.0;
    Particles p = one_sphere(Vec3(0.0, 0.0, radius + 1e-6), Vec3(0.0, 0.0, -v_in));
    std::vector<std::unique_ptr<ForceTerm>> terms;
    terms.push_back(std::make_unique<GravityTerm>(g));
    terms.push_back(floor_term(Vec3::UnitZ(), v_in));
    // A thousandth of the collision time resolves the impact far below the 5 % asked.
    const auto limits = terms[1]->time_step_limits(p);
    REQUIRE(limits.size() == 2);
    const double t_c = 20.0 * limits[1].dt;
    Simulation sim(p, std::move(terms), t_c / 1000.0, 0.0);

    double v_before = 0.0, v_after = 0.0;
    bool touched = false;
    while (sim.time() < 5.0 * t_c) {
        const double v = p.velocity[0].z();
        sim.step();
        const bool in_contact = p.position[0].z() < radius;
        if (!touched && in_contact) {
            touched = true;
            v_before = v;
        }
        if (touched && !in_contact) {
            v_after = p.velocity[0].z();
            break;
        }
    }
    REQUIRE(touched);
    REQUIRE(v_after > 0.0);
    const double e = -v_after / v_before;
    std::cout << "[measured] sphere on plane, e = 0.5: restitution " << e << " (contact time "
              << t_c << " s estimated)\n";
    CHECK(e == Approx(0.5).epsilon(restitution_tol));
}

TEST_CASE("plane wall: a sphere at rest under gravity settles at the Hertz static overlap",
          "[wall][contact][static]") {
    // The equilibrium F(delta) = m g does not depend on dt; after 50 damping times the remaining
    // oscillation is e^-50 of the initial: 1 % is the design's tolerance.
    constexpr double overlap_tol = 0.01;
    Particles p = one_sphere(Vec3(0.0, 0.0, radius), Vec3::Zero());
    std::vector<std::unique_ptr<ForceTerm>> terms;
    terms.push_back(std::make_unique<GravityTerm>(g));
    terms.push_back(floor_term(Vec3::UnitZ(), 0.01));
    Simulation sim(p, std::move(terms), 1e-5, 0.0);
    while (sim.time() < 0.05) sim.step();
    REQUIRE_FALSE(sim.divergence());

    const double Y_star =
        1.0 / ((1.0 - 0.3 * 0.3) / sphere_material.E + (1.0 - 0.3 * 0.3) / wall_material.E);
    const double m = p.mass[0];
    // m g = 4/3 Y* sqrt(R) delta^(3/2) with R = r for a plane.
    const double delta = std::pow(3.0 * m * 9.81 / (4.0 * Y_star * std::sqrt(radius)), 2.0 / 3.0);
    const double overlap = radius - p.position[0].z();
    std::cout << "[measured] resting sphere: overlap " << overlap << " m, Hertz " << delta
              << " m\n";
    CHECK(overlap == Approx(delta).epsilon(overlap_tol));
    CHECK(std::abs(p.velocity[0].z()) <= 1e-6 * std::sqrt(9.81 * delta));
}
