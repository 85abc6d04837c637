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
/// scatters. No allocation per step once the contacts stop growing. Each thread
/// (lib/parallel.hpp) takes the rows of its own range of spheres and adds both spheres' forces
/// at once; a partner in a later range gets its force after a barrier, from its owner, so that
/// no two threads write one sphere and every sum has the same order on any number of threads.
class SphereContactTerm final : public TeamForceTerm {
  public:
    /// materials[k]: contact material of material index k. bonds: the bonds whose intact pairs
    /// never collide (may be nullptr; held, not owned). skin [m] > 0. v_impact [m/s]: the
    /// expected relative impact speed, for the time-step limits.
    SphereContactTerm(std::vector<ContactMaterial> materials, const Bonds* bonds, double skin,
                      double v_impact);

    std::string name() const override { return "sphere-sphere contacts (Hertz-Mindlin)"; }
    std::string describe() const override;
    /// Rebuilds the list when it is stale or a bond has broken since the last build (the bonds
    /// mark their breaks after the evaluation they break in: the pair is listed from the next).
    void prepare(const Particles& p, const StepContext& ctx) override;
    void compute_team(const Particles& p, ForceTorque& ft, const StepContext& ctx,
                      const Team& team) override;
    TermEnergy finish() override;
    Reads reads() const override { return Reads::any_sphere_then_barrier; }
    /// The forces the rows of earlier ranges left for this thread's spheres.
    void after_barrier(const Particles& p, ForceTorque& ft, const StepContext& ctx,
                       const Team& team) override;
    /// The blocks holding a partner of a row in an earlier range: that thread reads the sphere,
    /// and its force comes after the barrier.
    void hold_blocks(std::size_t team, std::vector<std::uint8_t>& held) const override;
    /// The stale check, block by block right after the drift (while the positions are in cache).
    bool watches_drift() const override { return true; }
    void before_drift(const Particles& p) override;
    void after_drift(const Particles& p, std::size_t begin, std::size_t end, double moved) override;
    std::vector<TimeStepLimit> time_step_limits(const Particles& p) const override;
    bool centre_of_mass_neutral() const override { return true; }
    /// The list, the tangential history of every listed pair and the breaks the list has seen.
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

    /// A pair's force and torque on a partner in a later thread's range, added by that thread.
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
    /// Per block of parallel_block spheres: 1 when it holds a partner of a row in an earlier
    /// range of a team of `team` threads.
    std::vector<std::uint8_t> partners_of_earlier_ranges(std::size_t n, std::size_t team) const;

    std::vector<ContactMaterial> materials_;
    HertzMindlinPairTable pairs_;
    const Bonds* bonds_;
    double v_impact_;
    NeighborList list_;
    std::size_t broken_at_build_ = 0;
    std::vector<Vec3> history_, old_history_;
    std::vector<std::int32_t> row_of_;             ///< the row (sphere i) of every listed pair
    std::vector<std::vector<Deferred>> deferred_;  ///< per thread: forces for later ranges
    double rebuild_seconds_ = 0.0;
    std::vector<Partial> partial_;  ///< per block of rows, added in block order
    /// Per block of parallel_block spheres: moved more than skin/2 in the last drift. Valid
    /// from before_drift until the next prepare, and only when the list fitted the spheres.
    std::vector<std::uint8_t> moved_far_;
    /// Per block: no sphere of the block is farther than this from where the last build saw it
    /// [m] (an upper bound; infinite when not known). Valid while the list fits the spheres.
    std::vector<double> reach_;
    double allowed_ = 0.0;  ///< sqrt(list_.allowed2()) [m]
    bool drift_watched_ = false;
    HeldBlocks held_;             ///< partners_of_earlier_ranges of the current list
    std::size_t held_build_ = 0;  ///< the list build held_ was made from
    std::size_t contacts_ = 0;
    double max_overlap_ = 0.0;
};

}  // namespace fiberdem
