// Bond creation at insertion (DESIGN.md §3.1): which pairs are bonded, with which rest state and
// coefficients, and the two validation errors.

#include "lib/bond/bond_creation.hpp"

#include <catch2/catch.hpp>
#include <string>
#include <vector>

#include "lib/bond/bond_term.hpp"
#include "tests/lib/test_support.hpp"

using namespace fiberdem;
using namespace fiberdem::test;
using Catch::Matchers::Contains;

namespace {

// Round-off of a few flops on O(1) quantities.
constexpr double round_off = 1e-13;

// A helix of 8 spheres: spacing 1.066 mm, next-but-one distance 2.08 mm.
const std::vector<Vec3> helix_points = helix(8, 2.0e-3, 0.5, 0.4e-3, Vec3(0.0, 0.0, 0.0));
constexpr double r = 0.5e-3;
constexpr double rho = 1000.0;
const std::vector<FiberMaterial> materials{material_a, material_b};

double spacing(const std::vector<Vec3>& x) { return (x[1] - x[0]).norm(); }

}  // namespace

TEST_CASE("bond creation: consecutive spheres are bonded with zero force when keeping the shape",
          "[bond][creation]") {
    Random rng(81);
    Particles p = chain(helix_points, r, rho);
    for (std::size_t k = 0; k < p.size(); ++k) {
        p.orientation[k] = rng.rotation();
        p.material[k] = static_cast<std::int32_t>(k % 2);  // alternate the two materials
    }
    Bonds bonds;
    const FiberBondSpec spec{0, p.size(), false, 1.5e-3, true};
    REQUIRE_FALSE(create_fiber_bonds(p, materials, spec, bonds));

    REQUIRE(bonds.size() == p.size() - 1);
    REQUIRE(bonds.count_intact() == p.size() - 1);
    for (std::size_t b = 0; b < bonds.size(); ++b) {
        INFO("bond " << b);
        CHECK(bonds.i[b] == static_cast<std::int32_t>(b));
        CHECK(bonds.j[b] == static_cast<std::int32_t>(b + 1));
        const double s_0 = (helix_points[b + 1] - helix_points[b]).norm();
        CHECK(bonds.s_0[b] == Approx(s_0).epsilon(round_off));
        CHECK(bonds.coeff(b).s_max == 1.5e-3);
        // Coefficients from the two spheres' own materials.
        const BondSphere si{r, p.mass[b], p.inertia[b], materials[b % 2]};
        const BondSphere sj{r, p.mass[b + 1], p.inertia[b + 1], materials[(b + 1) % 2]};
        const BondCoefficients c = BondCoefficients::from_materials(si, sj, 1.5e-3);
        CHECK(bonds.stiffness(b).k_n == Approx(c.at(s_0).k_n).epsilon(round_off));
        CHECK(bonds.stiffness(b).d_t == Approx(c.at(s_0).d_t).epsilon(round_off));
    }

    ForceTorque ft;
    ft.reset(p.size());
    const TermEnergy e = accumulate_bond_forces<true, true>(p, bonds, ft);
    const double k_n = bonds.stiffness(0).k_n;
    const double k_b = bonds.stiffness(0).k_b;
    for (std::size_t k = 0; k < p.size(); ++k) {
        INFO("sphere " << k);
        CHECK(ft.force[k].norm() <= round_off * k_n * 1e-3);
        CHECK(ft.torque[k].norm() <= round_off * k_b);
    }
    CHECK(e.potential <= round_off * round_off * k_n * 1e-6);
}

TEST_CASE("bond creation: without keeping the shape a straight fiber is at rest",
          "[bond][creation]") {
    std::vector<Vec3> x;
    const Vec3 dir = Vec3(1.0, 2.0, -0.5).normalized();
    for (int k = 0; k < 6; ++k) x.push_back(Vec3(1e-3, 0.0, 2e-3) + k * 1.0e-3 * dir);
    Particles p = chain(x, r, rho);
    const Quat q = frame_with_x(dir);  // body x = fiber direction
    for (auto& qk : p.orientation) qk = q;
    Bonds bonds;
    REQUIRE_FALSE(create_fiber_bonds(p, materials, {0, p.size(), false, 1.5e-3, false}, bonds));
    REQUIRE(bonds.size() == 5);
    REQUIRE(bonds.shapes.size() == 1);  // one straight shape for the fiber's equal spheres
    for (const BondShape& rest : bonds.shapes) {
        CHECK(rest.a_i == Vec3::UnitX());
        CHECK(rest.a_j == -Vec3::UnitX());
        CHECK(rest.q_rel0.isApprox(Quat::Identity()));
    }
    ForceTorque ft;
    ft.reset(p.size());
    accumulate_bond_forces<true, true>(p, bonds, ft);
    for (std::size_t k = 0; k < p.size(); ++k) {
        CHECK(ft.force[k].norm() <= round_off * bonds.stiffness(0).k_n * 1e-3);
        CHECK(ft.torque[k].norm() <= round_off * bonds.stiffness(0).k_b);
    }
}

TEST_CASE("bond creation: a closed fiber also bonds the last sphere to the first",
          "[bond][creation]") {
    std::vector<Vec3> x;
    const int n = 8;
    const double R = 0.5e-3 / std::sin(pi / n);  // spacing 1 mm
    for (int k = 0; k < n; ++k)
        x.push_back(R * Vec3(std::cos(2 * pi * k / n), std::sin(2 * pi * k / n), 0.0));
    Particles p = chain(x, r, rho);
    Bonds bonds;
    REQUIRE_FALSE(create_fiber_bonds(p, materials, {0, p.size(), true, 1.3e-3, true}, bonds));
    REQUIRE(bonds.size() == static_cast<std::size_t>(n));
    CHECK(bonds.i.back() == n - 1);
    CHECK(bonds.j.back() == 0);
    CHECK(bonds.rest(bonds.size() - 1).s_0 == Approx(1.0e-3).epsilon(1e-12));
}

TEST_CASE("bond creation: maxDistanceBond at or below the spacing is an error: no bond would form",
          "[bond][creation][validation]") {
    Particles p = chain(helix_points, r, rho);
    Bonds bonds;
    // A bond from an earlier fiber must survive untouched.
    REQUIRE_FALSE(create_fiber_bonds(p, materials, {0, 2, false, 1.5e-3, true}, bonds));
    REQUIRE(bonds.size() == 1);

    for (const double s_max : {0.5e-3, spacing(helix_points)}) {
        INFO("s_max = " << s_max);
        const auto error =
            create_fiber_bonds(p, materials, {0, p.size(), false, s_max, true}, bonds);
        REQUIRE(error);
        CHECK_THAT(*error, Contains("no bond would form"));
        CHECK_THAT(*error, Contains("maxDistanceBond"));
        CHECK(bonds.size() == 1);
    }
}

TEST_CASE("bond creation: maxDistanceBond reaching the next-but-one sphere is an error: skip",
          "[bond][creation][validation]") {
    Particles p = chain(helix_points, r, rho);
    Bonds bonds;
    const double next_but_one = (helix_points[2] - helix_points[0]).norm();
    for (const double s_max : {next_but_one, 3.0e-3}) {
        INFO("s_max = " << s_max);
        const auto error =
            create_fiber_bonds(p, materials, {0, p.size(), false, s_max, true}, bonds);
        REQUIRE(error);
        CHECK_THAT(*error, Contains("skip"));
        CHECK_THAT(*error, Contains("next-but-one"));
        CHECK(bonds.size() == 0);
    }
    // Just below the next-but-one distance is valid.
    CHECK_FALSE(
        create_fiber_bonds(p, materials, {0, p.size(), false, 0.999 * next_but_one, true}, bonds));
    CHECK(bonds.size() == p.size() - 1);
}

TEST_CASE("bond creation: a maxDistanceBond factor gives each bond its own, checked per bond",
          "[bond][creation]") {
    // Spacings 1, 2 and 1 mm along x: next-but-one distances 3 and 3 mm.
    Particles p = chain({{0, 0, 0}, {1e-3, 0, 0}, {3e-3, 0, 0}, {4e-3, 0, 0}}, r, rho);
    Bonds bonds;
    FiberBondSpec spec{0, p.size(), false, 0.0, false};
    spec.s_max_factor = 1.4;
    REQUIRE_FALSE(create_fiber_bonds(p, materials, spec, bonds));
    REQUIRE(bonds.size() == 3);
    CHECK(bonds.coeff(0).s_max == Approx(1.4e-3).epsilon(round_off));
    CHECK(bonds.coeff(1).s_max == Approx(2.8e-3).epsilon(round_off));
    CHECK(bonds.coeff(2).s_max == Approx(1.4e-3).epsilon(round_off));

    // 1.6 x 2 mm = 3.2 mm reaches spheres 0 and 2, 3 mm apart: named with the factor.
    spec.s_max_factor = 1.6;
    Bonds none;
    const auto error = create_fiber_bonds(p, materials, spec, none);
    REQUIRE(error);
    CHECK_THAT(*error, Contains("maxDistanceBond = 0.0032 m (maxDistanceBondFactor 1.6 x the "
                                "rest length of spheres 1 and 2) >= the distance 0.003 m of "
                                "spheres 0 and 2 (next-but-one)"));
    CHECK(none.size() == 0);
}
