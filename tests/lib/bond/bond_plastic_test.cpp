// Plastic bending and twist (docs/bond_model.md): a bond bent (or twisted) past its fully plastic
// moment and released keeps the residual rotation total - 2 asin(M_p / (2 k_b)) (total - M_p/k_b
// to O(phi^3)); the moment never exceeds M_p; the plastic work is M_p times the plastic rotation;
// the flow is objective; lanes and scalar kernel agree.

#include <catch2/catch.hpp>
#include <cmath>
#include <vector>

#include "lib/bond/bond_creation.hpp"
#include "lib/bond/bond_term.hpp"
#include "tests/lib/test_support.hpp"

using namespace fiberdem;
using namespace fiberdem::test;

namespace {

constexpr double r = 0.5e-3;       // [m]
constexpr double s_0 = 1.0e-3;     // touching spheres [m]
constexpr double sigma_y = 3.0e4;  // [Pa]

/// `pairs` separate straight two-sphere fibers along x (more than one run of lanes and a rest for
/// the scalar kernel), plastic.
struct Pairs {
    Particles p;
    Bonds bonds;
    std::vector<Vec3> rest_x;  // the centres at rest
};

Pairs plastic_pairs(std::size_t pairs) {
    FiberMaterial m{1.0e7, 0.3, 0.0, 0.0};
    m.sigma_y = sigma_y;
    Pairs f;
    for (std::size_t k = 0; k < pairs; ++k) {
        const double y = 3.0e-3 * static_cast<double>(k);
        f.p.add(Vec3(0.0, y, 0.0), r, 1000.0, static_cast<std::int32_t>(k), 0);
        f.p.add(Vec3(s_0, y, 0.0), r, 1000.0, static_cast<std::int32_t>(k), 0);
        REQUIRE_FALSE(create_fiber_bonds(f.p, {m}, {2 * k, 2, false, 1.9e-3, false}, f.bonds));
    }
    f.bonds.make_plastic();
    f.rest_x = f.p.position;
    return f;
}

/// Sphere j of every pair turned by `phi` about `axis` through the contact point, which keeps
/// the shear spring slack: only the rotational springs act.
void turn_j(Pairs& f, const Vec3& axis, double phi) {
    const Quat q(Eigen::AngleAxisd(phi, axis));
    for (std::size_t k = 0; k < f.p.size(); k += 2) {
        const Vec3 contact = 0.5 * (f.rest_x[k] + f.rest_x[k + 1]);
        f.p.position[k + 1] = contact + q * (f.rest_x[k + 1] - contact);
        f.p.orientation[k + 1] = q;
    }
}

/// The angle of bond b's rest rotation away from its shape's (identity) [rad].
double plastic_angle(const Bonds& bonds, std::size_t b) {
    const Quat& q = bonds.q_rel[b];
    return 2.0 * std::atan2(q.vec().norm(), std::abs(q.w()));
}

}  // namespace

TEST_CASE("a bond bent past M_p and released keeps total - 2 asin(M_p / 2 k_b)",
          "[bond][plastic]") {
    for (const bool twist : {false, true}) {
        Pairs f = plastic_pairs(9);
        const BondCoefficients& c = f.bonds.coeff(0);
        const BondStiffness k = f.bonds.stiffness(0);
        const double r3 = std::pow(c.r_star, 3);
        const double M_p =
            twist ? 2.0 * pi / 3.0 * sigma_y / std::sqrt(3.0) * r3 : 4.0 / 3.0 * sigma_y * r3;
        const double k_rot = twist ? k.k_tw : k.k_b;
        CHECK(M_p == Approx(twist ? c.T_p : c.M_p).epsilon(1e-15));
        const double phi_e = 2.0 * std::asin(M_p / (2.0 * k_rot));  // elastic limit
        const double total = 3.0 * phi_e;
        const Vec3 axis = twist ? Vec3::UnitX() : Vec3::UnitZ();
        const int n = 3000;
        double work = 0.0, most = 0.0;
        // Load to `total`, then unload until the moment vanishes.
        for (int step = 1; step <= n; ++step) {
            turn_j(f, axis, total * step / n);
            ForceTorque ft;
            ft.reset(f.p.size());
            work += accumulate_bond_forces<true, false, false, true>(f.p, f.bonds, ft).plastic;
            for (std::size_t b = 0; b < f.bonds.size(); ++b) {
                const BondResult o = evaluate<true, false>(
                    f.bonds.coeff(b), f.bonds.rest(b),
                    BondEnds{f.p.position[2 * b], f.p.position[2 * b + 1], Vec3::Zero(),
                             Vec3::Zero(), Vec3::Zero(), Vec3::Zero(), f.p.orientation[2 * b],
                             f.p.orientation[2 * b + 1]});
                most = std::max(most, twist ? std::abs(o.twist_moment) : o.bending_moment);
            }
        }
        const double residual = total - phi_e;
        INFO((twist ? "twist" : "bending") << ": total " << total << " rad, M_p/k " << M_p / k_rot);
        for (std::size_t b = 0; b < f.bonds.size(); ++b)
            CHECK(plastic_angle(f.bonds, b) == Approx(residual).epsilon(1e-9));
        // The reference of `fiberdem verify`: total - M_p/k, to O(phi_e^3).
        CHECK(std::abs(residual - (total - M_p / k_rot)) < phi_e * phi_e * phi_e);
        // The moment k sin(phi) stays within M_p (2 k sin(phi/2) = M_p at the cap).
        CHECK(most <= M_p * (1.0 + 1e-12));
        CHECK(most == Approx(k_rot * std::sin(phi_e)).epsilon(1e-9));
        // The plastic work: the cap's moment k sin(phi_e) over the plastic rotation, per bond.
        CHECK(work / 9.0 == Approx(k_rot * std::sin(phi_e) * residual).epsilon(2.0 / n));

        // Released: turned back to the residual rotation, no moment is left and no flow.
        turn_j(f, axis, residual);
        ForceTorque ft;
        ft.reset(f.p.size());
        const TermEnergy e = accumulate_bond_forces<true, false, false, true>(f.p, f.bonds, ft);
        CHECK(e.plastic == 0.0);
        for (std::size_t b = 0; b < f.bonds.size(); ++b) {
            CHECK(plastic_angle(f.bonds, b) == Approx(residual).epsilon(1e-9));
            const BondResult o = evaluate<true, false>(
                f.bonds.coeff(b), f.bonds.rest(b),
                BondEnds{f.p.position[2 * b], f.p.position[2 * b + 1], Vec3::Zero(), Vec3::Zero(),
                         Vec3::Zero(), Vec3::Zero(), f.p.orientation[2 * b],
                         f.p.orientation[2 * b + 1]});
            CHECK(o.bending_moment < 1e-9 * M_p);
            CHECK(std::abs(o.twist_moment) < 1e-9 * M_p);
        }
    }
}

TEST_CASE("plastic flow is objective: a rigid rotation of a yielding pair turns its forces",
          "[bond][plastic]") {
    Random rng(22);
    Pairs f = plastic_pairs(1);
    turn_j(f, Vec3(0.3, 0.2, 1.0).normalized(), 0.2);  // far past the elastic limit
    Pairs g = f;
    const Quat R = rng.rotation();
    for (std::size_t k = 0; k < g.p.size(); ++k) {
        g.p.position[k] = R * f.p.position[k];
        g.p.orientation[k] = R * f.p.orientation[k];
    }
    ForceTorque ft_f, ft_g;
    ft_f.reset(2);
    ft_g.reset(2);
    const TermEnergy e_f = accumulate_bond_forces<true, false, false, true>(f.p, f.bonds, ft_f);
    const TermEnergy e_g = accumulate_bond_forces<true, false, false, true>(g.p, g.bonds, ft_g);
    REQUIRE(e_f.plastic > 0.0);
    CHECK(e_g.plastic == Approx(e_f.plastic).epsilon(1e-10));
    CHECK(e_g.potential == Approx(e_f.potential).epsilon(1e-10));
    for (int k = 0; k < 2; ++k) {
        CHECK((ft_g.torque[k] - R * ft_f.torque[k]).norm() < 1e-10 * ft_f.torque[k].norm());
        CHECK((ft_g.force[k] - R * ft_f.force[k]).norm() < 1e-10 * ft_f.force[1].norm() + 1e-18);
    }
    // The rest rotation is a body-frame quantity: the same in both.
    CHECK(g.bonds.q_rel[0].angularDistance(f.bonds.q_rel[0]) < 1e-12);
    // Action and reaction: the net force vanishes and the net torque about the origin too.
    CHECK((ft_f.force[0] + ft_f.force[1]).norm() < 1e-12 * ft_f.force[1].norm() + 1e-20);
    const Vec3 L = ft_f.torque[0] + ft_f.torque[1] + f.p.position[0].cross(ft_f.force[0]) +
                   f.p.position[1].cross(ft_f.force[1]);
    CHECK(L.norm() < 1e-12 * ft_f.torque[1].norm());
}

TEST_CASE("below the yield moments a plastic bond is the elastic bond", "[bond][plastic]") {
    Random rng(2205);
    for (int trial = 0; trial < 20; ++trial) {
        const RandomBond b = random_bond(rng, 0.01, 0.02, 0.1);
        BondCoefficients c = b.c;
        c.M_p = c.T_p = 1.0e30;
        const BondResult e = evaluate<true, true>(c, b.rest, b.ends);
        const BondResult p = evaluate<true, true, true, double, false, true>(c, b.rest, b.ends);
        // The same to round-off (v is recomposed from its parts), and no flow.
        CHECK(p.plastic == 0.0);
        CHECK((p.force_on_j - e.force_on_j).norm() < 1e-12 * e.force_on_j.norm());
        CHECK((p.torque_on_i - e.torque_on_i).norm() < 1e-12 * e.torque_on_i.norm());
        CHECK((p.torque_on_j - e.torque_on_j).norm() < 1e-12 * e.torque_on_j.norm());
        CHECK(p.energy == Approx(e.energy).epsilon(1e-12));
    }
}
