// The bond loop (lib/bond/bond_term.hpp): it equals a plain loop over evaluate, does not depend
// on the storage order, marks broken bonds, and a whole stressed fiber is objective
// (STYLE.md §7.4, §7.6; DESIGN.md §3.2 property 3).

#include "lib/bond/bond_term.hpp"

#include <algorithm>
#include <catch2/catch.hpp>
#include <vector>

#include "lib/bond/bond_creation.hpp"
#include "tests/lib/test_support.hpp"

using namespace fiberdem;
using namespace fiberdem::test;

namespace {

// Round-off of sums of a few bond forces of similar size.
constexpr double round_off = 1e-13;

const std::vector<FiberMaterial> materials{material_a, material_b};

/// A helix of 10 spheres bonded with keep_original_shape on, then deformed and set moving at
/// random: a stressed, moving fiber.
struct StressedFiber {
    Particles p;
    Bonds bonds;
};

StressedFiber stressed_fiber(Random& rng) {
    StressedFiber f;
    f.p = chain(helix(10, 2.0e-3, 0.5, 0.4e-3, Vec3(0.3e-3, -0.2e-3, 0.1e-3)), 0.5e-3, 1000.0);
    for (std::size_t k = 0; k < f.p.size(); ++k) {
        f.p.orientation[k] = rng.rotation();
        f.p.material[k] = static_cast<std::int32_t>(k % 2);
    }
    REQUIRE_FALSE(
        create_fiber_bonds(f.p, materials, {0, f.p.size(), false, 1.5e-3, true}, f.bonds));
    for (std::size_t k = 0; k < f.p.size(); ++k) {
        f.p.position[k] += rng.vector(0.03e-3);
        f.p.orientation[k] = turned(rng.vector(0.2), f.p.orientation[k]);
        f.p.velocity[k] = rng.vector(0.05);
        f.p.angular_velocity[k] = rng.vector(100.0);
    }
    return f;
}

double max_norm(const std::vector<Vec3>& v) {
    double m = 0.0;
    for (const Vec3& x : v) m = std::max(m, x.norm());
    return m;
}

}  // namespace

TEST_CASE("bond term: accumulate_bond_forces equals a plain loop over evaluate", "[bond][term]") {
    Random rng(91);
    StressedFiber f = stressed_fiber(rng);
    ForceTorque ft;
    ft.reset(f.p.size());
    const TermEnergy e = accumulate_bond_forces<true, true>(f.p, f.bonds, ft);

    std::vector<Vec3> force(f.p.size(), Vec3::Zero()), torque(f.p.size(), Vec3::Zero());
    double energy = 0.0, dissipation = 0.0;
    for (std::size_t b = 0; b < f.bonds.size(); ++b) {
        const std::size_t i = f.bonds.i[b], j = f.bonds.j[b];
        const BondEnds ends{f.p.position[i],    f.p.position[j],         f.p.velocity[i],
                            f.p.velocity[j],    f.p.angular_velocity[i], f.p.angular_velocity[j],
                            f.p.orientation[i], f.p.orientation[j]};
        const BondResult r = evaluate<true, true>(f.bonds.coeff(b), f.bonds.rest(b), ends);
        force[i] -= r.force_on_j;
        force[j] += r.force_on_j;
        torque[i] += r.torque_on_i;
        torque[j] += r.torque_on_j;
        energy += r.energy;
        dissipation += r.dissipation;
    }
    const double F = max_norm(force), T = max_norm(torque);
    for (std::size_t k = 0; k < f.p.size(); ++k) {
        CHECK((ft.force[k] - force[k]).norm() <= round_off * F);
        CHECK((ft.torque[k] - torque[k]).norm() <= round_off * T);
    }
    CHECK(e.potential == Approx(energy).epsilon(round_off));
    CHECK(e.dissipation == Approx(dissipation).epsilon(round_off));
    CHECK(e.external == 0.0);

    // The term object runs the same loop.
    auto term = make_bond_term(f.bonds, true, true);
    ForceTorque ft_term;
    ft_term.reset(f.p.size());
    const TermEnergy e_term = term->compute(f.p, ft_term, StepContext{0.0, 1e-6});
    CHECK(e_term.potential == e.potential);
    CHECK(ft_term.force == ft.force);
    CHECK(ft_term.torque == ft.torque);
}

TEST_CASE("bond term: the storage order of the bonds changes nothing", "[bond][term]") {
    Random rng(92);
    StressedFiber f = stressed_fiber(rng);
    ForceTorque ft;
    ft.reset(f.p.size());
    const TermEnergy e = accumulate_bond_forces<true, true>(f.p, f.bonds, ft);

    Bonds reversed = f.bonds;
    std::reverse(reversed.i.begin(), reversed.i.end());
    std::reverse(reversed.j.begin(), reversed.j.end());
    std::reverse(reversed.rest_of.begin(), reversed.rest_of.end());
    std::reverse(reversed.kind.begin(), reversed.kind.end());
    ForceTorque ft_r;
    ft_r.reset(f.p.size());
    const TermEnergy e_r = accumulate_bond_forces<true, true>(f.p, reversed, ft_r);

    const double F = max_norm(ft.force), T = max_norm(ft.torque);
    for (std::size_t k = 0; k < f.p.size(); ++k) {
        CHECK((ft_r.force[k] - ft.force[k]).norm() <= round_off * F);
        CHECK((ft_r.torque[k] - ft.torque[k]).norm() <= round_off * T);
    }
    CHECK(e_r.potential == Approx(e.potential).epsilon(round_off));
    CHECK(e_r.dissipation == Approx(e.dissipation).epsilon(round_off));
}

TEST_CASE("bond term: a rigid motion of a stressed fiber rotates every force and torque",
          "[bond][term][objectivity]") {
    Random rng(93);
    for (int trial = 0; trial < 10; ++trial) {
        StressedFiber f = stressed_fiber(rng);
        ForceTorque ft;
        ft.reset(f.p.size());
        const TermEnergy e = accumulate_bond_forces<true, true>(f.p, f.bonds, ft);

        // x -> Q x + c, q -> Q q, v -> Q v, omega -> Q omega; the rest state is body-fixed.
        const Quat Q = rng.rotation();
        const Vec3 c = rng.vector(1e-3);
        Particles moved = f.p;
        for (std::size_t k = 0; k < moved.size(); ++k) {
            moved.position[k] = Q * f.p.position[k] + c;
            moved.orientation[k] = (Q * f.p.orientation[k]).normalized();
            moved.velocity[k] = Q * f.p.velocity[k];
            moved.angular_velocity[k] = Q * f.p.angular_velocity[k];
        }
        ForceTorque ft_q;
        ft_q.reset(moved.size());
        const TermEnergy e_q = accumulate_bond_forces<true, true>(moved, f.bonds, ft_q);

        // Round-off relative to the largest force and torque of the fiber.
        const double F = max_norm(ft.force), T = max_norm(ft.torque);
        INFO("trial " << trial);
        for (std::size_t k = 0; k < f.p.size(); ++k) {
            CHECK((ft_q.force[k] - Q * ft.force[k]).norm() <= 1e-12 * F);
            CHECK((ft_q.torque[k] - Q * ft.torque[k]).norm() <= 1e-12 * T);
        }
        CHECK(e_q.potential == Approx(e.potential).epsilon(1e-12));
        CHECK(e_q.dissipation == Approx(e.dissipation).epsilon(1e-12));
        CHECK(f.bonds.count_intact() == f.bonds.size());
    }
}

TEST_CASE("bond term: a bond pulled beyond s_max breaks for good and exerts nothing",
          "[bond][term][breakage]") {
    Particles p = chain({Vec3::Zero(), Vec3(1.0e-3, 0.0, 0.0)}, 0.5e-3, 1000.0);
    Bonds bonds;
    REQUIRE_FALSE(create_fiber_bonds(p, materials, {0, 2, false, 1.2e-3, true}, bonds));
    ForceTorque ft;

    // Inside s_max: intact, pulling the spheres together.
    p.position[1] = Vec3(1.19e-3, 0.0, 0.0);
    ft.reset(p.size());
    accumulate_bond_forces<true, true>(p, bonds, ft);
    CHECK(bonds.intact[0] == 1);
    CHECK(ft.force[1].x() == Approx(-bonds.coeff(0).k_n * 0.19e-3).epsilon(1e-10));

    // Beyond s_max: broken, no force.
    p.position[1] = Vec3(1.21e-3, 0.0, 0.0);
    ft.reset(p.size());
    const TermEnergy e = accumulate_bond_forces<true, true>(p, bonds, ft);
    CHECK(bonds.intact[0] == 0);
    CHECK(bonds.count_intact() == 0);
    CHECK(ft.force[0] == Vec3::Zero());
    CHECK(ft.force[1] == Vec3::Zero());
    CHECK(ft.torque[0] == Vec3::Zero());
    CHECK(ft.torque[1] == Vec3::Zero());
    CHECK(e.potential == 0.0);

    // Back inside: a broken bond stays broken.
    p.position[1] = Vec3(1.0e-3, 0.0, 0.0);
    ft.reset(p.size());
    accumulate_bond_forces<true, true>(p, bonds, ft);
    CHECK(bonds.intact[0] == 0);
    CHECK(ft.force[1] == Vec3::Zero());
    CHECK(observe_bonds(p, bonds, true).bond.empty());
}

TEST_CASE("bond term: observed bond quantities are those of evaluate", "[bond][term][output]") {
    Particles p =
        chain({Vec3::Zero(), Vec3(1.0e-3, 0.0, 0.0), Vec3(2.0e-3, 0.0, 0.0)}, 0.5e-3, 1000.0);
    Bonds bonds;
    REQUIRE_FALSE(create_fiber_bonds(p, materials, {0, 3, false, 1.5e-3, true}, bonds));
    p.position[2] = Vec3(2.01e-3, 0.0, 0.0);  // bond 1 stretched by 1 %
    const BondObservables o = observe_bonds(p, bonds, true);
    REQUIRE(o.bond.size() == 2);
    CHECK(o.strain[0] == Approx(0.0).margin(1e-14));
    CHECK(o.strain[1] == Approx(0.01).epsilon(1e-10));
    CHECK(o.normal_force[1] == Approx(-bonds.coeff(1).k_n * 0.01e-3).epsilon(1e-10));
    CHECK(o.energy[1] == Approx(0.5 * bonds.coeff(1).k_n * 1e-10).epsilon(1e-8));
}
