// The contact loop against the slow truth (lib/contact/reference_contacts.hpp, every pair in one
// O(N^2) loop, as OpenMM tests its platforms against its reference platform): on a collapsing
// cloud of mixed radii, two materials, fixed spheres and bonded pairs, stepped for long enough
// that the Verlet list is rebuilt and contacts open and close, the fast loop's forces, torques,
// energy, dissipation and contact count equal the reference's at every step, on 1 and 2
// threads, to round-off.

#include "lib/contact/reference_contacts.hpp"

#include <algorithm>
#include <catch2/catch.hpp>
#include <iostream>
#include <memory>
#include <vector>

#include "lib/contact/sphere_contact_term.hpp"
#include "lib/parallel.hpp"
#include "lib/simulation.hpp"
#include "tests/lib/test_support.hpp"

using namespace fiberdem;

namespace {

/// 1,000 spheres of radii 0.4-0.6 mm at random in a 16 mm box, falling towards its centre at
/// 0.5 m/s, spinning; every 13th fixed; two materials. Pairs (k, k + 1) with k % 7 == 0 are
/// bonded: they never collide.
struct Cloud {
    Particles p;
    Bonds bonds;
    Cloud() {
        test::Random rng(41);
        for (int k = 0; k < 1000; ++k) {
            const Vec3 x = rng.vector(8e-3);
            p.add(x, rng.uniform(0.4e-3, 0.6e-3), k % 2 == 0 ? 2500.0 : 1200.0, k, k % 2);
            p.velocity[k] = -0.5 / std::max(x.norm(), 1e-3) * x + rng.vector(0.1);
            p.angular_velocity[k] = rng.vector(500.0);
            p.fixed[k] = k % 13 == 0;
            if (p.fixed[k]) p.velocity[k] = p.angular_velocity[k] = Vec3::Zero();
        }
        for (int k = 0; k + 1 < 1000; k += 7) {
            bonds.i.push_back(k);
            bonds.j.push_back(k + 1);
            bonds.intact.push_back(1);
        }
    }
};

const std::vector<ContactMaterial> materials{{1e7, 0.3, 0.5, 0.5}, {3e7, 0.25, 0.8, 0.3}};
// The same with cohesion (sjkr), of two strengths: three pair values.
const std::vector<ContactMaterial> cohesive{{1e7, 0.3, 0.5, 0.5, 1e5}, {3e7, 0.25, 0.8, 0.3, 3e5}};

/// The fast term as the simulation's, with the reference evaluated on every state it sees.
class Compared final : public ForceTerm {
  public:
    Compared(const std::vector<ContactMaterial>& m, const Bonds* bonds)
        : fast_(m, bonds, 0.2e-3, 1.0), reference_(m, bonds) {}
    std::string name() const override { return fast_.name(); }
    std::string describe() const override { return fast_.describe(); }
    std::vector<TimeStepLimit> time_step_limits(const Particles&) const override { return {}; }
    TermEnergy compute(const Particles& p, ForceTorque& ft, const StepContext& ctx) override {
        ForceTorque fast, slow;
        fast.reset(p.size());
        slow.reset(p.size());
        const TermEnergy e = fast_.compute(p, fast, ctx);
        const TermEnergy r = reference_.compute(p, slow, ctx);
        double f_max = 0.0, t_max = 0.0;
        for (std::size_t i = 0; i < p.size(); ++i) {
            f_max = std::max(f_max, slow.force[i].norm());
            t_max = std::max(t_max, slow.torque[i].norm());
        }
        for (std::size_t i = 0; i < p.size(); ++i) {
            worst_force = std::max(worst_force, (fast.force[i] - slow.force[i]).norm() / f_max);
            worst_torque = std::max(worst_torque, (fast.torque[i] - slow.torque[i]).norm() / t_max);
            ft.force[i] += fast.force[i];
            ft.torque[i] += fast.torque[i];
        }
        worst_energy =
            std::max(worst_energy, std::abs(e.potential - r.potential) / std::abs(r.potential));
        worst_dissipation = std::max(
            worst_dissipation, std::abs(e.dissipation - r.dissipation) / std::abs(r.dissipation));
        counts_differ += fast_.contact_count() != reference_.contact_count();
        most_contacts = std::max(most_contacts, reference_.contact_count());
        return e;
    }
    const SphereContactTerm& fast() const { return fast_; }

    double worst_force = 0.0, worst_torque = 0.0, worst_energy = 0.0, worst_dissipation = 0.0;
    std::size_t counts_differ = 0, most_contacts = 0;

  private:
    SphereContactTerm fast_;
    ReferenceSphereContacts reference_;
};

}  // namespace

namespace {

void compare_with_reference(const std::vector<ContactMaterial>& m, const char* what) {
    const int before = thread_count();
    for (const int threads : {1, 2}) {
        set_thread_count(threads);
        Cloud cloud;
        std::vector<std::unique_ptr<ForceTerm>> terms;
        terms.push_back(std::make_unique<Compared>(m, &cloud.bonds));
        const auto* c = static_cast<const Compared*>(terms[0].get());
        Simulation sim(cloud.p, std::move(terms), 2e-7, 0.0);
        for (int s = 0; s < 600; ++s) sim.step();
        REQUIRE_FALSE(sim.divergence());
        std::cout << "[measured] " << what << ", " << threads
                  << " thread(s), 1,000 spheres, 600 steps, up to " << c->most_contacts
                  << " contacts, " << c->fast().neighbor_list().builds()
                  << " list builds: largest difference to the reference " << c->worst_force
                  << " (force), " << c->worst_torque << " (torque), " << c->worst_energy
                  << " (energy), " << c->worst_dissipation << " (dissipation), relative\n";
        CHECK(c->most_contacts >= 100);
        CHECK(c->fast().neighbor_list().builds() >= 3);
        CHECK(c->counts_differ == 0);
        // Only the order of the additions differs: round-off of the sums.
        CHECK(c->worst_force < 1e-12);
        CHECK(c->worst_torque < 1e-12);
        CHECK(c->worst_energy < 1e-12);
        CHECK(c->worst_dissipation < 1e-10);
    }
    set_thread_count(before);
}

}  // namespace

TEST_CASE("reference contacts: the contact loop equals every pair in one plain loop",
          "[contact][reference]") {
    compare_with_reference(materials, "no cohesion");
}

TEST_CASE("reference contacts: with cohesion the contact loop equals the plain loop",
          "[contact][reference][cohesion]") {
    compare_with_reference(cohesive, "cohesion");
}
