#pragma once
// The time loop of one run: the assembled force terms, the integrator, the energy balance and
// the divergence check (DESIGN.md §1, §5). Writers read it; they never change it.

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "lib/force/force_term.hpp"
#include "lib/integrate/clamps.hpp"
#include "lib/integrate/velocity_verlet.hpp"
#include "lib/parallel.hpp"
#include "lib/state/state_archive.hpp"
#include "lib/team_size.hpp"

namespace fiberdem {

struct EnergyBalance {
    double kinetic = 0.0;     ///< translation + rotation [J]
    double elastic = 0.0;     ///< stored in bonds and contacts [J]
    double external = 0.0;    ///< gravitational potential [J]
    double dissipated = 0.0;  ///< integrated dissipation since t = 0 [J]
    double work = 0.0;  ///< work done on the spheres by moving walls and clamps since t = 0 [J]
    double broken_bonds = 0.0;  ///< energy the bonds stored when they broke, since t = 0 [J]
    double plastic_work = 0.0;  ///< work of the bonds' plastic flow since t = 0 [J]
    /// Conserved to O(dt^2): kinetic + elastic + external + dissipated + broken_bonds +
    /// plastic_work - work.
    double total() const {
        return kinetic + elastic + external + dissipated + broken_bonds + plastic_work - work;
    }
};

struct Momentum {
    Vec3 linear = Vec3::Zero();   ///< sum m v of the free spheres [kg m/s]
    Vec3 angular = Vec3::Zero();  ///< sum x × m v + I omega about the origin [kg m^2/s]
};

Momentum momentum(const Particles& p);

class Simulation {
  public:
    /// Evaluates the forces of the initial state. energy_floor [J]: energy errors below it are
    /// round-off, never divergence. clamps: groups of fixed spheres that move (none by default).
    Simulation(Particles& p, std::vector<std::unique_ptr<ForceTerm>> terms, double dt,
               double energy_floor, Clamps clamps = {});
    /// Gives the balanced split of the threads back (reset_split): it was this run's.
    ~Simulation();
    Simulation(const Simulation&) = delete;
    Simulation& operator=(const Simulation&) = delete;

    /// Advances one step of dt: half kick and drift, forces, half kick, then the energy
    /// balance and its check (DESIGN.md §5). Afterwards divergence() tells whether the new state
    /// is bad.
    void step();

    double time() const { return time_; }
    double dt() const { return dt_; }
    std::size_t steps() const { return steps_; }
    const Particles& particles() const { return p_; }
    const ForceTorque& forces() const { return ft_; }
    const std::vector<std::unique_ptr<ForceTerm>>& terms() const { return terms_; }
    const EnergyBalance& energy() const { return energy_; }
    const Clamps& clamps() const { return clamps_; }
    /// Work the clamps have done since t = 0 [J] (part of energy().work).
    double clamp_work() const { return clamp_work_; }
    /// What the spheres load clamp group g with in the current state (Clamps::reaction).
    Clamps::Reaction clamp_reaction(std::size_t g) const {
        return clamps_.reaction(g, p_, ft_, time_);
    }

    /// Set when the last step produced a non-finite state or created energy: what happened.
    const std::optional<std::string>& divergence() const { return divergence_; }

    /// The run's state as named arrays (DESIGN.md §9): everything the next step reads — the
    /// spheres' motion, the last forces (the next drift's half kick uses them), each term's
    /// histories, list and bond flags, the step count, the energy balance's accumulators and
    /// the divergence check's references. Throws std::logic_error after a divergence.
    StateArchive export_state() const;
    /// As export_state, but the sphere and force arrays are seen in place (StateArchive::
    /// put_view), not copied: valid until the next step or import (a checkpoint written at
    /// once), and without a second copy of the largest arrays in memory.
    StateArchive export_state_view() const;
    /// Replaces the state with one exported by a Simulation built from the same scene, with the
    /// same dt and terms; the next step() then gives the bits it would have given there. Throws
    /// StateError naming the array that is missing or does not fit.
    void import_state(const StateArchive& in);

    /// Every active term's stability limits for the current state.
    std::vector<TimeStepLimit> time_step_limits() const;

    /// Wall time per part of the step, measured from the next step on once enabled (two clock
    /// reads per term and step: about 0.1 us, against the tens of microseconds of a step).
    struct Profile {
        std::vector<double> term_seconds;  ///< per term, in the order of terms()
        double integration_seconds = 0.0;  ///< kicks and drift (the drift zeroes the forces)
        /// Per thread: seconds spent waiting for the others at the ends of parallel loops (the
        /// threads' imbalance; empty until a loop has run on more than one thread).
        std::vector<double> thread_wait_seconds;
        /// How many times the split between the threads has moved (thread_spheres).
        std::size_t cut_moves = 0;
    };
    void enable_profile() {
        profiling_ = true;
        profile_.term_seconds.assign(terms_.size(), 0.0);
        waits_at_enable_ = fiberdem::thread_wait_seconds();
    }
    Profile profile() const;
    /// From the next step on, the team size follows the faster of thread_count() threads and
    /// one, measured as the run goes (TeamSizeChoice; the same bits on either). The thread
    /// count is set back when the Simulation ends.
    void choose_team_size();
    /// The choice, if choose_team_size was called.
    const std::optional<TeamSizeChoice>& team_size_choice() const { return team_choice_; }

    /// The split of the spheres between the threads as it stands for the most threads a step
    /// has run on: thread t takes spheres [first[t], first[t + 1]); empty on one thread.
    std::vector<std::size_t> thread_spheres() const;

  private:
    TermEnergy evaluate_forces(const StepContext& ctx);
    StateArchive export_state(bool view) const;
    /// The energy balance of the new state.
    void book(const TermEnergy& e, const VelocityVerlet::Motion& motion);
    void check();
    /// Every balance_interval steps: moves the split between the threads by their work
    /// (balance_threads); and the team size by the step's time (choose_team_size).
    void adapt_threads(double step_seconds);

    static constexpr std::size_t balance_interval = 100;
    std::size_t steps_since_balance_ = 0;
    std::size_t most_ranges_ = 1;  // the most ranges a step has run on
    std::vector<double> waits_at_enable_;

    Particles& p_;
    std::vector<std::unique_ptr<ForceTerm>> terms_;
    std::vector<double> moved_;  // per block: the last drift's largest move (StepContext)
    double dt_;
    double energy_floor_;
    ForceTorque ft_;
    VelocityVerlet integrator_;
    double time_ = 0.0;
    std::size_t steps_ = 0;
    EnergyBalance energy_;
    double dissipation_power_ = 0.0;
    double work_power_ = 0.0;
    Clamps clamps_;
    double clamp_work_ = 0.0;
    double clamp_power_ = 0.0;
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
