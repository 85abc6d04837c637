#include "lib/integrate/velocity_verlet.hpp"

namespace fiberdem {

void VelocityVerlet::cache_inverse_masses(const Particles& p) {
    if (inv_mass_.size() == p.size()) return;
    inv_mass_.resize(p.size());
    inv_inertia_.resize(p.size());
    for (std::size_t i = 0; i < p.size(); ++i) {
        inv_mass_[i] = 1.0 / p.mass[i];
        inv_inertia_[i] = 1.0 / p.inertia[i];
    }
}

void VelocityVerlet::kick_drift(Particles& p, const ForceTorque& ft, double dt) {
    const std::size_t n = p.size();
    cache_inverse_masses(p);
    v_half_.resize(n);
    omega_half_.resize(n);
    const double h = 0.5 * dt;
    for (std::size_t i = 0; i < n; ++i) {
        if (p.fixed[i]) {
            v_half_[i] = omega_half_[i] = Vec3::Zero();
            continue;
        }
        const Vec3 a = inv_mass_[i] * ft.force[i];
        const Vec3 alpha = inv_inertia_[i] * ft.torque[i];
        v_half_[i] = p.velocity[i] + h * a;
        omega_half_[i] = p.angular_velocity[i] + h * alpha;
        p.position[i] += dt * v_half_[i];
        // Isotropic inertia: omega is constant during the drift, so the rotation is exact.
        p.orientation[i] = (quat_from_rotation_vector(dt * omega_half_[i]) * p.orientation[i]);
        p.orientation[i].normalize();
        p.velocity[i] = v_half_[i] + h * a;
        p.angular_velocity[i] = omega_half_[i] + h * alpha;
    }
}

double VelocityVerlet::kick(Particles& p, const ForceTorque& ft, double dt) {
    const double h = 0.5 * dt;
    double e_kin = 0.0;
    for (std::size_t i = 0; i < p.size(); ++i) {
        if (p.fixed[i]) {
            p.velocity[i] = p.angular_velocity[i] = Vec3::Zero();
            continue;
        }
        p.velocity[i] = v_half_[i] + (h * inv_mass_[i]) * ft.force[i];
        p.angular_velocity[i] = omega_half_[i] + (h * inv_inertia_[i]) * ft.torque[i];
        e_kin += 0.5 * (p.mass[i] * p.velocity[i].squaredNorm() +
                        p.inertia[i] * p.angular_velocity[i].squaredNorm());
    }
    return e_kin;
}

double kinetic_energy(const Particles& p) {
    double e = 0.0;
    for (std::size_t i = 0; i < p.size(); ++i) {
        if (p.fixed[i]) continue;
        e += 0.5 * (p.mass[i] * p.velocity[i].squaredNorm() +
                    p.inertia[i] * p.angular_velocity[i].squaredNorm());
    }
    return e;
}

}  // namespace fiberdem
