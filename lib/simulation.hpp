#pragma once
// The time loop of one run: the assembled force terms, the integrator, the energy balance and
// the divergence check (DESIGN.md §1, §5). Writers read it; they never change it.

#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "lib/force/force_term.hpp"
#include "lib/integrate/velocity_verlet.hpp"
#include "lib/state/state_archive.hpp"
#include "lib/team_size.hpp"

namespace fiberdem {

struct EnergyBalance {
    double kinetic = 0.0;       ///< translation + rotation [J]
    double elastic = 0.0;       ///< stored in bonds and contacts [J]
    double external = 0.0;      ///< gravitational potential [J]
    double dissipated = 0.0;    ///< integrated dissipation since t = 0 [J]
    double work = 0.0;          ///< work done on the spheres by moving walls since t = 0 [J]
    double broken_bonds = 0.0;  ///< energy the bonds stored when they broke, since t = 0 [J]
    /// Conserved to O(dt^2): kinetic + elastic + external + dissipated + broken_bonds - work.
    double total() const { return kinetic + elastic + external + dissipated + broken_bonds - work; }
};

struct Momentum {
    Vec3 linear = Vec3::Zero();   ///< sum m v of the free spheres [kg m/s]
    Vec3 angular = Vec3::Zero();  ///< sum x × m v + I omega about the origin [kg m^2/s]
};

Momentum momentum(const Particles& p);

class Simulation {
  public:
    /// Evaluates the forces of the initial state. energy_floor [J]: energy errors below it are
    /// round-off, never divergence.
    Simulation(Particles& p, std::vector<std::unique_ptr<ForceTerm>> terms, double dt,
               double energy_floor);
    /// Gives the team's cut back (set_team_cut): it was this run's.
    ~Simulation();
    Simulation(const Simulation&) = delete;
    Simulation& operator=(const Simulation&) = delete;

    /// Advances one step of dt. Afterwards divergence() tells whether the new state is bad.
    /// then_step: the caller's next call is step() again, with nothing reading or changing the
    /// spheres in between (no output): the next step's half kick and drift then run at the end
    /// of this one, on each block of spheres right after its kick, while the block is in
    /// cache (the same bits). Without a thread team (mesh walls) it changes nothing.
    void step(bool then_step = false);

    double time() const { return time_; }
    double dt() const { return dt_; }
    std::size_t steps() const { return steps_; }
    const Particles& particles() const { return p_; }
    const ForceTorque& forces() const { return ft_; }
    const std::vector<std::unique_ptr<ForceTerm>>& terms() const { return terms_; }
    const EnergyBalance& energy() const { return energy_; }

    /// Set when the last step produced a non-finite state or created energy: what happened.
    const std::optional<std::string>& divergence() const { return divergence_; }

    /// The run's state as named arrays (DESIGN.md §9): everything the next step reads — the
    /// spheres' motion, the last forces (the next drift's half kick uses them), each term's
    /// histories, list and bond flags, the step count, the energy balance's accumulators and
    /// the divergence check's references. Only where the state is complete: after a step called
    /// without then_step (or before the first). Throws std::logic_error otherwise.
    StateArchive export_state() const;
    /// Replaces the state with one exported by a Simulation built from the same scene, with the
    /// same dt and terms; the next step() then gives the bits it would have given there. Throws
    /// StateError naming the array that is missing or does not fit.
    void import_state(const StateArchive& in);
    /// Whether export_state may be called now.
    bool state_complete() const { return !drifted_ && !divergence_; }

    /// Every active term's stability limits for the current state.
    std::vector<TimeStepLimit> time_step_limits() const;

    /// Wall time per part of the step, measured from the next step on once enabled (two clock
    /// reads per term and step: about 0.1 us, against the tens of microseconds of a step).
    struct Profile {
        std::vector<double> term_seconds;  ///< per term, in the order of terms()
        double integration_seconds = 0.0;  ///< kicks and drift (the drift zeroes the forces)
        /// Per thread of the force team: seconds spent waiting for the others at its barriers
        /// (the team's imbalance; empty until a team of more than one thread has run).
        std::vector<double> thread_wait_seconds;
        /// How many times balance has moved the team's cut (thread_spheres).
        std::size_t cut_moves = 0;
    };
    void enable_profile() {
        profiling_ = true;
        profile_.term_seconds.assign(terms_.size(), 0.0);
    }
    const Profile& profile() const { return profile_; }
    /// From the next step on, the team size follows the faster of thread_count() threads and
    /// one, measured as the run goes (TeamSizeChoice; the same bits on either). The thread
    /// count is set back when the Simulation ends.
    void choose_team_size();
    /// The choice, if choose_team_size was called.
    const std::optional<TeamSizeChoice>& team_size_choice() const { return team_choice_; }

    /// The team's division of the spheres as it runs now: thread t takes spheres
    /// [first[t], first[t + 1]); empty until a team of more than one thread has run a step.
    std::vector<std::size_t> thread_spheres() const;

  private:
    TermEnergy evaluate_forces(double dt);
    /// The forces and the second kick in one thread team (when every term is a TeamForceTerm).
    /// drift_next: then also the next step's kick_drift, block by block after the kick.
    TermEnergy evaluate_forces_and_kick(VelocityVerlet::Motion& motion, bool drift_next);
    /// The drift watchers' before_drift; returns what the drift calls on each block after it
    /// (their after_drift).
    std::function<void(std::size_t, std::size_t, double)> start_drift_watch();
    void check();
    /// Every balance_interval steps of a team: moves the team's cut (set_team_cut) by the
    /// threads' work since the last time.
    void balance(std::size_t n, std::size_t team);

    /// Per thread of the team: seconds of work in its teams since the last balance, and seconds
    /// waited at barriers in all (its own cache line: every thread adds to its own each step).
    struct alignas(64) ThreadWork {
        double busy = 0.0;
        double waited = 0.0;
    };
    static constexpr std::size_t balance_interval = 100;
    std::vector<ThreadWork> work_;
    std::vector<std::size_t> cut_;  // the team's cut: first block of each thread, and blocks
    std::size_t steps_since_balance_ = 0;

    Particles& p_;
    std::vector<std::unique_ptr<ForceTerm>> terms_;
    std::vector<TeamForceTerm*> team_terms_;  // all of terms_, or empty
    std::vector<std::uint8_t> held_;          // per block: kicked after the barrier
    std::vector<ForceTerm*> drift_watchers_;  // the terms of terms_ that watch the drift
    bool drifted_ = false;  // the next step's kick_drift has run (step with then_step)
    double dt_;
    double energy_floor_;
    ForceTorque ft_;
    VelocityVerlet integrator_;
    double time_ = 0.0;
    std::size_t steps_ = 0;
    EnergyBalance energy_;
    double dissipation_power_ = 0.0;
    double work_power_ = 0.0;
    double max_wall_work_ = 0.0;  // largest |work| of the moving walls so far
    double initial_total_ = 0.0;
    double initial_internal_ = 0.0;   // kinetic + elastic at t = 0
    double max_external_work_ = 0.0;  // largest drop of the external potential so far
    double initial_external_ = 0.0;
    std::optional<std::string> divergence_;
    // The centre-of-mass-frame check (scenes whose every term is centre_of_mass_neutral).
    double internal_energy_cm() const;
    bool centre_of_mass_check_ = false;
    double total_mass_ = 0.0;           // [kg]
    Vec3 momentum_ = Vec3::Zero();      // of the current state [kg m/s]
    double initial_internal_cm_ = 0.0;  // [J]
    bool profiling_ = false;
    Profile profile_;
    std::optional<TeamSizeChoice> team_choice_;
    int most_threads_ = 1;  // thread_count() when the choice began
};

/// The smallest of all limits (the governing one), or nothing when no term limits dt.
std::optional<TimeStepLimit> governing_limit(const std::vector<TimeStepLimit>& limits);

}  // namespace fiberdem
