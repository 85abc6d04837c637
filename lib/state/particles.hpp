#pragma once
// Structure-of-arrays state of the spheres (DESIGN.md §1). One array per quantity, all of length
// size(); index i is sphere i everywhere in the engine.

#include <cstdint>
#include <vector>

#include "lib/math.hpp"

namespace fiberdem {

struct Particles {
    std::vector<Vec3> position;          ///< x [m]
    std::vector<Vec3> velocity;          ///< v [m/s]
    std::vector<Vec3> angular_velocity;  ///< omega [rad/s], world frame
    std::vector<Quat> orientation;       ///< world_from_body, unit
    std::vector<double> radius;          ///< r [m]
    std::vector<double> mass;            ///< m [kg]
    std::vector<double> inertia;         ///< I = 2/5 m r^2 [kg m^2] (solid sphere, isotropic)
    std::vector<std::int32_t> fiber_id;  ///< which fiber the sphere belongs to
    std::vector<std::int32_t> material;  ///< index into the material table
    std::vector<std::uint8_t> fixed;     ///< 1: position and orientation are held

    std::size_t size() const { return position.size(); }

    /// Gives back the arrays' growth reserve once the spheres are all added: after push_back,
    /// up to half of each array is spare capacity (a fifth of a 50,000-sphere pile's memory).
    void shrink_to_fit() {
        position.shrink_to_fit();
        velocity.shrink_to_fit();
        angular_velocity.shrink_to_fit();
        orientation.shrink_to_fit();
        radius.shrink_to_fit();
        mass.shrink_to_fit();
        inertia.shrink_to_fit();
        fiber_id.shrink_to_fit();
        material.shrink_to_fit();
        fixed.shrink_to_fit();
    }

    /// Appends one sphere at rest with identity orientation. Mass from density [kg/m^3].
    std::size_t add(const Vec3& x, double r, double density, std::int32_t fiber, std::int32_t mat) {
        const double m = density * 4.0 / 3.0 * pi * r * r * r;
        position.push_back(x);
        velocity.push_back(Vec3::Zero());
        angular_velocity.push_back(Vec3::Zero());
        orientation.push_back(Quat::Identity());
        radius.push_back(r);
        mass.push_back(m);
        inertia.push_back(0.4 * m * r * r);
        fiber_id.push_back(fiber);
        material.push_back(mat);
        fixed.push_back(0);
        return position.size() - 1;
    }
};

/// Force and torque accumulators, one entry per sphere, zeroed at the start of every evaluation.
struct ForceTorque {
    std::vector<Vec3> force;   ///< [N]
    std::vector<Vec3> torque;  ///< [N m], world frame

    void reset(std::size_t n) {
        force.assign(n, Vec3::Zero());
        torque.assign(n, Vec3::Zero());
    }
};

}  // namespace fiberdem
