#pragma once
// A force term: its coefficients and own history plus one compute function. The Simulation
// holds the list of terms that a scene needs (DESIGN.md §1); a term the scene does not need is
// never built.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "lib/parallel.hpp"
#include "lib/state/particles.hpp"
#include "lib/state/state_archive.hpp"

namespace fiberdem {

struct StepContext {
    double time;  ///< time of the state being evaluated [s]
    double dt;    ///< time step [s]
};

/// Energy bookkeeping a term reports for the state it just evaluated.
struct TermEnergy {
    double potential = 0.0;  ///< energy stored in the term (elastic, gravitational) [J]
    double dissipation =
        0.0;                ///< power its dashpots and friction dissipate [W] (see ContactResult)
    double external = 0.0;  ///< potential of an external field (gravity) [J]
    double work = 0.0;      ///< power prescribed motions (moving walls) put into the spheres [W]
    double released = 0.0;  ///< energy stored in the bonds that broke in this evaluation [J]

    TermEnergy& operator+=(const TermEnergy& o) {
        potential += o.potential;
        dissipation += o.dissipation;
        external += o.external;
        work += o.work;
        released += o.released;
        return *this;
    }
};

/// A stability limit of one mode of one term (DESIGN.md §5).
struct TimeStepLimit {
    std::string term;    ///< which term
    std::string mode;    ///< which mode governs, e.g. "shear-rotation"
    double dt = 0.0;     ///< critical step [s]: 2/omega (sqrt(1 + 4 zeta^2) - 2 zeta)
    double omega = 0.0;  ///< highest angular frequency bound [rad/s]
    double zeta = 0.0;   ///< damping ratio of that mode [-]
};

/// Critical step of a damped oscillator x'' = -omega^2 x - 2 zeta omega x' under the integrator
/// of lib/integrate (velocity Verlet whose dashpots see the predicted velocity v + dt a):
/// 2/omega (sqrt(1 + 4 zeta^2) - 2 zeta), where its amplification matrix has the eigenvalue -1
/// (-> 1/(2 zeta omega) for strong damping, 1/c for a pure drag c). The textbook
/// 2/omega (sqrt(1 + zeta^2) - zeta) holds for a half-step velocity and is up to 2x too large
/// here (measured by bisection in `fiberdem verify`, app/verify/critical_step_study.cpp).
inline double damped_critical_step(double omega, double zeta) {
    return 2.0 / omega * (std::sqrt(1.0 + 4.0 * zeta * zeta) - 2.0 * zeta);
}

class ForceTerm {
  public:
    virtual ~ForceTerm() = default;
    /// Short name for the pipeline listing, e.g. "cohesion fiber bonds".
    virtual std::string name() const = 0;
    /// One line with what the term holds, for --dry-run.
    virtual std::string describe() const = 0;
    /// Adds this term's forces and torques for the current state into ft.
    virtual TermEnergy compute(const Particles& p, ForceTorque& ft, const StepContext& ctx) = 0;
    /// Stability limits of the term's fastest modes for the current state.
    virtual std::vector<TimeStepLimit> time_step_limits(const Particles& p) const = 0;
    /// True when the term does no work on the motion relative to the centre of mass, and its
    /// dissipation depends on relative velocities only: forces between the spheres (bonds,
    /// contacts) or a uniform field (gravity). A scene of only such terms conserves its
    /// internal energy, which the divergence check then watches (Simulation).
    virtual bool centre_of_mass_neutral() const { return false; }
    /// The term as a TeamForceTerm, or nullptr: Simulation::step runs the terms on one thread
    /// team per step when every term is one.
    virtual class TeamForceTerm* team_term() { return nullptr; }

    /// A term that watches the drift (the contact list's stale check) sees every block of
    /// spheres right after the integrator moved it, on the thread that moved it, while the
    /// block is still in that core's cache: Simulation::step calls before_drift (one thread),
    /// then after_drift(p, begin, end, moved) for each block of parallel_block spheres (any
    /// thread), where no sphere of the block moved farther than `moved` [m] in that drift. The
    /// spheres move only by the drift: nothing moves them between two steps.
    virtual bool watches_drift() const { return false; }

    /// The term's own state that later steps read (contact histories, the neighbour list, bond
    /// flags) as named arrays under `prefix` (DESIGN.md §9, a checkpoint); none by default.
    virtual void export_state(StateArchive& /*out*/, const std::string& /*prefix*/) const {}
    /// Replaces that state with an exported one, from a term built from the same scene; the
    /// spheres are already imported. Throws StateError when an array is missing or mismatched.
    virtual void import_state(const StateArchive& /*in*/, const std::string& /*prefix*/) {}
    virtual void before_drift(const Particles&) {}
    virtual void after_drift(const Particles&, std::size_t /*begin*/, std::size_t /*end*/,
                             double /*moved*/) {}
};

/// The blocks a term holds (TeamForceTerm::hold_blocks), as made for one team size and cut.
struct HeldBlocks {
    std::vector<std::uint8_t> flags;  ///< per block of parallel_block spheres: 1 = held
    std::size_t team = 0;             ///< the team size they were made for
    std::uint64_t cut_version = 0;    ///< and the team's cut (team_cut().version)

    /// Whether they hold for a team of `team_size` threads and the current cut.
    bool current(std::size_t team_size) const {
        return team == team_size && cut_version == team_cut().version;
    }
    /// held[b] |= flags[b]; every block when they are not current (the safe answer).
    void mark(std::size_t team_size, std::vector<std::uint8_t>& held) const {
        if (!current(team_size) || held.size() != flags.size()) {
            std::fill(held.begin(), held.end(), 1);
            return;
        }
        for (std::size_t b = 0; b < held.size(); ++b) held[b] |= flags[b];
    }
};

/// A term whose evaluation comes in three parts: prepare() on one thread, compute_team() on
/// every thread of a team at once, finish() on one thread, which returns the energy. compute()
/// runs the three with a team of its own; Simulation::step runs the compute_team of all the
/// terms and the integrator's kick in one team, which saves starting the threads for each.
/// The same additions happen in the same order either way: the bits do not change.
///
/// The rule of the team: compute_team writes the forces of its own thread's spheres only
/// (Team::range); it may read any sphere's state. A term that reads any_sphere_then_barrier
/// adds the rest of its forces in after_barrier, which runs after a barrier of the team (each
/// thread again its own spheres only). The terms therefore follow one another with no barrier
/// between them. A thread may kick (move) a block of its spheres as soon as its own terms are
/// done, unless the block is one that hold_blocks marks: those wait for the barrier.
class TeamForceTerm : public ForceTerm {
  public:
    TermEnergy compute(const Particles& p, ForceTorque& ft, const StepContext& ctx) final {
        prepare(p, ctx);
        run_team(p.size(), [&](const Team& team) {
            compute_team(p, ft, ctx, team);
            if (reads() != Reads::any_sphere_then_barrier || team.size == 1) return;
            team.barrier();
            after_barrier(p, ft, ctx, team);
        });
        return finish();
    }
    TeamForceTerm* team_term() final { return this; }

    /// One thread, before the team: sizes and state the team needs.
    virtual void prepare(const Particles& p, const StepContext& ctx) = 0;
    /// Every thread of the team.
    virtual void compute_team(const Particles& p, ForceTorque& ft, const StepContext& ctx,
                              const Team& team) = 0;
    /// One thread, after the team: sums the threads' partial results.
    virtual TermEnergy finish() = 0;

    /// Which spheres compute_team reads.
    enum class Reads {
        own_spheres,              ///< only the thread's own (gravity, drag, plane walls)
        any_sphere,               ///< any sphere (bonds)
        any_sphere_then_barrier,  ///< any sphere, then after_barrier (contacts)
    };
    virtual Reads reads() const { return Reads::any_sphere; }
    /// Every thread of the team, after a barrier that follows compute_team (any_sphere_then_barrier
    /// only; not for a team of one).
    virtual void after_barrier(const Particles&, ForceTorque&, const StepContext&, const Team&) {}
    /// After prepare, for a team of `team` threads: sets held[b] = 1 for every block b of
    /// parallel_block spheres that holds a sphere another thread reads in this evaluation, or
    /// one that gets forces in after_barrier. Such a block is kicked only after the barrier.
    /// By default none for a term of own_spheres, every block otherwise.
    virtual void hold_blocks(std::size_t /*team*/, std::vector<std::uint8_t>& held) const {
        if (reads() != Reads::own_spheres) std::fill(held.begin(), held.end(), 1);
    }
};

}  // namespace fiberdem
