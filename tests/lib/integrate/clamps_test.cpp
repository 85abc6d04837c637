// Clamped ends that move (lib/integrate/clamps.hpp): a straight fiber pulled at one end
// stretches with the stiffness of its bonds in series, k_n / N = Y* A / (N s_0), and turned about
// its axis twists with k_tw / N; the clamp's load is the last bond's force, the clamps' work
// closes the energy balance, and the clamped spheres follow the rigid motion exactly.

#include "lib/integrate/clamps.hpp"

#include <catch2/catch.hpp>
#include <cmath>
#include <iostream>
#include <memory>
#include <vector>

#include "lib/bond/bond_creation.hpp"
#include "lib/bond/bond_term.hpp"
#include "lib/force/viscous_damping.hpp"
#include "lib/simulation.hpp"

using namespace fiberdem;

namespace {

constexpr double r = 0.5e-3, s_0 = 1e-3;  // [m]
constexpr int spheres = 11;               // 10 bonds in series
const FiberMaterial material{1e7, 0.3, 0.5, 0.5};

/// The fiber along x, the first sphere fixed at rest, the last clamped with the given motion.
struct Fiber {
    Particles p;
    Bonds bonds;
    explicit Fiber() {
        for (int k = 0; k < spheres; ++k) p.add(Vec3(k * s_0, 0.0, 0.0), r, 1000.0, 0, 0);
        p.fixed[0] = p.fixed[spheres - 1] = 1;
        REQUIRE_FALSE(
            create_fiber_bonds(p, {material}, {0, spheres, false, 1.5 * s_0, false}, bonds));
    }
    std::unique_ptr<Simulation> run(const Vec3& v, const Vec3& omega, double c) {
        std::vector<std::unique_ptr<ForceTerm>> terms;
        terms.push_back(make_bond_term(bonds, true, true));
        terms.push_back(std::make_unique<ViscousDampingTerm>(c));
        Clamps clamps(p, {ClampMotion{{0}, Vec3::Zero(), Vec3::Zero()},
                          ClampMotion{{spheres - 1}, v, omega}});
        return std::make_unique<Simulation>(p, std::move(terms), 1e-6, 0.0, std::move(clamps));
    }
};

}  // namespace

TEST_CASE("clamps: a fiber pulled at one end stretches with k_n / N, its load the bond's force",
          "[clamps]") {
    Fiber f;
    // 1 mm/s for 20 ms: 20 um (0.2 % strain), slowly against the axial period (~0.1 ms), with a
    // drag that takes the oscillation out.
    const double v = 1e-3;
    auto sim = f.run(Vec3(v, 0.0, 0.0), Vec3::Zero(), 2000.0);
    const double total0 = sim->energy().total();
    // The load grows with the stretch at the chain's stiffness; the drag adds a constant, which
    // the slope between two points leaves out.
    for (int s = 0; s < 10000; ++s) sim->step();
    const double F_half = -sim->clamp_reaction(1).force.x();
    const double stretch_half = f.p.position[spheres - 1].x() - (spheres - 1) * s_0;
    for (int s = 0; s < 10000; ++s) sim->step();
    REQUIRE_FALSE(sim->divergence());
    const double stretch = f.p.position[spheres - 1].x() - (spheres - 1) * s_0;
    CHECK(stretch == Approx(sim->time() * v).epsilon(1e-12));  // where the motion has it
    CHECK(f.p.velocity[spheres - 1] == Vec3(v, 0.0, 0.0));
    // k_n = Y* A / s_0 of the seed's formulas (tested in tests/lib/bond), ten in series.
    const double k_series = f.bonds.coeff(0).at(s_0).k_n / 10;
    const Clamps::Reaction pulled = sim->clamp_reaction(1), held = sim->clamp_reaction(0);
    // The spheres pull the moving clamp back (-x) and the fixed one forward.
    const double F = -pulled.force.x();
    const BondObservables o = observe_bonds(f.p, f.bonds, true);
    const double slope = (F - F_half) / (stretch - stretch_half);
    std::cout << "[measured] pulled " << stretch * 1e6 << " um: load " << F << " N, slope " << slope
              << " N/m against k_n/N = " << k_series << " N/m\n";
    CHECK(slope == Approx(k_series).epsilon(0.01));
    CHECK(F == Approx(k_series * stretch).epsilon(0.01));
    CHECK(-held.force.x() == Approx(-F).epsilon(0.01));
    // The load on a clamp of one sphere is its bond's tension plus the drag on it (-c m v).
    const double drag = 2000.0 * f.p.mass[spheres - 1] * v;
    CHECK(std::abs(F - (-o.normal_force.back() + drag)) <= 1e-9 * F);
    // Work in = energy stored + dissipated: total (kinetic + elastic + dissipated - work) holds.
    const EnergyBalance& e = sim->energy();
    CHECK(sim->clamp_work() == Approx(e.work).epsilon(1e-12));
    CHECK(e.work > 0.0);
    CHECK(std::abs(e.total() - total0) <= 1e-3 * e.work);
    CHECK(e.elastic == Approx(0.5 * k_series * stretch * stretch).epsilon(0.02));
}

TEST_CASE("clamps: a fiber turned about its axis twists with k_tw / N", "[clamps]") {
    Fiber f;
    const double omega = 0.5;  // rad/s for 20 ms: 0.01 rad
    auto sim = f.run(Vec3::Zero(), Vec3(omega, 0.0, 0.0), 2000.0);
    // The slope of the torque against the angle: the drag on the spinning spheres adds a
    // constant torque once the twist rate is steady.
    for (int s = 0; s < 10000; ++s) sim->step();
    const double T_half = -sim->clamp_reaction(1).torque.x(), angle_half = omega * sim->time();
    for (int s = 0; s < 10000; ++s) sim->step();
    REQUIRE_FALSE(sim->divergence());
    const double angle = omega * sim->time();
    const double k_tw = f.bonds.coeff(0).at(s_0).k_tw;
    const double T = -sim->clamp_reaction(1).torque.x();
    const double slope = (T - T_half) / (angle - angle_half);
    std::cout << "[measured] turned " << angle << " rad: torque " << T << " N m, slope " << slope
              << " N m/rad against k_tw/N = " << k_tw / 10 << " N m/rad\n";
    CHECK(slope == Approx(k_tw / 10).epsilon(0.01));
    // The clamped sphere turned by exactly omega t about x, and stays on the axis.
    const Quat q = f.p.orientation[spheres - 1];
    CHECK(2.0 * std::atan2(q.x(), q.w()) == Approx(angle).epsilon(1e-12));
    CHECK(f.p.position[spheres - 1].isApprox(Vec3((spheres - 1) * s_0, 0.0, 0.0), 1e-15));
}

TEST_CASE("clamps: a group follows the rigid motion, and a group at rest keeps its bits",
          "[clamps]") {
    Particles p;
    for (int k = 0; k < 3; ++k) p.add(Vec3(0.3 * k, 0.1 * k * k, -0.2), 0.1, 1000.0, 0, 0);
    for (int k = 0; k < 3; ++k) p.fixed[k] = 1;
    const Particles start = p;
    const Vec3 v(1.0, -2.0, 0.5), omega(0.0, 0.0, 3.0);
    Clamps clamps(p, {ClampMotion{{0, 1}, v, omega}, ClampMotion{{2}, Vec3::Zero(), Vec3::Zero()}});
    const double t = 0.25;
    std::vector<double> moved(1, 0.0);
    clamps.place(p, t, &moved);
    // Centre of spheres 0 and 1 at t = 0: (0.15, 0.05, -0.2); it moves by v t and the arms turn
    // by 0.75 rad about z.
    const Vec3 c0(0.15, 0.05, -0.2);
    const Eigen::AngleAxisd turn(3.0 * t, Vec3::UnitZ());
    for (int k = 0; k < 2; ++k) {
        const Vec3 arm = turn * (start.position[k] - c0);
        CHECK(p.position[k].isApprox(c0 + t * v + arm, 1e-14));
        CHECK(p.velocity[k].isApprox(v + omega.cross(arm), 1e-14));
        CHECK(p.angular_velocity[k] == omega);
    }
    CHECK(clamps.centre(0, t).isApprox(c0 + t * v, 1e-15));
    CHECK(moved[0] == Approx(std::max((p.position[0] - start.position[0]).norm(),
                                      (p.position[1] - start.position[1]).norm())));
    CHECK(p.position[2] == start.position[2]);
    CHECK(p.velocity[2] == Vec3::Zero());
}
