#pragma once
// Velocity Verlet for translation and the symplectic split for the rotation of spheres
// (DESIGN.md §5): half kick, drift (exact rotation of the quaternion by omega dt), forces, half
// kick. Forces are evaluated with the velocities predicted at the new time, v + dt a, so that
// velocity-dependent forces (dashpots) stay second-order accurate.

#include <functional>

#include "lib/parallel.hpp"
#include "lib/state/particles.hpp"

namespace fiberdem {

class VelocityVerlet {
  public:
    /// First half: half kick and drift of every free sphere; leaves the predicted velocities in
    /// p.velocity and p.angular_velocity for the force evaluation, and ft zeroed for it. Calls
    /// after_block(begin, end, moved) on each block of spheres right after it has moved, on the
    /// thread that moved it; no sphere of the block moved farther than `moved` [m].
    void kick_drift(Particles& p, ForceTorque& ft, double dt,
                    const std::function<void(std::size_t, std::size_t, double)>& after_block);

    /// Kinetic energy (translation + rotation) [J] and linear momentum [kg m/s] of a state.
    struct Motion {
        double kinetic = 0.0;
        Vec3 momentum = Vec3::Zero();
        Motion& operator+=(const Motion& o) {
            kinetic += o.kinetic;
            momentum += o.momentum;
            return *this;
        }
    };

    /// Second half kick with the new forces. Returns the kinetic energy and the momentum of the
    /// free spheres in the new state.
    Motion kick(Particles& p, const ForceTorque& ft, double dt);
    /// kick in three parts, for a thread team that is already running (Simulation::step):
    /// prepare_kick on one thread, kick_team on every thread of the team (each kicks its own
    /// spheres, Team::for_blocks), kick_total on one thread. The same bits as kick.
    void prepare_kick(const Particles& p) { motion_.prepare(p.size()); }
    /// filter: the thread's blocks to kick now (Simulation::step kicks some before a barrier,
    /// the rest after it); every block must be kicked once.
    void kick_team(Particles& p, const ForceTorque& ft, double dt, const Team& team,
                   BlockFilter filter = {});
    Motion kick_total() const { return motion_.total(); }
    /// kick_team, then the next step's kick_drift, in one loop over each of the thread's blocks,
    /// then after_block(begin, end, moved) (Simulation::step with then_step). prepare_kick and
    /// prepare_drift on one thread first. The same bits as kick, then kick_drift.
    void prepare_drift(const Particles& p);
    void kick_then_drift_team(
        Particles& p, ForceTorque& ft, double dt, const Team& team,
        const std::function<void(std::size_t, std::size_t, double)>& after_block,
        BlockFilter filter = {});

  private:
    /// 1/m and 1/I, cached on first use: masses are constant during a run.
    void cache_inverse_masses(const Particles& p);

    std::vector<double> inv_mass_;
    std::vector<double> inv_inertia_;
    std::vector<Vec3> v_half_;
    std::vector<Vec3> omega_half_;
    BlockSums<Motion> motion_;
};

/// Kinetic energy of the free spheres [J].
double kinetic_energy(const Particles& p);

}  // namespace fiberdem
