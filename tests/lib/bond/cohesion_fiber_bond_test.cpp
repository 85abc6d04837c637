// The cohesion fiber bond evaluated on two spheres written by hand and at random states
// (DESIGN.md §3, STYLE.md §7.1–7.4): hand values, zero force at creation, force = -grad U,
// action and reaction, objectivity, symmetry in i and j, dissipative damping, breakage.

#include "lib/bond/cohesion_fiber_bond.hpp"

#include <Eigen/Core>
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>

#include "tests/lib/test_support.hpp"

using namespace fiberdem;
using namespace fiberdem::test;

namespace {

using Vec12 = Eigen::Matrix<double, 12, 1>;

// Round-off of a handful of flops on O(1) quantities: a few hundred ulps.
constexpr double round_off = 1e-13;
// Central differences with h = 1e-6 of the length / angle scale: truncation O(h^2) ~ 1e-12 and
// cancellation eps U / h ~ 1e-10 relative; 1e-6 leaves margin for unlucky configurations.
constexpr double gradient_tol = 1e-6;
constexpr double fd_step = 1e-6;  // relative to s_0 for displacements, in rad for rotations
constexpr int random_states = 50;

BondSphere sphere_a() { return solid_sphere(r_a, rho_a, material_a); }
BondSphere sphere_b() { return solid_sphere(r_b, rho_b, material_b); }

/// (F_i, tau_i, F_j, tau_j) of a result.
Vec12 generalized_force(const BondResult& r) {
    Vec12 g;
    g << -r.force_on_j, r.torque_on_i, r.force_on_j, r.torque_on_j;
    return g;
}

/// The ends with generalised coordinate k moved by h: 0-2 x_i, 3-5 rotation of i (world frame,
/// on the left), 6-8 x_j, 9-11 rotation of j.
BondEnds moved(const BondEnds& e, int k, double h) {
    BondEnds p = e;
    const Vec3 d = h * Vec3::Unit(k % 3);
    switch (k / 3) {
        case 0:
            p.x_i += d;
            break;
        case 1:
            p.q_i = turned(d, p.q_i);
            break;
        case 2:
            p.x_j += d;
            break;
        default:
            p.q_j = turned(d, p.q_j);
            break;
    }
    return p;
}

/// -dU/dq by central differences.
template <bool Bending>
Vec12 numerical_force(const BondCoefficients& c, const BondRest& rest, const BondEnds& e) {
    Vec12 g;
    for (int k = 0; k < 12; ++k) {
        const double h = (k / 3) % 2 == 0 ? fd_step * rest.s_0 : fd_step;
        const double U_plus = evaluate<Bending, false>(c, rest, moved(e, k, h)).energy;
        const double U_minus = evaluate<Bending, false>(c, rest, moved(e, k, -h)).energy;
        g[k] = -(U_plus - U_minus) / (2.0 * h);
    }
    return g;
}

/// Rigid rotation Q of a whole two-sphere state about the origin.
BondEnds rotated(const Quat& Q, const BondEnds& e) {
    return BondEnds{Q * e.x_i,
                    Q * e.x_j,
                    Q * e.v_i,
                    Q * e.v_j,
                    Q * e.omega_i,
                    Q * e.omega_j,
                    (Q * e.q_i).normalized(),
                    (Q * e.q_j).normalized()};
}

/// A straight pair along world x with identity orientations, rest taken there.
struct AxialPair {
    BondCoefficients c;
    BondStiffness k;  ///< c at s_0_ab
    BondRest rest;
    BondEnds ends;
};

AxialPair axial_pair() {
    AxialPair p;
    p.c = BondCoefficients::from_materials(sphere_a(), sphere_b(), s_max_ab);
    p.k = p.c.at(s_0_ab);
    p.ends = BondEnds{Vec3::Zero(), s_0_ab * Vec3::UnitX(), Vec3::Zero(),     Vec3::Zero(),
                      Vec3::Zero(), Vec3::Zero(),           Quat::Identity(), Quat::Identity()};
    p.rest = rest_from_current(p.ends, r_a, r_b);
    return p;
}

}  // namespace

// --- hand values ---

TEST_CASE("cohesion fiber bond: axial stretch and approach give F_n = k_n (s_0 - s) - d_n v_n",
          "[bond][model]") {
    AxialPair p = axial_pair();
    const double s_0 = s_0_ab;
    const double s = 1.01 * s_0;
    p.ends.x_j = s * Vec3::UnitX();
    p.ends.v_i = -0.01 * Vec3::UnitX();
    p.ends.v_j = 0.02 * Vec3::UnitX();  // v_n = 0.02 - (-0.01) = 0.03 m/s

    const BondResult r = evaluate<true, true>(p.c, p.rest, p.ends);
    const double F_n = p.k.k_n * (s_0 - s) - p.k.d_n * 0.03;
    const double force_scale = p.k.k_n * s_0;
    CHECK(r.normal_force == Approx(F_n).epsilon(round_off));
    CHECK((r.force_on_j - F_n * Vec3::UnitX()).norm() <= round_off * force_scale);
    CHECK(r.torque_on_i.norm() <= round_off * force_scale * s_0);
    CHECK(r.torque_on_j.norm() <= round_off * force_scale * s_0);
    CHECK(r.energy == Approx(0.5 * p.k.k_n * (0.01 * s_0) * (0.01 * s_0)).epsilon(1e-10));
    CHECK(r.dissipation == Approx(p.k.d_n * 0.03 * 0.03).epsilon(round_off));
    CHECK(r.strain == Approx(0.01).epsilon(1e-12));
    CHECK(r.shear_force <= round_off * force_scale);
    CHECK_FALSE(r.broken);
}

TEST_CASE("cohesion fiber bond: a sideways shift delta of j gives the shear spring by hand",
          "[bond][model]") {
    AxialPair p = axial_pair();
    const double s_0 = s_0_ab;
    const double delta = 0.02 * s_0;
    p.ends.x_j = Vec3(s_0, delta, 0.0);

    const BondResult r = evaluate<true, false>(p.c, p.rest, p.ends);
    // n = (s_0, delta, 0)/s; the material points stay at A_j - A_i = -s_0 x, so
    // s_t = P(n)(-s_0 x) = (s_0/s^2)(-delta^2, s_0 delta, 0), |s_t| = s_0 delta / s, and the force
    // on j is k_n (s_0 - s) n + (n.w / s) k_t s_t with n.w = -s_0^2 / s.
    const double s = std::sqrt(s_0 * s_0 + delta * delta);
    const Vec3 n(s_0 / s, delta / s, 0.0);
    const Vec3 s_t = s_0 / (s * s) * Vec3(-delta * delta, s_0 * delta, 0.0);
    const Vec3 force_on_j = p.k.k_n * (s_0 - s) * n - (s_0 * s_0) / (s * s) * p.k.k_t * s_t;
    const double l_i = s_0 * r_a / (r_a + r_b);
    const double l_j = s_0 * r_b / (r_a + r_b);
    // tau_i = A_i x k_t s_t, tau_j = -A_j x k_t s_t with A_i = l_i x, A_j = -l_j x.
    const Vec3 torque_on_i = l_i * p.k.k_t * s_t.y() * Vec3::UnitZ();
    const Vec3 torque_on_j = l_j * p.k.k_t * s_t.y() * Vec3::UnitZ();
    const double energy = 0.5 * p.k.k_n * (s - s_0) * (s - s_0) +
                          0.5 * p.k.k_t * (s_0 * delta / s) * (s_0 * delta / s);

    const double force_scale = force_on_j.norm();
    CHECK((r.force_on_j - force_on_j).norm() <= 1e-10 * force_scale);
    CHECK((r.torque_on_i - torque_on_i).norm() <= 1e-10 * torque_on_i.norm());
    CHECK((r.torque_on_j - torque_on_j).norm() <= 1e-10 * torque_on_j.norm());
    CHECK(r.energy == Approx(energy).epsilon(1e-10));
    // For small delta this is the seed's F_t = -k_t s_t: the force on j is -k_t delta y to
    // first order (the O(delta^2) terms are 2e-2 relative here).
    CHECK(r.force_on_j.y() == Approx(-p.k.k_t * delta).epsilon(0.03));
}

TEST_CASE("cohesion fiber bond: bending j by phi about a transverse axis gives k_b sin(phi)",
          "[bond][model]") {
    AxialPair p = axial_pair();
    const double phi = 0.3;
    p.ends.q_j = Quat(Eigen::AngleAxisd(phi, Vec3::UnitZ()));
    // The rotational part alone: the difference to the model without bending.
    const BondResult with = evaluate<true, false>(p.c, p.rest, p.ends);
    const BondResult without = evaluate<false, false>(p.c, p.rest, p.ends);
    // U_bend = 2 k_b |v|^2 with |v| = sin(phi/2): dU/dphi = k_b sin(phi).
    const double M = p.k.k_b * std::sin(phi);
    CHECK(with.energy - without.energy ==
          Approx(2.0 * p.k.k_b * std::sin(phi / 2) * std::sin(phi / 2)).epsilon(1e-12));
    CHECK((with.force_on_j - without.force_on_j).norm() <= round_off * p.k.k_n * s_0_ab);
    CHECK((with.torque_on_j - without.torque_on_j - (-M * Vec3::UnitZ())).norm() <= 1e-12 * M);
    CHECK((with.torque_on_i - without.torque_on_i - (M * Vec3::UnitZ())).norm() <= 1e-12 * M);
    CHECK(with.bending_moment == Approx(M).epsilon(1e-12));
    CHECK(std::abs(with.twist_moment) <= 1e-12 * M);
}

TEST_CASE("cohesion fiber bond: twisting j by phi about the axis gives k_tw sin(phi) and no shear",
          "[bond][model]") {
    AxialPair p = axial_pair();
    const double phi = 0.4;
    p.ends.q_j = Quat(Eigen::AngleAxisd(phi, Vec3::UnitX()));
    const BondResult r = evaluate<true, false>(p.c, p.rest, p.ends);
    const double M = p.k.k_tw * std::sin(phi);
    // A_j lies on the axis, so a twist moves no material point: no force, only the twist moment.
    CHECK(r.force_on_j.norm() <= round_off * p.k.k_n * s_0_ab);
    CHECK((r.torque_on_j - (-M * Vec3::UnitX())).norm() <= 1e-12 * M);
    CHECK((r.torque_on_i - (M * Vec3::UnitX())).norm() <= 1e-12 * M);
    CHECK(r.energy ==
          Approx(2.0 * p.k.k_tw * std::sin(phi / 2) * std::sin(phi / 2)).epsilon(1e-12));
    CHECK(r.twist_moment == Approx(-M).epsilon(1e-12));
    CHECK(r.bending_moment <= 1e-12 * M);

    // bending = off is the seed's two-force model: a twist costs nothing.
    const BondResult plain = evaluate<false, false>(p.c, p.rest, p.ends);
    CHECK(plain.energy <= round_off * p.k.k_tw);
    CHECK(plain.torque_on_j.norm() <= round_off * p.k.k_tw);
}

// --- zero force at creation ---

TEST_CASE("cohesion fiber bond: keep_original_shape on gives zero force and torque on a helix",
          "[bond][model][creation]") {
    Random rng(11);
    const auto x = helix(12, 2.0e-3, 0.5, 0.4e-3, Vec3(1e-3, -2e-3, 0.5e-3));
    for (std::size_t k = 0; k + 1 < x.size(); ++k) {
        const BondEnds e{x[k],         x[k + 1],     Vec3::Zero(),   Vec3::Zero(),
                         Vec3::Zero(), Vec3::Zero(), rng.rotation(), rng.rotation()};
        const double s_0 = (x[k + 1] - x[k]).norm();
        const BondCoefficients c =
            BondCoefficients::from_materials(sphere_a(), sphere_b(), 1.5 * s_0);
        const BondRest rest = rest_from_current(e, r_a, r_b);
        const BondResult r = evaluate<true, true>(c, rest, e);
        INFO("bond " << k);
        // Scales: the force at 100 % strain, the bending moment at 1 rad.
        CHECK(r.force_on_j.norm() <= round_off * c.at(s_0).k_n * s_0);
        CHECK(r.torque_on_i.norm() <= round_off * c.at(s_0).k_b);
        CHECK(r.torque_on_j.norm() <= round_off * c.at(s_0).k_b);
        CHECK(r.energy <= round_off * round_off * c.at(s_0).k_n * s_0 * s_0);
        CHECK(rest.l_i == Approx(s_0 * r_a / (r_a + r_b)).epsilon(round_off));
        CHECK(rest.l_j == Approx(s_0 * r_b / (r_a + r_b)).epsilon(round_off));
    }
}

TEST_CASE("cohesion fiber bond: keep_original_shape off gives zero force on a straight fiber",
          "[bond][model][creation]") {
    Random rng(12);
    // Straight fiber along a random direction; every sphere carries the same orientation whose
    // body x is that direction (a random roll about it), as the rotation-minimising frame is.
    const Vec3 dir = rng.unit_vector();
    const Quat q =
        (frame_with_x(dir) * Quat(Eigen::AngleAxisd(rng.uniform(-pi, pi), Vec3::UnitX())))
            .normalized();
    REQUIRE((q * Vec3::UnitX() - dir).norm() < round_off);
    const Vec3 origin = rng.vector(1e-3);
    for (int k = 0; k < 10; ++k) {
        const double s_0 = 1.0e-3 * (1.0 + 0.05 * k);  // spacings need not be equal
        const BondEnds e{origin + k * 1.2e-3 * dir,
                         origin + (k * 1.2e-3 + s_0) * dir,
                         Vec3::Zero(),
                         Vec3::Zero(),
                         Vec3::Zero(),
                         Vec3::Zero(),
                         q,
                         q};
        const BondCoefficients c =
            BondCoefficients::from_materials(sphere_a(), sphere_b(), 1.5 * s_0);
        const BondResult r = evaluate<true, true>(c, rest_straight(s_0, r_a, r_b), e);
        INFO("bond " << k);
        CHECK(r.force_on_j.norm() <= round_off * c.at(s_0).k_n * s_0);
        CHECK(r.torque_on_i.norm() <= round_off * c.at(s_0).k_b);
        CHECK(r.torque_on_j.norm() <= round_off * c.at(s_0).k_b);
        CHECK(r.energy <= round_off * round_off * c.at(s_0).k_n * s_0 * s_0);
    }
}

// --- force is the gradient of the energy ---

namespace {

template <bool Bending>
void check_force_is_minus_gradient(std::uint64_t seed) {
    Random rng(seed);
    for (int state = 0; state < random_states; ++state) {
        // Up to 5 % stretch per centre and 0.3 rad per axis of rotation per sphere.
        const RandomBond b = random_bond(rng, 0.05, 0.3, 0.0);
        const Vec12 analytic = generalized_force(evaluate<Bending, false>(b.c, b.rest, b.ends));
        const Vec12 numeric = numerical_force<Bending>(b.c, b.rest, b.ends);
        const double force_err = (analytic.segment<3>(0) - numeric.segment<3>(0)).norm() +
                                 (analytic.segment<3>(6) - numeric.segment<3>(6)).norm();
        const double force_norm = analytic.segment<3>(0).norm() + analytic.segment<3>(6).norm();
        const double torque_err = (analytic.segment<3>(3) - numeric.segment<3>(3)).norm() +
                                  (analytic.segment<3>(9) - numeric.segment<3>(9)).norm();
        const double torque_norm = analytic.segment<3>(3).norm() + analytic.segment<3>(9).norm();
        INFO("state " << state << ": analytic " << analytic.transpose() << "\nnumeric  "
                      << numeric.transpose());
        CHECK(force_err <= gradient_tol * force_norm);
        CHECK(torque_err <= gradient_tol * torque_norm);
    }
}

}  // namespace

TEST_CASE("cohesion fiber bond: force is minus the energy gradient, bending on",
          "[bond][model][gradient]") {
    check_force_is_minus_gradient<true>(21);
}

TEST_CASE("cohesion fiber bond: force is minus the energy gradient, bending off",
          "[bond][model][gradient]") {
    check_force_is_minus_gradient<false>(22);
}

// --- action and reaction ---

TEST_CASE("cohesion fiber bond: forces and torques balance, including damping",
          "[bond][model][momentum]") {
    Random rng(31);
    for (int state = 0; state < random_states; ++state) {
        const RandomBond b = random_bond(rng, 0.05, 0.3, 0.05);
        auto check = [&](const BondResult& r) {
            // Force on i is -force_on_j by construction (the loop writes it once); the angular
            // balance about x_i: tau_i + tau_j + (x_j - x_i) x F_j = 0.
            const Vec3 d = b.ends.x_j - b.ends.x_i;
            const Vec3 balance = r.torque_on_i + r.torque_on_j + d.cross(r.force_on_j);
            const double scale =
                r.torque_on_i.norm() + r.torque_on_j.norm() + d.norm() * r.force_on_j.norm();
            INFO("state " << state);
            CHECK(balance.norm() <= round_off * scale);
        };
        check(evaluate<true, true>(b.c, b.rest, b.ends));
        check(evaluate<false, true>(b.c, b.rest, b.ends));
        check(evaluate<true, false>(b.c, b.rest, b.ends));
        check(evaluate<false, false>(b.c, b.rest, b.ends));
    }
}

// --- invariance ---

TEST_CASE("cohesion fiber bond: a rigid rotation of the state rotates forces and keeps the energy",
          "[bond][model][objectivity]") {
    Random rng(41);
    for (int state = 0; state < random_states; ++state) {
        const RandomBond b = random_bond(rng, 0.05, 0.3, 0.05);
        const Quat Q = rng.rotation();
        const BondResult r = evaluate<true, true>(b.c, b.rest, b.ends);
        const BondResult rq = evaluate<true, true>(b.c, b.rest, rotated(Q, b.ends));
        const double f = r.force_on_j.norm();
        const double t = r.torque_on_i.norm() + r.torque_on_j.norm();
        INFO("state " << state);
        CHECK((rq.force_on_j - Q * r.force_on_j).norm() <= round_off * f);
        CHECK((rq.torque_on_i - Q * r.torque_on_i).norm() <= round_off * t);
        CHECK((rq.torque_on_j - Q * r.torque_on_j).norm() <= round_off * t);
        CHECK(rq.energy == Approx(r.energy).epsilon(1e-12));
        CHECK(rq.dissipation == Approx(r.dissipation).epsilon(1e-12));
    }
}

TEST_CASE("cohesion fiber bond: swapping i and j gives the same physics",
          "[bond][model][symmetry]") {
    Random rng(51);
    for (int state = 0; state < random_states; ++state) {
        const RandomBond b = random_bond(rng, 0.05, 0.3, 0.05);
        // The same bond stored the other way round: j first, its rest taken at the same
        // configuration, its coefficients from the swapped materials.
        const BondRest rest_swapped = rest_from_current(swapped(b.at_rest), r_b, r_a);
        const BondCoefficients c_swapped =
            BondCoefficients::from_materials(sphere_b(), sphere_a(), s_max_ab);

        const BondResult r = evaluate<true, true>(b.c, b.rest, b.ends);
        const BondResult rs = evaluate<true, true>(c_swapped, rest_swapped, swapped(b.ends));
        const double f = r.force_on_j.norm();
        const double t = r.torque_on_i.norm() + r.torque_on_j.norm();
        INFO("state " << state);
        CHECK(rs.energy == Approx(r.energy).epsilon(1e-12));
        CHECK(rs.dissipation == Approx(r.dissipation).epsilon(1e-12));
        CHECK((rs.force_on_j + r.force_on_j).norm() <= 1e-12 * f);  // force on (old) i
        CHECK((rs.torque_on_i - r.torque_on_j).norm() <= 1e-12 * t);
        CHECK((rs.torque_on_j - r.torque_on_i).norm() <= 1e-12 * t);
        CHECK(rs.bending_moment == Approx(r.bending_moment).epsilon(1e-10));
        CHECK(std::abs(rs.twist_moment) == Approx(std::abs(r.twist_moment)).epsilon(1e-10));
    }
}

// --- damping ---

namespace {

template <bool Bending>
void check_dissipation_is_minus_damping_power(std::uint64_t seed) {
    Random rng(seed);
    for (int state = 0; state < random_states; ++state) {
        const RandomBond b = random_bond(rng, 0.05, 0.3, 0.05);
        const BondResult damped = evaluate<Bending, true>(b.c, b.rest, b.ends);
        const BondResult elastic = evaluate<Bending, false>(b.c, b.rest, b.ends);
        // The dashpots are the difference of the two variants.
        const Vec3 F_j = damped.force_on_j - elastic.force_on_j;
        const Vec3 tau_i = damped.torque_on_i - elastic.torque_on_i;
        const Vec3 tau_j = damped.torque_on_j - elastic.torque_on_j;
        const double power = F_j.dot(b.ends.v_j - b.ends.v_i) + tau_i.dot(b.ends.omega_i) +
                             tau_j.dot(b.ends.omega_j);
        INFO("state " << state);
        CHECK(damped.dissipation > 0.0);
        CHECK(damped.dissipation == Approx(-power).epsilon(1e-12));
        CHECK(elastic.dissipation == 0.0);
        CHECK(damped.energy == elastic.energy);
    }
}

}  // namespace

TEST_CASE("cohesion fiber bond: damping dissipates exactly minus its power, bending on",
          "[bond][model][damping]") {
    check_dissipation_is_minus_damping_power<true>(61);
}

TEST_CASE("cohesion fiber bond: damping dissipates exactly minus its power, bending off",
          "[bond][model][damping]") {
    check_dissipation_is_minus_damping_power<false>(62);
}

namespace {

template <bool Bending>
void check_damping_vanishes_for_rigid_motion(std::uint64_t seed) {
    Random rng(seed);
    for (int state = 0; state < random_states; ++state) {
        RandomBond b = random_bond(rng, 0.05, 0.3, 0.0);
        // Whole-pair translation V and rotation Omega: v = V + Omega x x, omega = Omega.
        const Vec3 V = rng.vector(0.05);
        const Vec3 Omega = rng.vector(100.0);
        b.ends.v_i = V + Omega.cross(b.ends.x_i);
        b.ends.v_j = V + Omega.cross(b.ends.x_j);
        b.ends.omega_i = b.ends.omega_j = Omega;
        const BondResult damped = evaluate<Bending, true>(b.c, b.rest, b.ends);
        const BondResult elastic = evaluate<Bending, false>(b.c, b.rest, b.ends);
        // Scale: the dashpot forces and moments at the speeds involved.
        const double speed = V.norm() + Omega.norm() * (b.ends.x_i.norm() + b.ends.x_j.norm());
        const double force_scale = (b.k.d_n + b.k.d_t) * speed;
        const double torque_scale = force_scale * s_0_ab + (b.k.d_b + b.k.d_tw) * Omega.norm();
        INFO("state " << state);
        CHECK((damped.force_on_j - elastic.force_on_j).norm() <= round_off * force_scale);
        CHECK((damped.torque_on_i - elastic.torque_on_i).norm() <= round_off * torque_scale);
        CHECK((damped.torque_on_j - elastic.torque_on_j).norm() <= round_off * torque_scale);
        CHECK(damped.dissipation <= round_off * force_scale * speed);
    }
}

}  // namespace

TEST_CASE("cohesion fiber bond: damping vanishes for a rigid motion, bending on",
          "[bond][model][damping]") {
    check_damping_vanishes_for_rigid_motion<true>(71);
}

TEST_CASE("cohesion fiber bond: damping vanishes for a rigid motion, bending off",
          "[bond][model][damping]") {
    check_damping_vanishes_for_rigid_motion<false>(72);
}

// --- breakage ---

TEST_CASE("cohesion fiber bond: beyond s_max the bond is broken and exerts nothing",
          "[bond][model][breakage]") {
    AxialPair p = axial_pair();
    p.ends.q_j = Quat(Eigen::AngleAxisd(0.2, Vec3::UnitY()));
    p.ends.v_j = Vec3(0.1, 0.2, 0.0);

    p.ends.x_j = (1.0 - 1e-12) * s_max_ab * Vec3::UnitX();
    const BondResult holding = evaluate<true, true>(p.c, p.rest, p.ends);
    CHECK_FALSE(holding.broken);
    CHECK(holding.force_on_j.norm() > 0.1 * p.k.k_n * (s_max_ab - s_0_ab));

    p.ends.x_j = (1.0 + 1e-12) * s_max_ab * Vec3::UnitX();
    const BondResult broken = evaluate<true, true>(p.c, p.rest, p.ends);
    CHECK(broken.broken);
    CHECK(broken.force_on_j == Vec3::Zero());
    CHECK(broken.torque_on_i == Vec3::Zero());
    CHECK(broken.torque_on_j == Vec3::Zero());
    CHECK(broken.energy == 0.0);
    CHECK(broken.dissipation == 0.0);
    CHECK(broken.strain == Approx(s_max_ab / s_0_ab - 1.0).epsilon(1e-10));
}
