#pragma once
// Sphere–sphere contacts (DESIGN.md §4): Hertz–Mindlin with tangential history and Coulomb
// friction between every pair of spheres that is not bonded — different fibers, non-neighbour
// spheres of one fiber, and the two spheres of a broken bond.

#include <memory>
#include <string>
#include <vector>

#include "lib/contact/hertz_mindlin.hpp"
#include "lib/contact/neighbor_list.hpp"
#include "lib/force/force_term.hpp"
#include "lib/state/bonds.hpp"

namespace fiberdem {

/// The contact loop over a Verlet list. The list is rebuilt when a sphere has moved more than
/// half the skin or a bond has broken since the last build. The tangential history is one Vec3
/// per listed pair, carried over to the new list at every rebuild (pairs that stay listed keep
/// it), rotated onto the current tangent plane at every step and dropped when the contact opens.
/// Cost per listed pair: one squared distance; per contact one hertz_mindlin (about 100 flops),
/// 2 gathers and 2 scatters. No allocation per step. On one thread the partner's forces go
/// straight into the spheres. On several (lib/parallel.hpp), a row's own sphere takes its forces
/// at once, the partner's wait in the pair's slot and are added in a second pass over the
/// spheres, so that no two threads write one sphere; both ways add every sum in the same order,
/// so that a run gives bitwise the same result on any number of threads.
class SphereContactTerm final : public ForceTerm {
  public:
    /// materials[k]: contact material of material index k. bonds: the bonds whose intact pairs
    /// never collide (may be nullptr; held, not owned). skin [m] > 0. v_impact [m/s]: the
    /// expected relative impact speed, for the time-step limits.
    SphereContactTerm(std::vector<ContactMaterial> materials, const Bonds* bonds, double skin,
                      double v_impact);

    std::string name() const override { return "sphere-sphere contacts (Hertz-Mindlin)"; }
    std::string describe() const override;
    TermEnergy compute(const Particles& p, ForceTorque& ft, const StepContext& ctx) override;
    std::vector<TimeStepLimit> time_step_limits(const Particles& p) const override;
    bool centre_of_mass_neutral() const override { return true; }

    /// Pairs in contact (overlap > 0) at the last evaluation.
    std::size_t contact_count() const { return contacts_; }
    /// Largest overlap of the last evaluation [m].
    double max_overlap() const { return max_overlap_; }
    const NeighborList& neighbor_list() const { return list_; }
    /// Wall time spent rebuilding the neighbour list so far [s].
    double rebuild_seconds() const { return rebuild_seconds_; }
    /// Tangential history of listed pair k (as in neighbor_list().partner()) [m].
    const std::vector<Vec3>& history() const { return history_; }

    /// What one block of rows adds up.
    struct Partial {
        TermEnergy energy;
        std::size_t contacts = 0;
        double max_overlap = 0.0;
        Partial& operator+=(const Partial& o);
    };

  private:
    void rebuild(const Particles& p);
    /// The second pass's tables for the current list.
    void transpose(std::size_t n);

    std::vector<ContactMaterial> materials_;
    HertzMindlinPairTable pairs_;
    const Bonds* bonds_;
    double v_impact_;
    NeighborList list_;
    std::size_t broken_at_build_ = 0;
    std::vector<Vec3> history_, old_history_;
    // Second pass (several threads only): for sphere j, the slots k where it is the partner are
    // partner_slot_[partner_start_[j] .. partner_start_[j+1]), in descending row order; slot k
    // holds the force and torque on the partner of listed pair k, valid when touching_[k].
    std::vector<std::int32_t> partner_start_, partner_slot_;
    std::vector<Vec3> partner_force_, partner_torque_;
    std::vector<std::uint8_t> touching_;
    bool transposed_ = false;  ///< the tables above are those of the current list
    double rebuild_seconds_ = 0.0;
    std::vector<Partial> partial_;  ///< per block of rows, added in block order
    std::size_t contacts_ = 0;
    double max_overlap_ = 0.0;
};

}  // namespace fiberdem
