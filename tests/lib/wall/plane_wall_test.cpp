// A sphere against plane walls (DESIGN.md §4, §7): the force is normal without tangential
// motion, a normal impact rebounds with the requested restitution and lasts the Hertz time, a
// resting sphere sits at the Hertz static overlap; rectangles have faces, edges and corners;
// moving walls push with their own velocity and their work enters the energy balance.

#include "lib/wall/plane_wall.hpp"

#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <iostream>
#include <memory>
#include <vector>

#include "lib/contact/hertz_restitution.hpp"
#include "lib/force/gravity.hpp"
#include "lib/simulation.hpp"
#include "lib/wall/wall_contact.hpp"
#include "tests/lib/contact/impact_support.hpp"
#include "tests/lib/test_support.hpp"

using namespace fiberdem;

namespace {

constexpr double radius = 1.0e-3;   // [m]
constexpr double density = 2500.0;  // [kg/m^3]
const Vec3 g(0.0, 0.0, -9.81);      // [m/s^2]

ContactMaterial material(double e, double mu = 0.5) { return ContactMaterial{1.0e7, 0.3, e, mu}; }

std::unique_ptr<PlaneWallTerm> wall_term(const PlaneWall& w, const ContactMaterial& sphere,
                                         double v_impact) {
    return std::make_unique<PlaneWallTerm>(std::vector<PlaneWall>{w},
                                           std::vector<ContactMaterial>{sphere}, v_impact);
}

std::unique_ptr<PlaneWallTerm> floor_term(const Vec3& normal, double v_impact, double e = 0.5) {
    return wall_term(PlaneWall{Vec3::Zero(), normal, material(e)}, material(e), v_impact);
}

Particles one_sphere(const Vec3& x, const Vec3& v) {
    Particles p;
    p.add(x, radius, density, 0, 0);
    p.velocity[0] = v;
    return p;
}

// Y* of the sphere against the wall (both E = 1e7, nu = 0.3).
const double Y_star = 1.0 / (2.0 * (1.0 - 0.3 * 0.3) / 1.0e7);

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
        CHECK(wall->wall_contacts()[0] == 1);
    }
    // Out of contact: nothing.
    Particles p = one_sphere(1.01 * radius * normal, -normal);
    ForceTorque ft;
    ft.reset(1);
    wall->compute(p, ft, StepContext{0.0, 1e-7});
    CHECK(ft.force[0] == Vec3::Zero());
    CHECK(wall->wall_contacts()[0] == 0);
}

TEST_CASE("plane wall: a normal impact rebounds with e = 0.3, 0.5, 0.9 within 1 %",
          "[wall][contact][restitution]") {
    // The damping is calibrated for the model without attraction: the restitution of the exact
    // dynamics is e to 1e-8. 1 % is the tolerance; velocity Verlet at t_c/2000 is within
    // 1e-4 (no gravity, so nothing else acts).
    constexpr double restitution_tol = 0.01;
    const double v_in = 1.0;  // [m/s]
    for (const double e : {0.3, 0.5, 0.9}) {
        Particles p = one_sphere(Vec3(0.0, 0.0, radius + 1e-6), Vec3(0.0, 0.0, -v_in));
        std::vector<std::unique_ptr<ForceTerm>> terms;
        terms.push_back(floor_term(Vec3::UnitZ(), v_in, e));
        const double t_c = test::hertz_contact_time(p.mass[0], radius, Y_star, v_in);
        Simulation sim(p, std::move(terms), t_c / 2000.0, 0.0);
        const auto m = test::run_impact(
            sim, [&] { return radius - p.position[0].z(); }, [&] { return -p.velocity[0].z(); },
            10.0 * t_c);
        REQUIRE(m.complete);
        std::cout << "[measured] sphere on plane, e = " << e << ": restitution " << m.restitution
                  << " (error " << (m.restitution / e - 1.0) * 100.0 << " %)\n";
        CHECK(m.restitution == Approx(e).epsilon(restitution_tol));
        // The duration (overlap > 0, including the coasting after the force has dropped to
        // zero) is the calibration ODE's, in units of t_c / 3.2181.
        const double ode =
            hertz_impact(hertz_beta_for_restitution(e)).duration * t_c / hertz_undamped_duration();
        CHECK(m.duration == Approx(ode).epsilon(1e-3));
    }
}

TEST_CASE("plane wall: an elastic impact lasts the Hertz contact time within 2 %",
          "[wall][contact][restitution]") {
    // e -> 1: no damping. Crossings are interpolated inside the step; t_c/2000 resolves the
    // duration to 1e-6, far below the 2 %.
    constexpr double duration_tol = 0.02;
    const double v_in = 0.5;
    Particles p = one_sphere(Vec3(0.0, 0.0, radius + 1e-6), Vec3(0.0, 0.0, -v_in));
    std::vector<std::unique_ptr<ForceTerm>> terms;
    terms.push_back(floor_term(Vec3::UnitZ(), v_in, 1.0));
    const double t_c = test::hertz_contact_time(p.mass[0], radius, Y_star, v_in);
    Simulation sim(p, std::move(terms), t_c / 2000.0, 0.0);
    const auto m = test::run_impact(
        sim, [&] { return radius - p.position[0].z(); }, [&] { return -p.velocity[0].z(); },
        10.0 * t_c);
    REQUIRE(m.complete);
    std::cout << "[measured] sphere on plane, e = 1: contact time " << m.duration << " s, Hertz "
              << t_c << " s (error " << (m.duration / t_c - 1.0) * 100.0 << " %), restitution "
              << m.restitution << "\n";
    CHECK(m.duration == Approx(t_c).epsilon(duration_tol));
    CHECK(m.restitution == Approx(1.0).epsilon(1e-4));
}

TEST_CASE("plane wall: an oblique, spinning impact with friction keeps the energy balance",
          "[wall][contact][energy]") {
    // The sphere slides, then sticks and rolls off: kinetic + elastic + dissipated stays equal
    // to the initial kinetic energy to the integration error, first order in dt here (the
    // stick-slip switch and the history increment are): 4.6e-5 at t_c / 2000, 1.8e-4 at
    // t_c / 500.
    constexpr double balance_tol = 1e-4;
    const Vec3 v0(0.6, -0.2, -0.5), omega0(0.0, 300.0, 800.0);
    Particles p = one_sphere(Vec3(0.0, 0.0, radius + 1.3e-7), v0);
    p.angular_velocity[0] = omega0;
    const double E_0 =
        0.5 * p.mass[0] * v0.squaredNorm() + 0.5 * p.inertia[0] * omega0.squaredNorm();
    std::vector<std::unique_ptr<ForceTerm>> terms;
    terms.push_back(floor_term(Vec3::UnitZ(), 1.0, 0.5));
    const double t_c = test::hertz_contact_time(p.mass[0], radius, Y_star, 0.5);
    Simulation sim(p, std::move(terms), t_c / 2000.0, 0.0);
    double worst = 0.0;
    while (sim.time() < 2.0 * t_c) {
        sim.step();
        worst = std::max(worst, std::abs(sim.energy().total() - E_0));
    }
    std::cout << "[measured] oblique impact with friction: energy balance error " << worst / E_0
              << " of the kinetic energy, " << sim.energy().dissipated / E_0 << " dissipated\n";
    CHECK(p.velocity[0].z() > 0.0);
    CHECK(sim.energy().dissipated > 0.2 * E_0);
    CHECK(worst <= balance_tol * E_0);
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

    const double m = p.mass[0];
    // m g = 4/3 Y* sqrt(R) delta^(3/2) with R = r for a plane.
    const double delta = std::pow(3.0 * m * 9.81 / (4.0 * Y_star * std::sqrt(radius)), 2.0 / 3.0);
    const double overlap = radius - p.position[0].z();
    std::cout << "[measured] resting sphere: overlap " << overlap << " m, Hertz " << delta
              << " m\n";
    CHECK(overlap == Approx(delta).epsilon(overlap_tol));
    CHECK(std::abs(p.velocity[0].z()) <= 1e-6 * std::sqrt(9.81 * delta));
}

TEST_CASE("rectangle wall: face, edge and corner contact of a two-sided plate",
          "[wall][contact][rectangle]") {
    // Round-off of a few flops.
    constexpr double round_off = 1e-12;
    const Vec3 centre(0.01, -0.02, 0.005);
    const Vec3 normal = Vec3(0.2, 0.1, 1.0).normalized();
    const Vec3 axis = normal.unitOrthogonal();
    const Vec3 axis_v = normal.cross(axis);
    const double a = 4.0 * radius, b = 2.0 * radius;
    const ContactMaterial m = material(0.5);
    auto rect = wall_term(rectangle_wall(centre, normal, axis, a, b, m), m, 1.0);
    auto plane = wall_term(PlaneWall{centre, normal, m}, m, 1.0);
    auto force = [](PlaneWallTerm& term, const Vec3& x) {
        Particles p = one_sphere(x, Vec3(0.1, -0.2, -0.3));
        ForceTorque ft;
        ft.reset(1);
        term.compute(p, ft, StepContext{0.0, 0.0});
        return ft.force[0];
    };
    const double h = 0.8 * radius;  // overlap 0.2 r on the face

    // Above the face: the same force as the infinite plane.
    const Vec3 on_face = centre + 0.5 * a * axis - 0.3 * b * axis_v + h * normal;
    const Vec3 F_plane = force(*plane, on_face);
    REQUIRE(F_plane.norm() > 0.0);
    CHECK((force(*rect, on_face) - F_plane).norm() <= round_off * F_plane.norm());

    // Below the face (two-sided): the mirror image pushes the other way along the normal.
    const Vec3 below = centre + 0.5 * a * axis - 0.3 * b * axis_v - h * normal;
    CHECK(force(*rect, below).dot(normal) < 0.0);

    // Beyond the edge u = a at distance 0.8 r from it, in the plane: an edge contact, normal
    // along the in-plane axis.
    const Vec3 beyond_edge = centre + (a + 0.8 * radius) * axis;
    const Vec3 F_edge = force(*rect, beyond_edge);
    REQUIRE(F_edge.norm() > 0.0);
    const double F_edge_n = F_edge.dot(axis);
    CHECK(F_edge_n > 0.0);
    // Static part: the normal force at overlap 0.2 r is the plane's at the same overlap (the
    // edge is approached along its own normal; only the velocity direction differs).
    Particles still = one_sphere(beyond_edge, Vec3::Zero());
    ForceTorque ft;
    ft.reset(1);
    rect->compute(still, ft, StepContext{0.0, 0.0});
    const double F_hertz = 4.0 / 3.0 * Y_star * std::sqrt(radius) * std::pow(0.2 * radius, 1.5);
    CHECK((ft.force[0] - F_hertz * axis).norm() <= round_off * F_hertz);

    // Diagonally off a corner by 0.8 r: normal along the diagonal.
    const Vec3 diag = (axis + axis_v).normalized();
    const Vec3 corner = centre + a * axis + b * axis_v;
    Particles at_corner = one_sphere(corner + 0.8 * radius * diag, Vec3::Zero());
    ft.reset(1);
    rect->compute(at_corner, ft, StepContext{0.0, 0.0});
    CHECK((ft.force[0] - F_hertz * diag).norm() <= round_off * F_hertz);

    // Past the edge by more than r: nothing.
    CHECK(force(*rect, centre + (a + 1.01 * radius) * axis) == Vec3::Zero());
    CHECK(force(*rect, centre + (a + 0.5 * radius) * axis + 1.01 * radius * normal).norm() == 0.0);
}

TEST_CASE("moving wall: a plunger at speed u bounces a resting sphere off at (1 + e) u",
          "[wall][contact][moving]") {
    // In the plunger's frame this is a normal impact at speed u with restitution e (Galilean
    // invariance): the sphere leaves at u + e u. Tolerance as the restitution test.
    constexpr double restitution_tol = 0.01;
    const double u = 0.5, e = 0.5;
    Particles p = one_sphere(Vec3(0.0, 0.0, 0.0), Vec3::Zero());
    // The plunger faces down (normal -z) and starts just above the sphere.
    WallMotion motion;
    motion.velocity = Vec3(0.0, 0.0, -u);
    PlaneWall plunger{Vec3(0.0, 0.0, radius + 1e-6), -Vec3::UnitZ(), material(e), motion};
    std::vector<std::unique_ptr<ForceTerm>> terms;
    terms.push_back(wall_term(plunger, material(e), u));
    const double t_c = test::hertz_contact_time(p.mass[0], radius, Y_star, u);
    const double dt = t_c / 2000.0;
    Simulation sim(p, std::move(terms), dt, 0.0);
    const auto m = test::run_impact(
        sim, [&] { return p.position[0].z() + radius - (radius + 1e-6 - u * sim.time()); },
        [&] { return u + p.velocity[0].z(); }, 10.0 * t_c);
    REQUIRE(m.complete);
    const double v_out = -p.velocity[0].z();
    std::cout << "[measured] plunger at " << u << " m/s, e = " << e << ": sphere leaves at "
              << v_out << " m/s, (1 + e) u = " << (1.0 + e) * u << " m/s\n";
    CHECK(v_out == Approx((1.0 + e) * u).epsilon(restitution_tol));

    // Energy balance: the kinetic energy the sphere gained came from the plunger's work minus
    // the dissipation; the balance is conserved to O(dt^2) of the contact (1e-6 of the work).
    constexpr double balance_tol = 1e-6;
    const EnergyBalance& eb = sim.energy();
    REQUIRE(eb.work > 0.0);
    CHECK(std::abs(eb.total()) <= balance_tol * eb.work);
    CHECK(eb.kinetic == Approx(eb.work - eb.dissipated).epsilon(1e-5));
}

TEST_CASE(
    "moving wall: a rotating wall acts as the static wall at its current pose with its "
    "point velocity",
    "[wall][contact][moving]") {
    // Round-off of the pose (a rotation by |omega| t) and of the force: 1e-12.
    constexpr double round_off = 1e-12;
    WallMotion motion;
    motion.angular_velocity = Vec3(0.3, -1.0, 2.0);  // [rad/s]
    motion.velocity = Vec3(0.01, 0.02, -0.03);       // [m/s]
    motion.centre = Vec3(0.002, 0.001, -0.003);      // [m]
    const double t = 0.37;                           // [s]
    const ContactMaterial m = material(0.5);
    const Vec3 centre(0.0, 0.0, 0.0), normal = Vec3::UnitZ(), axis = Vec3::UnitX();
    auto rotating = wall_term(rectangle_wall(centre, normal, axis, 0.01, 0.01, m, motion), m, 1.0);

    // The pose at t by hand: x(t) = R (x_0 - c) + c + v t.
    const Mat3 R =
        Eigen::AngleAxisd(t * motion.angular_velocity.norm(), motion.angular_velocity.normalized())
            .toRotationMatrix();
    const Vec3 centre_t = R * (centre - motion.centre) + motion.centre + t * motion.velocity;
    const Vec3 normal_t = R * normal;
    const Vec3 axis_t = R * axis;

    // A sphere touching the moved face, with its own motion.
    const Vec3 x = centre_t + 0.3e-3 * axis_t + 0.8 * radius * normal_t;
    const Vec3 v(0.2, -0.1, 0.05), omega(10.0, 0.0, -5.0);
    auto force = [&](PlaneWallTerm& term, const Vec3& v_sphere, double time) {
        Particles p = one_sphere(x, v_sphere);
        p.angular_velocity[0] = omega;
        ForceTorque ft;
        ft.reset(1);
        term.compute(p, ft, StepContext{time, 0.0});
        return std::pair{ft.force[0], ft.torque[0]};
    };
    const auto [F, T] = force(*rotating, v, t);
    // The static wall at the pose, hit by the sphere's velocity relative to the wall point under
    // the contact point (0.9 r below the centre along the normal).
    const Vec3 c = x - (radius - 0.1 * radius) * normal_t;
    const Vec3 v_wall =
        motion.velocity + motion.angular_velocity.cross(c - motion.centre - t * motion.velocity);
    auto fixed = wall_term(rectangle_wall(centre_t, normal_t, axis_t, 0.01, 0.01, m), m, 1.0);
    const auto [F_ref, T_ref] = force(*fixed, v - v_wall, 0.0);
    REQUIRE(F_ref.norm() > 0.0);
    CHECK((F - F_ref).norm() <= round_off * F_ref.norm());
    CHECK((T - T_ref).norm() <= round_off * F_ref.norm() * radius);
}

TEST_CASE("plane wall: many spheres at once each get their own scalar contact, two steps running",
          "[wall][contact][lanes]") {
    // The plane loop evaluates the spheres in contact several at a time (four, or eight with
    // AVX-512). 21 spheres on a tilted plane, 17 touching it (two full runs of eight and a part-
    // filled one), with random overlaps, velocities and spins: each must get the force, torque
    // and history of wall_contact, the scalar contact, to round-off; their sum is the wall's.
    test::Random rng(11);
    const Vec3 n = Vec3(0.2, -0.1, 1.0).normalized();
    const Vec3 point(0.001, -0.002, 0.0005);
    const std::vector<ContactMaterial> materials = {material(0.5, 0.4), material(0.7, 0.2)};
    const PlaneWall wall{point, n, material(0.6, 0.3)};
    PlaneWallTerm term({wall}, materials, 1.0);
    const std::vector<HertzMindlinPair> pairs = wall_pairs(wall.material, materials);
    Particles p;
    for (int k = 0; k < 21; ++k) {
        const double r = rng.uniform(0.5e-3, 1.0e-3);
        const double gap = k % 5 == 3 ? 1e-5 : -rng.uniform(1e-7, 1e-5);  // 4 apart
        const Vec3 along = n.unitOrthogonal() * (3e-3 * k);
        p.add(point + along + (r + gap) * n, r, 1000.0 + 100.0 * k, k, k % 2);
        p.velocity[static_cast<std::size_t>(k)] = rng.vector(0.5);
        p.angular_velocity[static_cast<std::size_t>(k)] = rng.vector(500.0);
    }
    std::vector<Vec3> history(p.size(), Vec3::Zero());
    constexpr double dt = 1e-6;
    for (int step = 0; step < 2; ++step) {
        ForceTorque ft, ref;
        ft.reset(p.size());
        ref.reset(p.size());
        const TermEnergy e = term.compute(p, ft, StepContext{step * dt, dt});
        double energy = 0.0;
        Vec3 on_wall = Vec3::Zero();
        std::size_t touching = 0;
        for (std::size_t i = 0; i < p.size(); ++i) {
            const double delta = p.radius[i] - (p.position[i] - point).dot(n);
            if (delta <= 0.0) continue;
            const WallContactOutcome o = wall_contact(pairs[p.material[i]], p, i, delta, n,
                                                      WallMotion{}, step * dt, history[i], dt, ref);
            energy += o.energy;
            on_wall -= o.force_on_sphere;
            ++touching;
        }
        REQUIRE(touching == 17);
        CHECK(term.wall_contacts()[0] == 17);
        for (std::size_t i = 0; i < p.size(); ++i) {
            const double F = std::max(ref.force[i].norm(), 1e-300);
            CHECK((ft.force[i] - ref.force[i]).norm() <= 1e-13 * F);
            CHECK((ft.torque[i] - ref.torque[i]).norm() <= 1e-13 * F * p.radius[i]);
        }
        CHECK(e.potential == Approx(energy).epsilon(1e-13));
        CHECK((term.wall_forces()[0] - on_wall).norm() <= 1e-13 * on_wall.norm());
    }
}
