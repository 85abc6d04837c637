// Velocity Verlet with the rotation split (DESIGN.md §5): exact for a constant force and for a
// free rotation, fixed spheres stay put.

#include "lib/integrate/velocity_verlet.hpp"

#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <memory>
#include <vector>

#include "lib/force/gravity.hpp"
#include "lib/simulation.hpp"

using namespace fiberdem;

namespace {

// 1000 steps of exact updates, each rounding at 1e-16 of the scale: 1e-12 leaves margin.
constexpr double accumulated_round_off = 1e-12;

std::vector<std::unique_ptr<ForceTerm>> gravity(const Vec3& g) {
    std::vector<std::unique_ptr<ForceTerm>> terms;
    terms.push_back(std::make_unique<GravityTerm>(g));
    return terms;
}

}  // namespace

TEST_CASE("velocity verlet: a sphere under gravity follows x0 + v0 t + g t^2 / 2 exactly",
          "[integrate][gravity]") {
    const Vec3 g(0.3, -9.81, 0.1);
    const Vec3 x0(0.1, 2.0, -0.3), v0(1.5, 3.0, -0.2);
    Particles p;
    p.add(x0, 1e-3, 1000.0, 0, 0);
    p.velocity[0] = v0;
    const double dt = 1e-3;
    Simulation sim(p, gravity(g), dt, 0.0);
    const double E_0 = sim.energy().total();
    double max_x_err = 0.0, max_v_err = 0.0, max_e_err = 0.0;
    for (int n = 1; n <= 1000; ++n) {
        sim.step();
        const double t = n * dt;
        const Vec3 x = x0 + v0 * t + 0.5 * g * t * t;
        const Vec3 v = v0 + g * t;
        const double x_scale = x0.norm() + v0.norm() * t + 0.5 * g.norm() * t * t;
        const double v_scale = v0.norm() + g.norm() * t;
        max_x_err = std::max(max_x_err, (p.position[0] - x).norm() / x_scale);
        max_v_err = std::max(max_v_err, (p.velocity[0] - v).norm() / v_scale);
        // Verlet conserves kinetic + potential exactly for a constant force.
        const double e_scale = p.mass[0] * (0.5 * v_scale * v_scale + g.norm() * x_scale);
        max_e_err = std::max(max_e_err, std::abs(sim.energy().total() - E_0) / e_scale);
    }
    CHECK(sim.time() == Approx(1.0).epsilon(accumulated_round_off));
    CHECK(max_x_err <= accumulated_round_off);
    CHECK(max_v_err <= accumulated_round_off);
    CHECK(max_e_err <= accumulated_round_off);
}

TEST_CASE("velocity verlet: a free sphere rotates exactly by omega t", "[integrate][rotation]") {
    Particles p;
    p.add(Vec3::Zero(), 1e-3, 1000.0, 0, 0);
    const Vec3 omega(30.0, -10.0, 45.0);
    const Quat q0 = Quat(Eigen::AngleAxisd(0.7, Vec3(1.0, 2.0, 3.0).normalized()));
    p.orientation[0] = q0;
    p.angular_velocity[0] = omega;
    const double dt = 1e-4;
    Simulation sim(p, gravity(Vec3::Zero()), dt, 0.0);
    for (int n = 0; n < 1000; ++n) sim.step();
    const Quat expected = quat_from_rotation_vector(omega * sim.time()) * q0;
    // Same rotation: q and -q are equal rotations.
    CHECK(std::abs(p.orientation[0].dot(expected)) == Approx(1.0).epsilon(accumulated_round_off));
    CHECK((p.angular_velocity[0] - omega).norm() <= accumulated_round_off * omega.norm());
    CHECK(p.orientation[0].norm() == Approx(1.0).epsilon(1e-15));
}

TEST_CASE("velocity verlet: a fixed sphere holds its position and orientation",
          "[integrate][fixed]") {
    Particles p;
    p.add(Vec3(1.0, 2.0, 3.0), 1e-3, 1000.0, 0, 0);
    p.fixed[0] = 1;
    const Quat q0 = Quat(Eigen::AngleAxisd(0.3, Vec3::UnitY()));
    p.orientation[0] = q0;
    Simulation sim(p, gravity(Vec3(0.0, 0.0, -9.81)), 1e-3, 0.0);
    for (int n = 0; n < 100; ++n) sim.step();
    CHECK(p.position[0] == Vec3(1.0, 2.0, 3.0));
    CHECK(p.orientation[0].coeffs() == q0.coeffs());
    CHECK(p.velocity[0] == Vec3::Zero());
    CHECK(kinetic_energy(p) == 0.0);
}
