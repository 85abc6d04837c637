#pragma once
// Hertz–Mindlin contact with tangential history and Coulomb friction, as LIGGGHTS `hertz` +
// `tangential history` (DESIGN.md §4). Value types only: the caller owns the history.

#include "lib/contact/contact_material.hpp"
#include "lib/math.hpp"

namespace fiberdem {

/// Pair coefficients from the two materials and the two bodies (a wall: r = inf, m = inf).
struct HertzMindlinCoefficients {
    double Y_star;  ///< 1/Y* = (1-nu_a^2)/E_a + (1-nu_b^2)/E_b [Pa]
    double G_star;  ///< 1/G* = 2(2-nu_a)(1+nu_a)/E_a + 2(2-nu_b)(1+nu_b)/E_b [Pa]
    double R_star;  ///< effective radius [m]
    double m_star;  ///< effective mass [kg]
    double beta;    ///< ln(e)/sqrt(ln(e)^2 + pi^2), <= 0
    double mu;      ///< friction coefficient [-]

    static HertzMindlinCoefficients from(const ContactMaterial& a, const ContactMaterial& b,
                                         double r_a, double r_b, double m_a, double m_b);
};

/// Geometry and kinematics of one contact, from body a's side: n points from b to a.
struct ContactKinematics {
    double delta;  ///< overlap [m], > 0 in contact
    Vec3 n;        ///< unit normal, from b towards a
    Vec3 v_rel;    ///< velocity of a's contact point relative to b's [m/s]
};

struct ContactResult {
    Vec3 force_on_a = Vec3::Zero();  ///< [N], applied at the contact point
    double energy = 0.0;             ///< Hertz elastic energy + tangential spring energy [J]
    double dissipation = 0.0;        ///< power lost to damping and sliding, >= 0 [W]
};

/// Evaluates the contact and advances the tangential history xi [m] by one step dt [s]:
/// xi is rotated onto the current tangent plane, incremented by v_t dt, and rescaled when the
/// Coulomb limit |F_t| <= mu F_n is reached.
ContactResult hertz_mindlin(const HertzMindlinCoefficients& c, const ContactKinematics& k, Vec3& xi,
                            double dt);

}  // namespace fiberdem
