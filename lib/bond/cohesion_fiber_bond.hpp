#pragma once
// The cohesion fiber bond (DESIGN.md §3): normal and shear spring-dashpots of the seed model plus
// bending and twisting resistance, all derived from one elastic energy.
//
//   U = 1/2 k_n (s - s_0)^2 + 1/2 k_t |s_t|^2 + 2 k_b (|v|^2 - (v.t)^2) + 2 k_tw (v.t)^2
//
// s = |x_j - x_i|, n = (x_j - x_i)/s, s_t = P(n)(A_j - A_i) with the body-fixed attachment
// vectors A_i = l_i R_i a_i, A_j = l_j R_j a_j; v is the vector part of the deviation rotation
// Delta = q_j q_rel0^* q_i^* (|v| = sin(phi/2), so 2 k |v|^2 = 1/2 k phi^2 for small phi) and t the
// bond axis carried by sphere i. v.t is the same whether t is carried by i or by j, so U is
// symmetric in i and j. Forces and torques are the exact negative gradients of U, which makes
// them conserve linear and angular momentum and objective (docs/bond_model.md).
//
// Damping acts on the velocities of the centre-line contact point (shear), the normal velocity,
// and the relative angular velocity (bending, twist): it vanishes for any rigid motion, always
// dissipates, and conserves both momenta exactly.

#include "lib/bond/bond_coefficients.hpp"
#include "lib/math.hpp"

namespace fiberdem {

/// Rest state of a bond, fixed at creation (body frames of the two spheres).
struct BondRest {
    Vec3 a_i;     ///< unit attachment direction in i's body frame (towards j at rest)
    Vec3 a_j;     ///< unit attachment direction in j's body frame (towards i at rest)
    Vec3 t_i;     ///< unit bond axis in i's body frame, for twist
    Quat q_rel0;  ///< body_i_from_body_j at rest: q_i^* q_j
    double l_i;   ///< lever of i: s_0 r_i / (r_i + r_j) [m]
    double l_j;   ///< lever of j: s_0 r_j / (r_i + r_j) [m]
};

/// The state of the two spheres that a bond reads.
struct BondEnds {
    Vec3 x_i, x_j;          ///< centres [m]
    Vec3 v_i, v_j;          ///< velocities [m/s]
    Vec3 omega_i, omega_j;  ///< angular velocities, world frame [rad/s]
    Quat q_i, q_j;          ///< world_from_body
};

/// What the bond does. Force on i is -force_on_j.
struct BondResult {
    Vec3 force_on_j = Vec3::Zero();   ///< [N]
    Vec3 torque_on_i = Vec3::Zero();  ///< [N m]
    Vec3 torque_on_j = Vec3::Zero();  ///< [N m]
    double energy = 0.0;              ///< elastic energy U [J]
    double dissipation = 0.0;         ///< power dissipated by the dashpots, >= 0 [W]
    double normal_force = 0.0;        ///< F_n, positive = repulsive (compression) [N]
    double shear_force = 0.0;         ///< |force on j perpendicular to n| [N]
    double bending_moment = 0.0;      ///< |elastic moment on j perpendicular to the axis| [N m]
    double twist_moment = 0.0;        ///< elastic moment on j about the axis [N m]
    double strain = 0.0;              ///< (s - s_0) / s_0 [-]
    bool broken = false;              ///< s > s_max: no force, the bond is gone for good
};

/// Which parts of the model run; chosen once at assembly, never tested per bond at run time.
enum class BondVariant {
    plain,                ///< the seed's normal + shear spring-dashpots (bending = off)
    plain_undamped,       ///< the same, all damping ratios zero
    with_bending,         ///< + bending and twisting resistance
    with_bending_undamped ///< the same, all damping ratios zero
};

/// Evaluates one bond. No loops, indices, allocation, I/O or exceptions.
template <bool Bending, bool Damping>
BondResult evaluate(const BondCoefficients& c, const BondRest& rest, const BondEnds& e);

/// Rest state for a bond created now (keep_original_shape on): zero force and torque exactly.
BondRest rest_from_current(const BondEnds& e, double r_i, double r_j);

/// Rest state whose zero-energy shape is straight (keep_original_shape off): the spheres carry
/// rotation-minimising frames whose body x axis is the local fiber tangent.
BondRest rest_straight(double s_0, double r_i, double r_j);

}  // namespace fiberdem
