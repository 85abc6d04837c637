// Fibers in contact with themselves and with each other (DESIGN.md §4): a coiled fiber pressed
// together does not pass through itself, and a pile of 200 fibers dropped into a box settles
// with every overlap below 1 % of the radius.

#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <iostream>
#include <memory>
#include <vector>

#include "lib/bond/bond_creation.hpp"
#include "lib/bond/bond_term.hpp"
#include "lib/contact/sphere_contact_term.hpp"
#include "lib/force/gravity.hpp"
#include "lib/force/viscous_damping.hpp"
#include "lib/simulation.hpp"
#include "lib/wall/plane_wall.hpp"
#include "tests/lib/test_support.hpp"

using namespace fiberdem;

namespace {

// Largest overlap of two spheres that are not bonded neighbours (same fiber, index apart by 1).
double largest_non_bonded_overlap(const Particles& p) {
    double worst = 0.0;
    for (std::size_t i = 0; i < p.size(); ++i)
        for (std::size_t j = i + 2; j < p.size(); ++j)
            worst =
                std::max(worst, p.radius[i] + p.radius[j] - (p.position[i] - p.position[j]).norm());
    return worst;
}

struct CoilRun {
    double worst_overlap = 0.0;  // [m], over the whole run
    double plunger_force = 0.0;  // [N], at the end
};

// A helix of 3 turns (radius 3 mm, pitch 2 mm, spheres r = 0.5 mm at 1 mm) standing on a floor,
// pressed by a plunger from its height 7 mm down to 3 mm, 75 % of the height of the turns
// stacked on each other (4 mm): without contacts the turns must pass through each other.
CoilRun press_coil(bool with_contacts) {
    const double r = 0.5e-3, spacing = 1.0e-3, R = 3.0e-3, pitch = 2.0e-3;
    const double turn = 2.0 * std::asin(0.5 * spacing / std::hypot(R, pitch / (2.0 * pi)));
    const int n = static_cast<int>(3.0 * 2.0 * pi / turn);
    // Consecutive centres of the helix are `spacing` apart: chord of angle `turn` with rise.
    const double rise = pitch * turn / (2.0 * pi);
    const double a = 2.0 * std::asin(std::sqrt(sqr(spacing) - sqr(rise)) / (2.0 * R));
    Particles p = test::chain(test::helix(n, R, a, rise, Vec3(0.0, 0.0, r)), r, 1000.0);
    const std::vector<FiberMaterial> fm{FiberMaterial{1e7, 0.3, 0.5, 0.5}};
    Bonds bonds;
    REQUIRE_FALSE(create_fiber_bonds(p, fm, {0, p.size(), false, 1.1 * spacing, true}, bonds));

    const ContactMaterial cm{1e8, 0.3, 0.3, 0.3};
    const double top = p.position.back().z() + r;
    const double u = 0.2;  // plunger speed [m/s]
    const double stroke = top - 3.0e-3;
    WallMotion down;
    down.velocity = Vec3(0.0, 0.0, -u);
    std::vector<PlaneWall> walls{PlaneWall{Vec3::Zero(), Vec3::UnitZ(), cm},
                                 PlaneWall{Vec3(0.0, 0.0, top), -Vec3::UnitZ(), cm, down}};
    std::vector<std::unique_ptr<ForceTerm>> terms;
    terms.push_back(make_bond_term(bonds, true, true));
    if (with_contacts)
        terms.push_back(std::make_unique<SphereContactTerm>(std::vector<ContactMaterial>{cm},
                                                            &bonds, 0.2 * r, u));
    terms.push_back(std::make_unique<PlaneWallTerm>(walls, std::vector<ContactMaterial>{cm}, u));
    terms.push_back(std::make_unique<ViscousDampingTerm>(200.0));
    std::vector<TimeStepLimit> limits;
    for (const auto& t : terms) {
        const auto l = t->time_step_limits(p);
        limits.insert(limits.end(), l.begin(), l.end());
    }
    const double dt = 0.5 * governing_limit(limits)->dt;
    const auto* wall_term = static_cast<const PlaneWallTerm*>(terms[terms.size() - 2].get());
    Simulation sim(p, std::move(terms), dt, 0.0);
    CoilRun run;
    while (sim.time() < stroke / u) {
        sim.step();
        if (sim.steps() % 20 == 0)
            run.worst_overlap = std::max(run.worst_overlap, largest_non_bonded_overlap(p));
    }
    REQUIRE_FALSE(sim.divergence());
    run.plunger_force = wall_term->wall_forces()[1].z();
    return run;
}

}  // namespace

TEST_CASE("fiber contacts: a coiled fiber pressed together does not pass through itself",
          "[contact][fiber]") {
    // Contact overlaps stay a few percent of r (Hertz at the plunger's force); without contacts
    // the turns interpenetrate by a third of r or more.
    constexpr double r = 0.5e-3;
    const CoilRun with = press_coil(true);
    const CoilRun without = press_coil(false);
    std::cout << "[measured] coil pressed to 75 % of its solid height: largest non-bonded "
              << "overlap " << with.worst_overlap / r << " r with contacts (plunger force "
              << with.plunger_force << " N), " << without.worst_overlap / r << " r without\n";
    CHECK(with.worst_overlap < 0.05 * r);
    CHECK(without.worst_overlap > 0.3 * r);
}

TEST_CASE(
    "fiber contacts: a pile of 200 fibers dropped into a box settles with every overlap "
    "below 1 % of the radius",
    "[contact][fiber][pile]") {
    // 200 straight fibers of 4 spheres (r = 0.5 mm, touching), in 6 crossed layers, fall up to
    // 7 mm into a 20 mm square box of planes and come to rest. E = 5e6 Pa keeps the step large
    // while the static Hertz overlap under the pile's weight stays well below 1 % of r (about
    // 0.3 %); e = 0.3, friction 0.5, damped bonds and a drag of 20 1/s settle it in 0.15 s.
    const double r = 0.5e-3, spacing = 1.0e-3, L = 20e-3;
    const FiberMaterial fm{5e6, 0.3, 0.5, 0.5};
    const ContactMaterial cm{5e6, 0.3, 0.3, 0.5};
    Particles p;
    Bonds bonds;
    test::Random rng(17);
    int fiber = 0;
    for (int layer = 0; fiber < 200; ++layer) {
        const bool along_x = layer % 2 == 0;
        for (int row = 0; row < 13 && fiber < 200; ++row)
            for (int col = 0; col < 3 && fiber < 200; ++col) {
                // Rows 1.45 mm apart, three fibers of 4 mm per row with a jitter, layers 1.2 mm.
                const double across = 1.0e-3 + 1.45e-3 * row + rng.uniform(-0.1e-3, 0.1e-3);
                const double along = 1.0e-3 + 6.2e-3 * col + rng.uniform(0.0, 0.8e-3);
                const double z = 1.0e-3 + 1.2e-3 * layer;
                const std::size_t first = p.size();
                for (int k = 0; k < 4; ++k) {
                    const double s = along + k * spacing;
                    const Vec3 x = along_x ? Vec3(s, across, z) : Vec3(across, s, z);
                    p.add(x, r, 1000.0, fiber, 0);
                    p.orientation.back() =
                        test::frame_with_x(along_x ? Vec3::UnitX() : Vec3::UnitY());
                }
                REQUIRE_FALSE(
                    create_fiber_bonds(p, {fm}, {first, 4, false, 1.1 * spacing, false}, bonds));
                ++fiber;
            }
    }
    REQUIRE(p.size() == 800);
    std::vector<PlaneWall> box{
        PlaneWall{Vec3::Zero(), Vec3::UnitZ(), cm}, PlaneWall{Vec3::Zero(), Vec3::UnitX(), cm},
        PlaneWall{Vec3::Zero(), Vec3::UnitY(), cm}, PlaneWall{Vec3(L, L, 0.0), -Vec3::UnitX(), cm},
        PlaneWall{Vec3(L, L, 0.0), -Vec3::UnitY(), cm}};
    const double v_impact = std::sqrt(2.0 * 9.81 * 0.008);
    std::vector<std::unique_ptr<ForceTerm>> terms;
    terms.push_back(make_bond_term(bonds, true, true));
    terms.push_back(std::make_unique<GravityTerm>(Vec3(0.0, 0.0, -9.81)));
    terms.push_back(std::make_unique<SphereContactTerm>(std::vector<ContactMaterial>{cm}, &bonds,
                                                        0.5 * r, v_impact));
    terms.push_back(
        std::make_unique<PlaneWallTerm>(box, std::vector<ContactMaterial>{cm}, v_impact));
    terms.push_back(std::make_unique<ViscousDampingTerm>(20.0));
    std::vector<TimeStepLimit> limits;
    for (const auto& t : terms) {
        const auto l = t->time_step_limits(p);
        limits.insert(limits.end(), l.begin(), l.end());
    }
    const double dt = 0.5 * governing_limit(limits)->dt;
    const auto* contacts = static_cast<const SphereContactTerm*>(terms[2].get());
    std::vector<double> z_0;
    for (const Vec3& x : p.position) z_0.push_back(x.z());
    Simulation sim(p, std::move(terms), dt, 0.0);
    double worst_during = 0.0;
    while (sim.time() < 0.15) {
        sim.step();
        worst_during = std::max(worst_during, contacts->max_overlap());
    }
    REQUIRE_FALSE(sim.divergence());
    REQUIRE(bonds.count_intact() == bonds.size());

    // Settled: the kinetic energy is a tiny part of the potential energy released.
    double released = 0.0;  // m g (z_0 - z) summed
    double worst_wall = 0.0, top = 0.0;
    for (std::size_t i = 0; i < p.size(); ++i) {
        released += p.mass[i] * 9.81 * (z_0[i] - p.position[i].z());
        top = std::max(top, p.position[i].z());
        worst_wall = std::max(worst_wall, r - p.position[i].z());
        worst_wall = std::max({worst_wall, r - p.position[i].x(), r - p.position[i].y(),
                               p.position[i].x() + r - L, p.position[i].y() + r - L});
    }
    const double worst = std::max(contacts->max_overlap(), worst_wall);
    std::cout << "[measured] pile of 200 fibers (800 spheres), dt " << dt << " s, " << sim.steps()
              << " steps, " << contacts->neighbor_list().builds() << " list builds, "
              << contacts->contact_count() << " contacts at rest: largest "
              << "overlap " << worst / r << " r (sphere-sphere " << contacts->max_overlap() / r
              << " r, wall " << worst_wall / r << " r; " << worst_during / r
              << " r during the fall), pile height " << (top + r) * 1e3 << " mm, kinetic "
              << sim.energy().kinetic / released << " of the energy released\n";
    CHECK(worst < 0.01 * r);
    CHECK(sim.energy().kinetic < 1e-3 * released);
    CHECK(contacts->contact_count() > 400);
}
