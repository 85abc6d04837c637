// BondCoefficients::from_materials against DESIGN.md §3.1 and §3.2, by hand, for two different
// materials and unequal radii (STYLE.md §7.1).

#include "lib/bond/bond_coefficients.hpp"

#include <catch2/catch.hpp>
#include <cmath>

#include "lib/math.hpp"

using namespace fiberdem;

namespace {

// The expected values below are the same formulas evaluated in a different order of operations,
// so they agree to a few ulps.
constexpr double round_off = 1e-14;

}  // namespace

TEST_CASE("bond coefficients: two different materials and unequal radii match DESIGN.md by hand",
          "[bond][coefficients]") {
    // Sphere i: Y = 2 GPa, nu = 0.3, r = 0.5 mm, density 1200; sphere j: Y = 0.5 GPa, nu = 0.45,
    // r = 0.8 mm, density 900. Damping ratios differ between the materials.
    const FiberMaterial mat_i{2.0e9, 0.3, 0.2, 0.1};
    const FiberMaterial mat_j{5.0e8, 0.45, 0.4, 0.3};
    const double m_i = 1200.0 * 4.0 / 3.0 * pi * 0.5e-3 * 0.5e-3 * 0.5e-3;
    const double m_j = 900.0 * 4.0 / 3.0 * pi * 0.8e-3 * 0.8e-3 * 0.8e-3;
    const double I_i = 2.0 / 5.0 * m_i * 0.5e-3 * 0.5e-3;
    const double I_j = 2.0 / 5.0 * m_j * 0.8e-3 * 0.8e-3;
    const BondSphere i{0.5e-3, m_i, I_i, mat_i};
    const BondSphere j{0.8e-3, m_j, I_j, mat_j};
    const double s_0 = 1.25e-3;
    const double s_max = 1.6e-3;

    const BondCoefficients set = BondCoefficients::from_materials(i, j, s_max);
    const BondCoefficients& c = set;
    const BondStiffness k = set.at(s_0);  // the bond's own, from the shared set

    // 1/Y* = (1 - nu_i^2)/Y_i + (1 - nu_j^2)/Y_j (the symmetric form, not the seed's (1 - nu_j)).
    const double Y_star = 1.0 / ((1.0 - 0.3 * 0.3) / 2.0e9 + (1.0 - 0.45 * 0.45) / 5.0e8);
    // 1/G* = 2(2 - nu_i)(1 + nu_i)/Y_i + 2(2 - nu_j)(1 + nu_j)/Y_j
    const double G_star =
        1.0 / (2.0 * (2.0 - 0.3) * (1.0 + 0.3) / 2.0e9 + 2.0 * (2.0 - 0.45) * (1.0 + 0.45) / 5.0e8);
    const double r_star = 0.5e-3 * 0.8e-3 / (0.5e-3 + 0.8e-3);
    const double m_star = m_i * m_j / (m_i + m_j);
    const double I_star = I_i * I_j / (I_i + I_j);
    const double A = pi * r_star * r_star;
    const double I_area = pi * r_star * r_star * r_star * r_star / 4.0;
    const double J_area = 2.0 * I_area;
    const double k_n = Y_star * A / s_0;
    const double k_t = G_star * A / s_0;
    const double k_b = Y_star * I_area / s_0;
    const double k_tw = G_star * J_area / s_0;
    // The pair damping ratio is the mean of the two materials' (lib/bond/bond_coefficients.cpp).
    const double D_n = (0.2 + 0.4) / 2.0;
    const double D_t = (0.1 + 0.3) / 2.0;
    const double d_n = 2.0 * D_n * std::sqrt(k_n * m_star);
    const double d_t = 2.0 * D_t * std::sqrt(k_t * m_star);
    const double d_b = 2.0 * D_t * std::sqrt(k_b * I_star);
    const double d_tw = 2.0 * D_t * std::sqrt(k_tw * I_star);

    // A few of them as plain decimals, so that a wrong formula in both places still shows:
    // Y* = 1/(0.91/2e9 + 0.7975/5e8) = 1/(4.55e-10 + 1.595e-9) = 4.87805e8 Pa,
    // r* = 0.4e-6/1.3e-3 = 3.07692e-4 m.
    CHECK(Y_star == Approx(4.87805e8).epsilon(1e-5));
    CHECK(r_star == Approx(3.07692e-4).epsilon(1e-5));

    CHECK(c.Y_star == Approx(Y_star).epsilon(round_off));
    CHECK(c.G_star == Approx(G_star).epsilon(round_off));
    CHECK(c.r_star == Approx(r_star).epsilon(round_off));
    CHECK(c.m_star == Approx(m_star).epsilon(round_off));
    CHECK(c.I_star == Approx(I_star).epsilon(round_off));
    CHECK(c.A == Approx(A).epsilon(round_off));
    CHECK(c.I_area == Approx(I_area).epsilon(round_off));
    CHECK(k.k_n == Approx(k_n).epsilon(round_off));
    CHECK(k.k_t == Approx(k_t).epsilon(round_off));
    CHECK(k.k_b == Approx(k_b).epsilon(round_off));
    CHECK(k.k_tw == Approx(k_tw).epsilon(round_off));
    CHECK(k.d_n == Approx(d_n).epsilon(round_off));
    CHECK(k.d_t == Approx(d_t).epsilon(round_off));
    CHECK(k.d_b == Approx(d_b).epsilon(round_off));
    CHECK(k.d_tw == Approx(d_tw).epsilon(round_off));
    CHECK(c.s_max == s_max);
}

TEST_CASE("bond coefficients: swapping i and j gives the same coefficients",
          "[bond][coefficients]") {
    const FiberMaterial mat_i{2.0e9, 0.3, 0.2, 0.1};
    const FiberMaterial mat_j{5.0e8, 0.45, 0.4, 0.3};
    const BondSphere i{0.5e-3, 6.3e-7, 6.3e-14, mat_i};
    const BondSphere j{0.8e-3, 1.9e-6, 4.9e-13, mat_j};
    const BondCoefficients a = BondCoefficients::from_materials(i, j, 1.6e-3);
    const BondCoefficients b = BondCoefficients::from_materials(j, i, 1.6e-3);
    // Every formula is a sum or product of one term per sphere; IEEE addition and multiplication
    // are commutative, so the swapped coefficients are equal bit for bit.
    CHECK(a.Y_star == b.Y_star);
    CHECK(a.G_star == b.G_star);
    CHECK(a.r_star == b.r_star);
    CHECK(a.m_star == b.m_star);
    CHECK(a.I_star == b.I_star);
    CHECK(a.A == b.A);
    CHECK(a.I_area == b.I_area);
    CHECK(a.at(1.25e-3).k_n == b.at(1.25e-3).k_n);
    CHECK(a.at(1.25e-3).k_t == b.at(1.25e-3).k_t);
    CHECK(a.at(1.25e-3).k_b == b.at(1.25e-3).k_b);
    CHECK(a.at(1.25e-3).k_tw == b.at(1.25e-3).k_tw);
    CHECK(a.at(1.25e-3).d_n == b.at(1.25e-3).d_n);
    CHECK(a.at(1.25e-3).d_t == b.at(1.25e-3).d_t);
    CHECK(a.at(1.25e-3).d_b == b.at(1.25e-3).d_b);
    CHECK(a.at(1.25e-3).d_tw == b.at(1.25e-3).d_tw);
}

TEST_CASE("bond coefficients: equal materials give Y* = Y / (2 (1 - nu^2)) and r* = r / 2",
          "[bond][coefficients]") {
    const FiberMaterial m{1.0e7, 0.25, 0.0, 0.0};
    const BondSphere s{1.0e-3, 4.0e-6, 1.6e-12, m};
    const BondCoefficients c = BondCoefficients::from_materials(s, s, 3.0e-3);
    CHECK(c.Y_star == Approx(1.0e7 / (2.0 * (1.0 - 0.0625))).epsilon(round_off));
    CHECK(c.G_star == Approx(1.0e7 / (4.0 * 1.75 * 1.25)).epsilon(round_off));
    CHECK(c.r_star == Approx(0.5e-3).epsilon(round_off));
    CHECK(c.m_star == Approx(2.0e-6).epsilon(round_off));
    CHECK(c.I_star == Approx(0.8e-12).epsilon(round_off));
    // Zero damping ratios give zero dashpots.
    CHECK(c.at(2.0e-3).d_n == 0.0);
    CHECK(c.at(2.0e-3).d_t == 0.0);
    CHECK(c.at(2.0e-3).d_b == 0.0);
    CHECK(c.at(2.0e-3).d_tw == 0.0);
}
