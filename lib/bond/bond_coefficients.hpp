#pragma once
// Coefficients of the cohesion fiber bonds from the material data (DESIGN.md §3.1, §3.2). A set
// belongs to a material pair and a pair of radii: the rest length s_0 is the bond's own, and its
// stiffness and damping follow from the set and s_0 (BondScalesOf::at), in the bond kernel.

#include <cmath>
#include <limits>

namespace fiberdem {

/// Elastic and damping data of the fiber material of one sphere.
struct FiberMaterial {
    double Y;    ///< fiberStiffnessYM [Pa]
    double nu;   ///< fiberPoissonsRatio [-], in [0, 0.5)
    double D_n;  ///< fiberNormalDampingRatio [-]
    double D_t;  ///< fiberTangentialDampingRatio [-]
    /// fiberTensileStrength [Pa]: a bond breaks when its beam stress reaches it (infinite: off).
    double sigma_t = std::numeric_limits<double>::infinity();
    /// fiberShearStrength [Pa]: a bond breaks when its shear stress reaches it (infinite: off).
    double tau_s = std::numeric_limits<double>::infinity();
    /// fiberYieldStress [Pa]: bending and twist are elastic-perfectly-plastic (infinite: off).
    double sigma_y = std::numeric_limits<double>::infinity();
};

/// One bond end as far as the coefficients are concerned.
struct BondSphere {
    double r;  ///< radius [m]
    double m;  ///< mass [kg]
    double I;  ///< moment of inertia [kg m^2]
    FiberMaterial material;
};

/// Stiffness and damping of one bond (S = double) or of W bonds (S = LanesOf<W>).
template <class S>
struct BondStiffnessOf {
    S k_n;   ///< normal stiffness [N/m]
    S k_t;   ///< shear stiffness [N/m]
    S k_b;   ///< bending stiffness [N m/rad]
    S k_tw;  ///< twisting stiffness [N m/rad]
    S d_n;   ///< normal damping [N s/m]
    S d_t;   ///< shear damping [N s/m]
    S d_b;   ///< bending damping [N m s/rad]
    S d_tw;  ///< twisting damping [N m s/rad]
};
using BondStiffness = BondStiffnessOf<double>;

/// What a bond's stiffness and damping scale from, whatever its rest length: k = K / s_0 and
/// d = 2 D sqrt(k m*) = C / sqrt(s_0).
template <class S>
struct BondScalesOf {
    S Y_A;   ///< Y* A [N]
    S G_A;   ///< G* A [N]
    S Y_I;   ///< Y* I [N m^2]
    S G_J;   ///< G* J [N m^2]
    S C_n;   ///< 2 D_n sqrt(Y* A m*) [N s / m^(1/2)]
    S C_t;   ///< 2 D_t sqrt(G* A m*)
    S C_b;   ///< 2 D_t sqrt(Y* I I*)
    S C_tw;  ///< 2 D_t sqrt(G* J I*)

    /// k_n = Y* A / s_0, k_t = G* A / s_0, k_b = Y* I / s_0, k_tw = G* J / s_0, and
    /// d = 2 D sqrt(k m*) (I* for the rotations): one division and one square root per bond.
    [[gnu::always_inline]] BondStiffnessOf<S> at(const S& s_0) const {
        using std::sqrt;
        const S inv_s_0 = S(1.0) / s_0;
        const S root = sqrt(inv_s_0);
        return {Y_A * inv_s_0, G_A * inv_s_0, Y_I * inv_s_0, G_J * inv_s_0,
                C_n * root,    C_t * root,    C_b * root,    C_tw * root};
    }
};
using BondScales = BondScalesOf<double>;

/// The coefficients that bonds between spheres of one material pair and radii share.
struct BondCoefficients {
    BondScales scales;  ///< what the hot loop reads
    double s_max;       ///< maxDistanceBond: the bond breaks when s > s_max [m]

    // Intermediate quantities, kept for reports and tests.
    double Y_star;  ///< [Pa]
    double G_star;  ///< [Pa]
    double r_star;  ///< [m]
    double m_star;  ///< [kg]
    double I_star;  ///< effective rotational inertia [kg m^2]
    double A;       ///< bond cross-section [m^2]
    double I_area;  ///< second moment of area pi r*^4/4 [m^4]
    /// Beam strengths (Potyondy & Cundall 2004): the weaker material's [Pa]; infinite: off.
    double tensile_strength = std::numeric_limits<double>::infinity();
    double shear_strength = std::numeric_limits<double>::infinity();

    /// Fully plastic moments of the solid circular section of radius r* (infinite: elastic):
    /// M_p = 4/3 sigma_y r*^3 in bending, T_p = 2 pi/3 tau_y r*^3 in twist, tau_y = sigma_y/sqrt 3.
    /// Of two materials, the weaker yield stress governs.
    double M_p = std::numeric_limits<double>::infinity();
    double T_p = std::numeric_limits<double>::infinity();

    /// True when the bond yields: its rest orientation moves once the moments reach M_p, T_p.
    bool is_plastic() const { return std::isfinite(M_p); }

    /// True when a strength is finite: the bond can break before s > s_max.
    bool has_strength() const {
        return std::isfinite(tensile_strength) || std::isfinite(shear_strength);
    }

    /// DESIGN.md §3: Y*, G*, A = pi r*^2, the beam terms, and the scales of k = Y* A / s_0 and
    /// d = 2 D sqrt(k m*).
    static BondCoefficients from_materials(const BondSphere& i, const BondSphere& j, double s_max);

    /// Stiffness and damping of a bond of rest length s_0 [m].
    BondStiffness at(double s_0) const { return scales.at(s_0); }
};

}  // namespace fiberdem
