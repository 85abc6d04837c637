#pragma once
// Coefficients of one cohesion fiber bond from the material data (DESIGN.md §3.1, §3.2).

namespace fiberdem {

/// Elastic and damping data of the fiber material of one sphere.
struct FiberMaterial {
    double Y;    ///< fiberStiffnessYM [Pa]
    double nu;   ///< fiberPoissonsRatio [-], in [0, 0.5)
    double D_n;  ///< fiberNormalDampingRatio [-]
    double D_t;  ///< fiberTangentialDampingRatio [-]
};

/// One bond end as far as the coefficients are concerned.
struct BondSphere {
    double r;  ///< radius [m]
    double m;  ///< mass [kg]
    double I;  ///< moment of inertia [kg m^2]
    FiberMaterial material;
};

/// Per-bond coefficients; the hot function never sees a Poisson's ratio.
struct BondCoefficients {
    double k_n;    ///< normal stiffness [N/m]
    double k_t;    ///< shear stiffness [N/m]
    double k_b;    ///< bending stiffness [N m/rad]
    double k_tw;   ///< twisting stiffness [N m/rad]
    double d_n;    ///< normal damping [N s/m]
    double d_t;    ///< shear damping [N s/m]
    double d_b;    ///< bending damping [N m s/rad]
    double d_tw;   ///< twisting damping [N m s/rad]
    double s_0;    ///< rest length [m]
    double s_max;  ///< maxDistanceBond: the bond breaks when s > s_max [m]

    // Intermediate quantities, kept for reports and tests.
    double Y_star;  ///< [Pa]
    double G_star;  ///< [Pa]
    double r_star;  ///< [m]
    double m_star;  ///< [kg]
    double I_star;  ///< effective rotational inertia [kg m^2]
    double A;       ///< bond cross-section [m^2]
    double I_area;  ///< second moment of area pi r*^4/4 [m^4]

    /// DESIGN.md §3: Y*, G*, A = pi r*^2, k = Y* A / s_0, d = 2 D sqrt(k m*), and the beam terms.
    static BondCoefficients from_materials(const BondSphere& i, const BondSphere& j, double s_0,
                                           double s_max);
};

}  // namespace fiberdem
