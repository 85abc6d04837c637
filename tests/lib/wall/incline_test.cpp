// A sphere on an incline (DESIGN.md §4, Coulomb friction with tangential history): with its
// rotation locked it sticks when tan(angle) < mu and slides with a = g (sin - mu cos) otherwise;
// free to rotate it rolls with a = 5/7 g sin while tan(angle) < 7/2 mu and slides beyond.
// The incline is the plane z = 0 with gravity tilted by the angle: downhill is +x.

#include <catch2/catch.hpp>
#include <cmath>
#include <iostream>
#include <memory>
#include <vector>

#include "lib/force/gravity.hpp"
#include "lib/simulation.hpp"
#include "lib/wall/plane_wall.hpp"

using namespace fiberdem;

namespace {

constexpr double radius = 1.0e-3;   // [m]
constexpr double density = 2500.0;  // [kg/m^3]
constexpr double g = 9.81;          // [m/s^2]
constexpr double mu = 0.5;
const ContactMaterial material{1.0e7, 0.3, 0.5, mu};
// Y* of sphere and wall (same material).
const double Y_star = 1.0 / (2.0 * (1.0 - 0.3 * 0.3) / 1.0e7);

struct Slope {
    double x0 = 0.0;  // position at the start [m]
    double x1 = 0.0;  // at t1
    double v1 = 0.0;  // downhill speed at t1 [m/s]
    double v2 = 0.0;  // at t2
    double x2 = 0.0;  // position at t2 [m]
    double t1 = 0.0, t2 = 0.0;
    double acceleration() const { return (v2 - v1) / (t2 - t1); }
};

// The sphere starts at rest at the static overlap under the normal load m g cos(angle), so that
// no normal oscillation disturbs the friction; it runs to t2 with dt = 1e-5 s (a tenth of the
// fastest contact period, 2 pi / 5e3 s).
Slope run_on_slope(double angle, bool rotation_locked, double t1, double t2) {
    Particles p;
    p.add(Vec3::Zero(), radius, density, 0, 0);
    const double m = p.mass[0];
    const double K = 4.0 / 3.0 * Y_star * std::sqrt(radius);
    const double delta = std::pow(m * g * std::cos(angle) / K, 2.0 / 3.0);
    p.position[0] = Vec3(0.0, 0.0, radius - delta);
    // A locked rotation: an inertia so large that no torque turns the sphere.
    if (rotation_locked) p.inertia[0] = 1e30;

    std::vector<std::unique_ptr<ForceTerm>> terms;
    terms.push_back(
        std::make_unique<GravityTerm>(g * Vec3(std::sin(angle), 0.0, -std::cos(angle))));
    terms.push_back(std::make_unique<PlaneWallTerm>(
        std::vector<PlaneWall>{PlaneWall{Vec3::Zero(), Vec3::UnitZ(), material}},
        std::vector<ContactMaterial>{material}, 0.01));
    Simulation sim(p, std::move(terms), 1e-5, 0.0);
    Slope s;
    s.x0 = p.position[0].x();
    while (sim.time() < t1 - 1e-12) sim.step();
    s.t1 = sim.time();
    s.v1 = p.velocity[0].x();
    s.x1 = p.position[0].x();
    while (sim.time() < t2 - 1e-12) sim.step();
    s.t2 = sim.time();
    s.v2 = p.velocity[0].x();
    s.x2 = p.position[0].x();
    REQUIRE_FALSE(sim.divergence());
    return s;
}

}  // namespace

TEST_CASE("incline: a sphere that cannot roll sticks when tan(angle) < mu",
          "[wall][contact][friction]") {
    for (const double tan_angle : {0.4 * mu, 0.9 * mu}) {
        const double angle = std::atan(tan_angle);
        const Slope s = run_on_slope(angle, true, 0.05, 0.1);
        // The load is applied at once: the tangential spring overshoots to twice its static
        // stretch m g sin / k_t (about 1e-7 m), which slips a little when that needs more than
        // mu F_n (tan > mu / 2). Then it holds: between t1 and t2 it does not move, where
        // sliding with even a tenth of g (sin - 0) would take it 1e-3 m.
        const double m = density * 4.0 / 3.0 * pi * radius * radius * radius;
        const double G_star = 1.0 / (2.0 * 2.0 * (2.0 - 0.3) * (1.0 + 0.3) / 1.0e7);
        const double delta =
            std::pow(3.0 * m * g * std::cos(angle) / (4.0 * Y_star * std::sqrt(radius)), 2.0 / 3.0);
        const double k_t = 8.0 * G_star * std::sqrt(radius * delta);
        const double creep = m * g * std::sin(angle) / k_t;
        std::cout << "[measured] incline tan = " << tan_angle / mu << " mu, rotation locked: moved "
                  << s.x2 - s.x0 << " m in all (spring stretch " << creep << " m), " << s.x2 - s.x1
                  << " m between t1 and t2, speed " << s.v2 << " m/s\n";
        CHECK(std::abs(s.x2 - s.x1) <= 1e-9 * creep);
        CHECK(std::abs(s.v2) <= 1e-9 * g * s.t2);
        // Without the slip of the overshoot, it moved exactly the spring's stretch.
        if (tan_angle < 0.5 * mu) CHECK(s.x2 - s.x0 == Approx(creep).epsilon(0.01));
    }
}

TEST_CASE("incline: a sphere that cannot roll slides with g (sin - mu cos) when tan(angle) > mu",
          "[wall][contact][friction]") {
    // 1 % is the tolerance; the Coulomb cap holds the friction at exactly mu F_n once
    // the normal load has settled, so the measured value is exact to the step's round-off.
    constexpr double acceleration_tol = 0.01;
    for (const double tan_angle : {1.4 * mu, 3.0 * mu}) {
        const double angle = std::atan(tan_angle);
        const Slope s = run_on_slope(angle, true, 0.02, 0.06);
        const double expected = g * (std::sin(angle) - mu * std::cos(angle));
        std::cout << "[measured] incline tan = " << tan_angle / mu
                  << " mu, rotation locked: a = " << s.acceleration()
                  << " m/s^2, g (sin - mu cos) = " << expected << "\n";
        CHECK(s.acceleration() == Approx(expected).epsilon(acceleration_tol));
    }
}

TEST_CASE("incline: a free sphere rolls with 5/7 g sin below tan = 7/2 mu and slides above",
          "[wall][contact][friction]") {
    constexpr double acceleration_tol = 0.01;
    // Rolling: the contact point sticks; with I = 2/5 m r^2, a = g sin / (1 + 2/5).
    const double rolling = std::atan(0.8 * mu);
    const Slope s = run_on_slope(rolling, false, 0.02, 0.06);
    std::cout << "[measured] incline tan = 0.8 mu, free sphere: a = " << s.acceleration()
              << " m/s^2, 5/7 g sin = " << 5.0 / 7.0 * g * std::sin(rolling) << "\n";
    CHECK(s.acceleration() == Approx(5.0 / 7.0 * g * std::sin(rolling)).epsilon(acceleration_tol));
    // Sliding while spinning up: friction is mu F_n all along.
    const double sliding = std::atan(5.0 * mu);
    const Slope t = run_on_slope(sliding, false, 0.02, 0.06);
    const double expected = g * (std::sin(sliding) - mu * std::cos(sliding));
    std::cout << "[measured] incline tan = 5 mu, free sphere: a = " << t.acceleration()
              << " m/s^2, g (sin - mu cos) = " << expected << "\n";
    CHECK(t.acceleration() == Approx(expected).epsilon(acceleration_tol));
}
