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
/// Cost per listed pair: one squared distance, in one flat loop over the pairs; per contact one
/// hertz_mindlin (about 100 flops) in lanes of four or eight contacts, 2 gathers and 2
/// scatters. No allocation per step once the contacts stop growing. Each range of spheres
/// (lib/parallel.hpp) takes its own rows and adds both spheres' forces at once; a partner in a
/// later range gets its force in a second loop, from that range, so that no two ranges write
/// one sphere and every sum has the same order on any split.
class SphereContactTerm final : public ForceTerm, public TermState {
  public:
    /// materials[k]: contact material of material index k. bonds: the bonds whose intact pairs
    /// never collide (may be nullptr; held, not owned). skin [m] > 0. v_impact [m/s]: the
    /// expected relative impact speed, for the time-step limits.
    SphereContactTerm(std::vector<ContactMaterial> materials, const Bonds* bonds, double skin,
                      double v_impact);

    std::string name() const override { return "sphere-sphere contacts (Hertz-Mindlin)"; }
    std::string describe() const override;
    /// Rebuilds the list when it is stale or a bond has broken since the last build (a bond
    /// term before this one marks its breaks at the end of its own evaluation: the pair is
    /// listed from the same step), then the rows of each range, then what the rows left for
    /// later ranges.
    TermEnergy compute(const Particles& p, ForceTorque& ft, const StepContext& ctx) override;
    std::vector<TimeStepLimit> time_step_limits(const Particles& p) const override;
    bool centre_of_mass_neutral() const override { return true; }
    /// The list, the tangential history of every listed pair and the breaks the list has seen.
    TermState* state() override { return this; }
    void export_state(StateArchive& out, const std::string& prefix) const override;
    void import_state(const StateArchive& in, const std::string& prefix) override;

    /// Pairs in contact (overlap > 0) at the last evaluation.
    std::size_t contact_count() const { return contacts_; }
    /// Largest overlap of the last evaluation [m].
    double max_overlap() const { return max_overlap_; }
    const NeighborList& neighbor_list() const { return list_; }
    /// Bytes the list and the tangential histories hold between steps (capacities).
    std::size_t held_bytes() const {
        return list_.held_bytes() + sizeof(Vec3) * (history_.capacity() + old_history_.capacity()) +
               sizeof(std::int32_t) * row_of_.capacity();
    }
    /// Wall time spent rebuilding the neighbour list so far [s].
    double rebuild_seconds() const { return rebuild_seconds_; }
    /// Tangential history of listed pair k (as in neighbor_list().partner()) [m].
    const std::vector<Vec3>& history() const { return history_; }

    /// A pair's force and torque on a partner in a later range, added by that range.
    struct Deferred {
        std::int32_t sphere;
        Vec3 force;   ///< [N]
        Vec3 torque;  ///< [N m]
    };

    /// What one block of rows adds up.
    struct Partial {
        TermEnergy energy;
        std::size_t contacts = 0;
        double max_overlap = 0.0;
        Partial& operator+=(const Partial& o);
    };

  private:
    static constexpr std::size_t rows_per_block = 128;
    void rebuild(const Particles& p);
    void timed_rebuild(const Particles& p);
    /// True when bonds broke since the last build.
    bool bonds_changed() const;
    /// Whether a sphere has moved more than skin/2 since the last build: from the drift's
    /// bounds (ctx.moved) where they are known, else by one pass over the spheres.
    bool list_stale(const Particles& p, const StepContext& ctx);

    std::vector<ContactMaterial> materials_;
    HertzMindlinPairTable pairs_;
    const Bonds* bonds_;
    double v_impact_;
    NeighborList list_;
    std::size_t broken_at_build_ = 0;
    std::vector<Vec3> history_, old_history_;
    std::vector<std::int32_t> row_of_;             ///< the row (sphere i) of every listed pair
    std::vector<std::vector<Deferred>> deferred_;  ///< per range: forces for later ranges
    double rebuild_seconds_ = 0.0;
    std::vector<Partial> partial_;  ///< per block of rows, added in block order
    /// Per block of parallel_block spheres: no sphere of the block is farther than this from
    /// where the last build saw it [m] (an upper bound; infinite when not known).
    std::vector<double> reach_;
    std::vector<std::uint8_t> measure_;  ///< per block: reach_ is to be measured
    double allowed_ = 0.0;               ///< sqrt(list_.allowed2()) [m]
    std::size_t contacts_ = 0;
    double max_overlap_ = 0.0;
};

}  // namespace fiberdem
