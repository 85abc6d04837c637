#pragma once
// Hertz–Mindlin contact with tangential history and Coulomb friction, as LIGGGHTS `hertz` +
// `tangential history` (DESIGN.md §4, docs/contact_model.md). Value types only: the caller owns
// the history.

#include <cstddef>
#include <vector>

#include "lib/contact/contact_material.hpp"
#include "lib/math.hpp"

namespace fiberdem {

/// The part of the coefficients that depends on the two materials only. Built once per pair of
/// materials: the restitution calibration (an ODE solve, ~1 ms) runs here, never per contact.
struct HertzMindlinPair {
    double Y_star;  ///< 1/Y* = (1-nu_a^2)/E_a + (1-nu_b^2)/E_b [Pa]
    double G_star;  ///< 1/G* = 2(2-nu_a)(1+nu_a)/E_a + 2(2-nu_b)(1+nu_b)/E_b [Pa]
    double beta;    ///< damping parameter <= 0 that gives the pair restitution sqrt(e_a e_b)
    double mu;      ///< friction coefficient sqrt(mu_a mu_b) [-]

    static HertzMindlinPair from_materials(const ContactMaterial& a, const ContactMaterial& b);
};

/// Pair coefficients of one contact: the material pair and the two bodies (a wall: r = m = inf;
/// a fixed sphere: m = inf).
struct HertzMindlinCoefficients {
    double Y_star;  ///< [Pa]
    double G_star;  ///< [Pa]
    double R_star;  ///< effective radius r_a r_b / (r_a + r_b) [m]
    double m_star;  ///< effective mass m_a m_b / (m_a + m_b) [kg]
    double beta;    ///< damping parameter <= 0 (calibrated, hertz_beta_for_restitution)
    double mu;      ///< friction coefficient [-]

    static HertzMindlinCoefficients from(const HertzMindlinPair& pair, double r_a, double r_b,
                                         double m_a, double m_b);
    /// Convenience for tests and one-off use: solves the restitution calibration every call.
    static HertzMindlinCoefficients from(const ContactMaterial& a, const ContactMaterial& b,
                                         double r_a, double r_b, double m_a, double m_b);
};

/// Pair coefficients for every pair of n materials (symmetric), built once at assembly.
class HertzMindlinPairTable {
  public:
    HertzMindlinPairTable() = default;
    explicit HertzMindlinPairTable(const std::vector<ContactMaterial>& materials);
    const HertzMindlinPair& operator()(std::size_t a, std::size_t b) const {
        return pairs_[a * n_ + b];
    }
    std::size_t size() const { return n_; }

  private:
    std::size_t n_ = 0;
    std::vector<HertzMindlinPair> pairs_;
};

/// The pair of a wall material with each sphere material, indexed by sphere material.
std::vector<HertzMindlinPair> wall_pairs(const ContactMaterial& wall,
                                         const std::vector<ContactMaterial>& sphere_materials);

/// Geometry and kinematics of one contact, from body a's side: n points from b to a.
struct ContactKinematics {
    double delta;  ///< overlap [m], > 0 in contact
    Vec3 n;        ///< unit normal, from b towards a
    Vec3 v_rel;    ///< velocity of a's contact point relative to b's [m/s]
};

struct ContactResult {
    Vec3 force_on_a = Vec3::Zero();  ///< [N], applied at the contact point
    double energy = 0.0;             ///< Hertz elastic energy + tangential spring energy [J]
    double dissipation = 0.0;  ///< power lost to damping and sliding [W]; the tangential part is
                               ///< the balance of the incremental spring, briefly < 0 when its
                               ///< stiffness grows with the overlap
};

/// Evaluates the contact and advances the tangential history xi [m] by one step dt [s]:
/// xi is rotated onto the current tangent plane, incremented by v_t dt, and rescaled when the
/// Coulomb limit |F_t| <= mu F_n is reached. The normal force F_n >= 0 never attracts.
ContactResult hertz_mindlin(const HertzMindlinCoefficients& c, const ContactKinematics& k, Vec3& xi,
                            double dt);

}  // namespace fiberdem
