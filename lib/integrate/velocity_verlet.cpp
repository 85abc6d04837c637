#include "lib/integrate/velocity_verlet.hpp"

#include <algorithm>
#include <cmath>

#include "lib/cpu_dispatch.hpp"
#include "lib/parallel.hpp"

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

namespace {

/// What a run of the sphere update gives: the kinetic energy and momentum after the kick, and
/// the largest squared step of the drift [m^2] (for the contact list's stale check; a maximum
/// needs no order).
struct UpdateRange {
    VelocityVerlet::Motion motion;
    double step2 = 0.0;
};

/// Spheres [begin, end): with Kick, this step's second half kick (the new forces), its kinetic
/// energy and momentum; with Drift, the next step's half kick and drift with the exact
/// rotation, the forces zeroed for the next evaluation. One function for the two keeps their
/// arithmetic in one place. FT: ForceTorque, or const ForceTorque for the kick (which leaves
/// the forces for the output).
template <bool Kick, bool Drift, class FT>
FIBERDEM_HOT_LOOP UpdateRange update_range(Particles& p, FT& ft, double dt, const double* inv_mass,
                                           const double* inv_inertia, Vec3* v_half,
                                           Vec3* omega_half, std::size_t begin, std::size_t end) {
    const double h = 0.5 * dt;
    // Raw, non-aliasing pointers: through the vectors the compiler must reload every array's
    // address after each store (a store could change a vector's own pointer).
    Vec3* __restrict x = p.position.data();
    Vec3* __restrict v = p.velocity.data();
    Vec3* __restrict omega = p.angular_velocity.data();
    Quat* __restrict q_of = p.orientation.data();
    auto* __restrict force = ft.force.data();
    auto* __restrict torque = ft.torque.data();
    const double* __restrict mass = p.mass.data();
    const double* __restrict inertia = p.inertia.data();
    const std::uint8_t* __restrict fixed = p.fixed.data();
    double kinetic = 0.0;
    Vec3 momentum = Vec3::Zero();
    double vh2 = 0.0;
    for (std::size_t i = begin; i < end; ++i) {
        if (fixed[i]) {
            v[i] = omega[i] = Vec3::Zero();
            if constexpr (Drift) {
                force[i] = torque[i] = Vec3::Zero();
                v_half[i] = omega_half[i] = Vec3::Zero();
            }
            continue;
        }
        Vec3 v_i = v[i], omega_i = omega[i];
        if constexpr (Kick) {
            v_i = v_half[i] + (h * inv_mass[i]) * force[i];
            omega_i = omega_half[i] + (h * inv_inertia[i]) * torque[i];
            kinetic += 0.5 * (mass[i] * v_i.squaredNorm() + inertia[i] * omega_i.squaredNorm());
            momentum += mass[i] * v_i;
        }
        if constexpr (Drift) {
            const Vec3 a = inv_mass[i] * force[i];
            const Vec3 alpha = inv_inertia[i] * torque[i];
            force[i] = torque[i] = Vec3::Zero();  // used: ready for the next evaluation
            const Vec3 vh = v_i + h * a;
            const Vec3 wh = omega_i + h * alpha;
            v_half[i] = vh;
            omega_half[i] = wh;
            x[i] += dt * vh;
            vh2 = std::max(vh2, vh.squaredNorm());
            // Isotropic inertia: omega is constant during the drift, so the rotation is exact.
            // |q|^2 = 1 + O(1e-16): one Newton step for 1/|q| renormalises to round-off
            // without a square root or a division. It is applied to the old orientation,
            // before the rotation (which keeps the norm to round-off), so that it runs beside
            // the rotation's series rather than after the product: 12 % of the sphere update
            // (docs/performance.md).
            Quat q_old = q_of[i];
            q_old.coeffs() *= 1.5 - 0.5 * q_old.squaredNorm();
            q_of[i] = quat_from_rotation_vector(dt * wh) * q_old;
            v_i = vh + h * a;  // the velocities predicted at the new time, for the dashpots
            omega_i = wh + h * alpha;
        }
        v[i] = v_i;
        omega[i] = omega_i;
    }
    UpdateRange out;
    out.motion.kinetic = kinetic;
    out.motion.momentum = momentum;
    out.step2 = dt * dt * vh2;
    return out;
}

}  // namespace

void VelocityVerlet::kick_drift(Particles& p, ForceTorque& ft, double dt,
                                std::vector<double>& moved) {
    cache_inverse_masses(p);
    v_half_.resize(p.size());
    omega_half_.resize(p.size());
    moved.resize(block_count(p.size()));
    parallel_blocks(p.size(), [&](std::size_t begin, std::size_t end) {
        const UpdateRange r =
            update_range<false, true>(p, ft, dt, inv_mass_.data(), inv_inertia_.data(),
                                      v_half_.data(), omega_half_.data(), begin, end);
        moved[begin / parallel_block] = std::sqrt(r.step2);
    });
}

VelocityVerlet::Motion VelocityVerlet::kick(Particles& p, const ForceTorque& ft, double dt) {
    return parallel_reduce<Motion>(p.size(), [&](std::size_t begin, std::size_t end) {
        return update_range<true, false>(p, ft, dt, inv_mass_.data(), inv_inertia_.data(),
                                         v_half_.data(), omega_half_.data(), begin, end)
            .motion;
    });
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
