#pragma once
// Velocity Verlet for translation and the symplectic split for the rotation of spheres
// (DESIGN.md §5): half kick, drift (exact rotation of the quaternion by omega dt), forces, half
// kick. Forces are evaluated with the velocities predicted at the new time, v + dt a, so that
// velocity-dependent forces (dashpots) stay second-order accurate.

#include <vector>

#include "lib/state/particles.hpp"

namespace fiberdem {

class VelocityVerlet {
  public:
    /// First half: half kick and drift of every free sphere; leaves the predicted velocities in
    /// p.velocity and p.angular_velocity for the force evaluation, and ft zeroed for it.
    /// moved[b]: no sphere of block b of parallel_block spheres moved farther than this [m]
    /// (for the contact list's stale check, StepContext::moved).
    void kick_drift(Particles& p, ForceTorque& ft, double dt, std::vector<double>& moved);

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
    /// free spheres in the new state (summed in block order).
    Motion kick(Particles& p, const ForceTorque& ft, double dt);

  private:
    /// 1/m and 1/I, cached on first use: masses are constant during a run.
    void cache_inverse_masses(const Particles& p);

    std::vector<double> inv_mass_;
    std::vector<double> inv_inertia_;
    std::vector<Vec3> v_half_;
    std::vector<Vec3> omega_half_;
};

/// Kinetic energy of the free spheres [J].
double kinetic_energy(const Particles& p);

}  // namespace fiberdem
