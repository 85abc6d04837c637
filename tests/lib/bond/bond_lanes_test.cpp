// The bond loop evaluates runs of bonds in lanes (lib/simd/lanes.hpp; four, or eight on a CPU with
// AVX-512): each lane must give its bond's scalar result to round-off, whatever the deformation
// and motion.

#include "lib/bond/bond_lanes.hpp"

#include <catch2/catch.hpp>
#include <type_traits>

#include "lib/bond/bond_term.hpp"
#include "tests/lib/test_support.hpp"

using namespace fiberdem;
using namespace fiberdem::test;

TEST_CASE("bond lanes: four (or eight) bonds at once equal as many scalar evaluations",
          "[bond][term][lanes]") {
    Random rng(2026);
    const BondSphere a = solid_sphere(r_a, rho_a, material_a);
    const BondSphere b = solid_sphere(r_b, rho_b, material_b);
    // 64 independent bonds (spheres 2k, 2k+1), so that each sphere's force is one bond's.
    constexpr std::size_t count = 64;
    Particles p;
    Bonds bonds;
    std::vector<BondResult> scalar;
    for (std::size_t k = 0; k < count; ++k) {
        const RandomBond rb = random_bond(rng, 0.05, 0.3, 0.1);
        const auto i = static_cast<std::int32_t>(p.add(rb.ends.x_i, r_a, rho_a, 0, 0));
        const auto j = static_cast<std::int32_t>(p.add(rb.ends.x_j, r_b, rho_b, 0, 0));
        p.velocity[i] = rb.ends.v_i;
        p.velocity[j] = rb.ends.v_j;
        p.angular_velocity[i] = rb.ends.omega_i;
        p.angular_velocity[j] = rb.ends.omega_j;
        p.orientation[i] = rb.ends.q_i;
        p.orientation[j] = rb.ends.q_j;
        bonds.add(i, j, rb.rest, BondCoefficients::from_materials(a, b, s_max_ab));
        scalar.push_back(evaluate<true, true, false>(bonds.coeff(k), rb.rest, rb.ends));
    }
    REQUIRE(bonds.kinds.size() == 1);  // one kind: every run goes through the lanes

    ForceTorque ft;
    ft.reset(p.size());
    const TermEnergy e = accumulate_bond_forces<true, true>(p, bonds, ft);
    double F = 0.0, T = 0.0, energy = 0.0, dissipation = 0.0;
    for (const BondResult& r : scalar) {
        F = std::max(F, r.force_on_j.norm());
        T = std::max({T, r.torque_on_i.norm(), r.torque_on_j.norm()});
        energy += r.energy;
        dissipation += r.dissipation;
    }
    for (std::size_t k = 0; k < count; ++k) {
        CHECK((ft.force[2 * k + 1] - scalar[k].force_on_j).norm() <= 1e-14 * F);
        CHECK((ft.force[2 * k] + scalar[k].force_on_j).norm() <= 1e-14 * F);
        CHECK((ft.torque[2 * k] - scalar[k].torque_on_i).norm() <= 1e-14 * T);
        CHECK((ft.torque[2 * k + 1] - scalar[k].torque_on_j).norm() <= 1e-14 * T);
    }
    CHECK(e.potential == Approx(energy).epsilon(1e-14));
    CHECK(e.dissipation == Approx(dissipation).epsilon(1e-14));

    // The loop above takes the width this CPU runs fastest; the kernel in both widths here.
    auto check_width = [&](auto width) {
        using L = LanesOf<decltype(width)::value>;
        for (std::size_t b = 0; b < count; b += L::width) {
            const BondResultOf<L> r = evaluate<true, true, false>(
                bonds.coeff(b), rest_in_lanes<L>(bonds, b), ends_in_lanes<L>(p, bonds, b));
            for (int k = 0; k < L::width; ++k) {
                const BondResult& want = scalar[b + static_cast<std::size_t>(k)];
                CHECK((lane(r.force_on_j, k) - want.force_on_j).norm() <= 1e-14 * F);
                CHECK((lane(r.torque_on_i, k) - want.torque_on_i).norm() <= 1e-14 * T);
                CHECK((lane(r.torque_on_j, k) - want.torque_on_j).norm() <= 1e-14 * T);
                CHECK(r.energy[k] == Approx(want.energy).epsilon(1e-14));
            }
        }
    };
    check_width(std::integral_constant<int, 4>{});
    check_width(std::integral_constant<int, 8>{});
}

TEST_CASE(
    "bond lanes: every bond takes the lanes, whatever its rest length, coefficient set and "
    "state",
    "[bond][term][lanes]") {
    Random rng(2027);
    const BondSphere a = solid_sphere(r_a, rho_a, material_a);
    const BondSphere b = solid_sphere(r_b, rho_b, material_b);
    const BondCoefficients ab = BondCoefficients::from_materials(a, b, s_max_ab);
    const BondCoefficients ba = BondCoefficients::from_materials(b, a, 1.1 * s_max_ab);
    // 64 bonds (a multiple of any lane width, so no scalar tail), each with its own rest length
    // (1e-10 apart relative, as chords of rounded coordinates, and up to 6 % apart), two
    // coefficient sets mixed within the runs, and every eleventh bond broken.
    constexpr std::size_t count = 64;
    Particles p;
    Bonds bonds;
    std::vector<BondResult> scalar;
    for (std::size_t k = 0; k < count; ++k) {
        RandomBond rb = random_bond(rng, 0.05, 0.3, 0.1);
        const double f =
            k % 2 == 0 ? 1.0 + 1e-10 * static_cast<double>(k) : 1.0 + 1e-3 * static_cast<double>(k);
        rb.rest.s_0 *= f;
        rb.rest.l_i = rb.rest.f_i * rb.rest.s_0;
        rb.rest.l_j = rb.rest.f_j * rb.rest.s_0;
        const auto i = static_cast<std::int32_t>(p.add(rb.ends.x_i, r_a, rho_a, 0, 0));
        const auto j = static_cast<std::int32_t>(p.add(rb.ends.x_j, r_b, rho_b, 0, 0));
        p.velocity[i] = rb.ends.v_i;
        p.velocity[j] = rb.ends.v_j;
        p.angular_velocity[i] = rb.ends.omega_i;
        p.angular_velocity[j] = rb.ends.omega_j;
        p.orientation[i] = rb.ends.q_i;
        p.orientation[j] = rb.ends.q_j;
        bonds.add(i, j, rb.rest, k % 3 == 0 ? ba : ab);
        scalar.push_back(evaluate<true, true, false>(bonds.coeff(k), bonds.rest(k), rb.ends));
        if (k % 11 == 5) bonds.mark_broken(k);
    }
    REQUIRE(bonds.kinds.size() == 2);  // shared whatever the rest length
    REQUIRE(bonds.shapes.size() == count);

    ForceTorque ft;
    ft.reset(p.size());
    const TermEnergy e = accumulate_bond_forces<true, true>(p, bonds, ft);
    CHECK(bonds.scalar_evaluations == 0);
    double F = 0.0, T = 0.0, energy = 0.0, dissipation = 0.0;
    for (const BondResult& r : scalar) {
        F = std::max(F, r.force_on_j.norm());
        T = std::max({T, r.torque_on_i.norm(), r.torque_on_j.norm()});
    }
    for (std::size_t k = 0; k < count; ++k) {
        INFO("bond " << k);
        const bool intact = bonds.intact[k] != 0;
        const BondResult none;
        const BondResult& want = intact ? scalar[k] : none;
        energy += want.energy;
        dissipation += want.dissipation;
        CHECK((ft.force[2 * k + 1] - want.force_on_j).norm() <= 1e-14 * F);
        CHECK((ft.force[2 * k] + want.force_on_j).norm() <= 1e-14 * F);
        CHECK((ft.torque[2 * k] - want.torque_on_i).norm() <= 1e-14 * T);
        CHECK((ft.torque[2 * k + 1] - want.torque_on_j).norm() <= 1e-14 * T);
    }
    CHECK(e.potential == Approx(energy).epsilon(1e-14));
    CHECK(e.dissipation == Approx(dissipation).epsilon(1e-14));

    // Two more bonds make a tail shorter than any lane width: those two, and only those, take
    // the scalar kernel.
    for (std::size_t k = 0; k < 2; ++k) bonds.add(0, 2, bonds.rest(1), ab);
    ft.reset(p.size());
    accumulate_bond_forces<true, true>(p, bonds, ft);
    CHECK(bonds.scalar_evaluations == 2);
}
