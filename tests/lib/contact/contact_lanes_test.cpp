// The contact loop evaluates the touching pairs in lanes (lib/simd/lanes.hpp; four, or eight on
// a CPU with AVX-512): each lane must give its pair the scalar Hertz–Mindlin result to round-off,
// sticking or sliding, pushing or clamped, with or without a step, and with its history.

#include <catch2/catch.hpp>
#include <cstdint>
#include <vector>

#include "lib/contact/hertz_mindlin.hpp"
#include "lib/contact/sphere_contact_term.hpp"
#include "lib/simd/lanes.hpp"
#include "tests/lib/test_support.hpp"

using namespace fiberdem;

namespace {

const ContactMaterial glass{1.0e7, 0.3, 0.5, 0.4};
const ContactMaterial rubber{5.0e7, 0.25, 0.8, 0.3};

/// One contact's inputs, random: overlap up to 2 % of R*, a relative velocity whose tangential
/// part is slow (sticking) or fast (sliding), a history along any direction (also along the
/// normal, which the rotation drops), and sometimes a normal speed that clamps F_n at zero.
struct RandomContact {
    HertzMindlinCoefficients c;
    ContactKinematics k;
    Vec3 xi;
};

RandomContact random_contact(test::Random& rng, int case_k) {
    const double r_a = rng.uniform(0.5e-3, 1.0e-3), r_b = rng.uniform(0.5e-3, 1.0e-3);
    const double m_a = rng.uniform(1e-6, 1e-5), m_b = rng.uniform(1e-6, 1e-5);
    const HertzMindlinCoefficients c =
        HertzMindlinCoefficients::from(glass, rubber, r_a, r_b, m_a, m_b);
    const Vec3 n = rng.unit_vector();
    const double l = r_a + r_b;
    const double delta = rng.uniform(1e-7, 2e-2 * c.R_star);
    const double v_n = case_k % 5 == 4 ? 50.0 : rng.uniform(-0.5, 0.5);  // 50 m/s apart: clamp
    const Vec3 t = n.cross(rng.unit_vector()).normalized();
    const double v_t = case_k % 2 == 0 ? 1e-3 : 5.0;  // sticking, sliding
    RandomContact rc{c, ContactKinematics{delta, n, v_n * n + v_t * t, l * n, l * l}, Vec3::Zero()};
    if (case_k % 3 == 1) rc.xi = rng.vector(1e-6);              // any direction
    if (case_k % 7 == 6) rc.xi = 1e-6 * n + rng.vector(1e-12);  // almost along n
    return rc;
}

template <class L>
void check_lanes(test::Random& rng, double dt) {
    constexpr int W = L::width;
    using V = Eigen::Matrix<L, 3, 1>;
    for (int round = 0; round < 8; ++round) {
        std::vector<RandomContact> in;
        for (int l = 0; l < W; ++l) in.push_back(random_contact(rng, round * W + l));
        struct {
            L Y_star, G_star, R_star, m_star, beta, mu;
        } c{lanes<L>([&](int l) { return in[l].c.Y_star; }),
            lanes<L>([&](int l) { return in[l].c.G_star; }),
            lanes<L>([&](int l) { return in[l].c.R_star; }),
            lanes<L>([&](int l) { return in[l].c.m_star; }),
            lanes<L>([&](int l) { return in[l].c.beta; }),
            lanes<L>([&](int l) { return in[l].c.mu; })};
        const ContactKinematicsOf<L> k{lanes<L>([&](int l) { return in[l].k.delta; }),
                                       lanes3<L>([&](int l) { return in[l].k.n; }),
                                       lanes3<L>([&](int l) { return in[l].k.v_rel; }),
                                       lanes3<L>([&](int l) { return in[l].k.n_long; }),
                                       lanes<L>([&](int l) { return in[l].k.n_long2; })};
        V xi = lanes3<L>([&](int l) { return in[l].xi; });
        const ContactResultOf<L> r = hertz_mindlin<L>(c, k, xi, dt);
        for (int l = 0; l < W; ++l) {
            Vec3 xi_scalar = in[l].xi;
            const ContactResult s = hertz_mindlin(in[l].c, in[l].k, xi_scalar, dt);
            const double F = s.force_on_a.norm();
            CHECK((lane(r.force_on_a, l) - s.force_on_a).norm() <= 1e-13 * F);
            CHECK((lane(xi, l) - xi_scalar).norm() <= 1e-13 * xi_scalar.norm());
            CHECK(r.energy[l] == Approx(s.energy).epsilon(1e-13));
            CHECK(r.dissipation[l] ==
                  Approx(s.dissipation).epsilon(1e-12).margin(1e-12 * F * in[l].k.v_rel.norm()));
        }
    }
}

}  // namespace

TEST_CASE(
    "contact lanes: the kernel in four and in eight lanes is the scalar kernel, lane by "
    "lane",
    "[contact][hertz][lanes]") {
    test::Random rng(2026);
    for (const double dt : {1e-6, 0.0}) {
        check_lanes<LanesOf<4>>(rng, dt);
        check_lanes<LanesOf<8>>(rng, dt);
    }
    // The random cases reach both sides of every choice the kernel makes.
    int sliding = 0, clamped = 0, dropped = 0;
    for (int k = 0; k < 64; ++k) {
        RandomContact rc = random_contact(rng, k);
        const Vec3 xi_before = rc.xi;
        const ContactResult s = hertz_mindlin(rc.c, rc.k, rc.xi, 1e-6);
        const double F_n = s.force_on_a.dot(rc.k.n);
        const Vec3 F_t = s.force_on_a - F_n * rc.k.n;
        sliding += F_t.norm() >= (1.0 - 1e-12) * rc.c.mu * F_n && F_n > 0.0;
        clamped += F_n == 0.0;
        dropped += xi_before.norm() > 0.0 && std::abs(xi_before.normalized().dot(rc.k.n)) > 0.9999;
    }
    CHECK(sliding > 10);
    CHECK(clamped > 5);
    CHECK(dropped > 3);
}

TEST_CASE("contact lanes: the contact loop gives every pair its scalar result, two steps running",
          "[contact][lanes]") {
    // 37 separate pairs (spheres 2k and 2k+1), so that each sphere's force is one pair's: four
    // full runs of eight lanes and a part-filled one (or nine of four and one). One sphere of
    // every fifth pair is fixed (m* = the other's mass).
    test::Random rng(7);
    constexpr std::size_t pairs = 37;
    Particles p;
    std::vector<RandomContact> ref;
    for (std::size_t k = 0; k < pairs; ++k) {
        const double r_i = rng.uniform(0.5e-3, 1.0e-3), r_j = rng.uniform(0.5e-3, 1.0e-3);
        const Vec3 x_j = Vec3(0.01 * static_cast<double>(k), 0.0, 0.0);
        const Vec3 n = rng.unit_vector();  // from j to i
        const double delta = rng.uniform(1e-7, 1e-5);
        const auto fiber = static_cast<std::int32_t>(k);
        const auto j = p.add(x_j, r_j, 1200.0, fiber, 1);
        const auto i = p.add(x_j + (r_i + r_j - delta) * n, r_i, 2500.0, fiber, 0);
        // p.add appends: sphere 2k is j here, 2k+1 is i; the list's row is the lower index.
        p.velocity[i] = rng.vector(0.5);
        p.velocity[j] = rng.vector(0.5);
        p.angular_velocity[i] = rng.vector(300.0);
        p.angular_velocity[j] = rng.vector(300.0);
        if (k % 5 == 2) p.fixed[j] = 1;
    }
    REQUIRE(p.size() == 2 * pairs);

    SphereContactTerm term({glass, rubber}, nullptr, 0.2e-3, 1.0);
    std::vector<Vec3> history(pairs, Vec3::Zero());
    constexpr double dt = 1e-6;
    for (int step = 0; step < 2; ++step) {
        ForceTorque ft;
        ft.reset(p.size());
        const TermEnergy e = term.compute(p, ft, StepContext{step * dt, dt});
        CHECK(term.contact_count() == pairs);
        double energy = 0.0;
        for (std::size_t k = 0; k < pairs; ++k) {
            // Row a = 2k (the lower index), partner b = 2k + 1: n from b to a.
            const std::size_t a = 2 * k, b = 2 * k + 1;
            const Vec3 d = p.position[a] - p.position[b];
            const double dist = d.norm();
            const double delta = p.radius[a] + p.radius[b] - dist;
            const Vec3 n = d / dist;
            const Vec3 arm_a = -(p.radius[a] - 0.5 * delta) * n;
            const Vec3 arm_b = (p.radius[b] - 0.5 * delta) * n;
            const Vec3 v_rel = p.velocity[a] + p.angular_velocity[a].cross(arm_a) - p.velocity[b] -
                               p.angular_velocity[b].cross(arm_b);
            const double m_a = p.fixed[a] ? 1e300 : p.mass[a];
            HertzMindlinCoefficients c = HertzMindlinCoefficients::from(
                rubber, glass, p.radius[a], p.radius[b], m_a, p.mass[b]);
            if (p.fixed[a]) c.m_star = p.mass[b];
            const ContactResult s = hertz_mindlin(
                c, ContactKinematics{delta, n, v_rel, d, dist * dist}, history[k], dt);
            energy += s.energy;
            const double F = s.force_on_a.norm();
            CHECK((ft.force[a] - s.force_on_a).norm() <= 1e-12 * F);
            CHECK((ft.force[b] + s.force_on_a).norm() <= 1e-12 * F);
            CHECK((ft.torque[a] - arm_a.cross(s.force_on_a)).norm() <= 1e-12 * F * p.radius[a]);
            CHECK((ft.torque[b] - s.force_on_a.cross(arm_b)).norm() <= 1e-12 * F * p.radius[b]);
        }
        CHECK(e.potential == Approx(energy).epsilon(1e-12));
    }
}
