// Cohesion between unbonded spheres (LIGGGHTS `cohesion sjkr`, lib/contact/sphere_pair.hpp): the
// attraction k_c A_c is the negative gradient of the cohesion energy, A_c is the area of the
// spheres' intersection circle, and a pair left at rest settles at the overlap where the Hertz
// force equals k_c A_c(delta).

#include <catch2/catch.hpp>
#include <cmath>
#include <iostream>
#include <memory>
#include <vector>

#include "lib/contact/sphere_contact_term.hpp"
#include "lib/contact/sphere_pair.hpp"
#include "lib/simulation.hpp"

using namespace fiberdem;

namespace {

/// The pair evaluation at centre distance `dist` along x, at rest, without a step (no history).
SpherePairResult at_distance(const HertzMindlinPair& pair, double r_i, double r_j, double dist) {
    const SphereOf<double> i{Vec3::Zero(), Vec3::Zero(), r_i, 1e-6, 0.0};
    const SphereOf<double> j{Vec3::Zero(), Vec3::Zero(), r_j, 2e-6, 0.0};
    const Vec3 d(dist, 0.0, 0.0);
    Vec3 xi = Vec3::Zero();
    return sphere_pair<double>(pair, i, j, d, dist * dist, xi, 0.0);
}

}  // namespace

TEST_CASE("cohesion: the force is -dU/dd and k_c times the intersection circle's area",
          "[contact][cohesion]") {
    const double r_i = 0.5e-3, r_j = 0.7e-3, R = r_i + r_j;
    HertzMindlinPair pair =
        HertzMindlinPair::from_materials({1e7, 0.3, 0.5, 0.5, 4e5}, {2e7, 0.25, 0.5, 0.5, 1e5});
    CHECK(pair.k_c == Approx(2e5).epsilon(1e-15));
    HertzMindlinPair plain = pair;
    plain.k_c = 0.0;
    for (const double delta : {1e-7, 1e-6, 1e-5, 1e-4}) {
        const double d = R - delta;
        // The intersection circle, from the two spheres' equations: its centre at distance h
        // from i's, a^2 = r_i^2 - h^2.
        const double h = (d * d + r_i * r_i - r_j * r_j) / (2.0 * d);
        const double area = pi * (r_i * r_i - h * h);
        const SpherePairResult c = at_distance(pair, r_i, r_j, d);
        const SpherePairResult e = at_distance(plain, r_i, r_j, d);
        INFO("delta " << delta);
        CHECK(c.force_on_i.x() - e.force_on_i.x() == Approx(-pair.k_c * area).epsilon(1e-9));
        CHECK(c.force_on_i.y() == 0.0);
        // -dU/dd by central differences: U(d) falls as the spheres part.
        const double step = 1e-4 * delta;
        const double dU = at_distance(pair, r_i, r_j, d + step).energy -
                          at_distance(pair, r_i, r_j, d - step).energy;
        CHECK(c.force_on_i.x() == Approx(-dU / (2.0 * step)).epsilon(1e-6));
        // The cohesion energy is below zero and vanishes at touching.
        CHECK(c.energy < e.energy);
    }
    const SpherePairResult touching = at_distance(pair, r_i, r_j, R * (1.0 - 1e-15));
    CHECK(std::abs(touching.energy) < 1e-30);
}

TEST_CASE("cohesion: a pair at rest settles where the Hertz force equals k_c A_c",
          "[contact][cohesion]") {
    const double r = 0.5e-3, k_c = 1e5;
    const ContactMaterial m{1e7, 0.3, 0.1, 0.5, k_c};
    const double Y_star = 1.0 / (2.0 * (1.0 - 0.09) / 1e7), R_star = r / 2.0;
    // Hertz 4/3 Y* sqrt(R* delta) delta against k_c pi (r delta - delta^2/4) (equal spheres):
    // the root by bisection (the Hertz force grows as delta^1.5, the pull as delta).
    const auto excess = [&](double delta) {
        return 4.0 / 3.0 * Y_star * std::sqrt(R_star * delta) * delta -
               k_c * pi * (r * delta - 0.25 * delta * delta);
    };
    double lo = 1e-12, hi = 1e-4;
    REQUIRE(excess(lo) < 0.0);
    REQUIRE(excess(hi) > 0.0);
    for (int k = 0; k < 200; ++k) (excess(0.5 * (lo + hi)) > 0.0 ? hi : lo) = 0.5 * (lo + hi);
    const double delta_eq = 0.5 * (lo + hi);

    Particles p;
    p.add(Vec3::Zero(), r, 1000.0, 0, 0);
    p.add(Vec3(2.0 * r - 2.0 * delta_eq, 0.0, 0.0), r, 1000.0, 1, 0);
    std::vector<std::unique_ptr<ForceTerm>> terms;
    terms.push_back(
        std::make_unique<SphereContactTerm>(std::vector<ContactMaterial>{m}, nullptr, 0.1e-3, 1.0));
    Simulation sim(p, std::move(terms), 1e-6, 0.0);
    for (int s = 0; s < 20000; ++s) sim.step();
    REQUIRE_FALSE(sim.divergence());
    const double delta = 2.0 * r - (p.position[1] - p.position[0]).norm();
    std::cout << "[measured] cohesive pair at rest: overlap " << delta << " m, force balance root "
              << delta_eq << " m, relative error " << delta / delta_eq - 1.0 << "\n";
    CHECK(delta == Approx(delta_eq).epsilon(1e-6));
    CHECK(sim.energy().kinetic < 1e-12 * std::abs(sim.energy().elastic));
}
