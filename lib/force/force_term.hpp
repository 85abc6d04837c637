#pragma once
// A force term: its coefficients and own history plus one compute function. The Simulation
// holds the list of terms that a scene needs (DESIGN.md §1); a term the scene does not need is
// never built.

#include <cmath>
#include <string>
#include <vector>

#include "lib/state/particles.hpp"
#include "lib/state/state_archive.hpp"

namespace fiberdem {

struct StepContext {
    double time;  ///< time of the state being evaluated [s]
    double dt;    ///< time step [s]
    /// Per block of parallel_block spheres: no sphere of the block moved farther than this in
    /// the drift that led to this state [m]. Empty when the state was not reached by a drift
    /// (the first evaluation, an imported state, a test's own positions).
    const std::vector<double>* moved = nullptr;
};

/// Energy bookkeeping a term reports for the state it just evaluated.
struct TermEnergy {
    double potential = 0.0;  ///< energy stored in the term (elastic, gravitational) [J]
    double dissipation =
        0.0;                ///< power its dashpots and friction dissipate [W] (see ContactResult)
    double external = 0.0;  ///< potential of an external field (gravity) [J]
    double work = 0.0;      ///< power prescribed motions (moving walls) put into the spheres [W]
    double released = 0.0;  ///< energy stored in the bonds that broke in this evaluation [J]
    double plastic = 0.0;   ///< work of plastic flow in this evaluation, >= 0 [J]

    TermEnergy& operator+=(const TermEnergy& o) {
        potential += o.potential;
        dissipation += o.dissipation;
        external += o.external;
        work += o.work;
        released += o.released;
        plastic += o.plastic;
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

/// A term's state that later steps read (contact histories, the neighbour list, bond flags):
/// what a checkpoint holds of it (DESIGN.md §9), as named arrays.
class TermState {
  public:
    virtual ~TermState() = default;
    /// The state as named arrays under `prefix`.
    virtual void export_state(StateArchive& out, const std::string& prefix) const = 0;
    /// Replaces the state with an exported one, from a term built from the same scene; the
    /// spheres are already imported. Throws StateError when an array is missing or mismatched.
    virtual void import_state(const StateArchive& in, const std::string& prefix) = 0;
};

/// A force term: a pure evaluator (the bond's, the contact's) and the loop that applies it to
/// the spheres. The loop runs its blocks through lib/parallel.hpp and writes the forces of its
/// own range only; it knows no threads.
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
    /// The term's state across steps, or nullptr when it keeps none.
    virtual TermState* state() { return nullptr; }
};

}  // namespace fiberdem
