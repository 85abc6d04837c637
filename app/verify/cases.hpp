#pragma once
// The verification cases of `fiberdem verify` (DESIGN.md §7), each with an exact reference.
// `quick` gives a shorter ladder (the whole quick set runs in seconds).

#include <string>
#include <vector>

#include "app/verify/verify_case.hpp"

namespace fiberdem::app {

/// Two bonded equal spheres stretched and released: the damped oscillator
/// m* u'' = -k_n u - d_n u', damping ratio D exactly.
VerifyCase axial_pair_case(double D, bool quick);

/// Two bonded unequal spheres (bending off, rotations free), one displaced across the bond: the
/// shear mode omega^2 = k_t (1/m_i + 1/m_j + l_i^2/I_i + l_j^2/I_j) with the model's levers.
VerifyCase shear_pair_case(bool quick);

/// The unequal pair of shear_pair_case (two materials, D = 0.1) stretched and released: the
/// damped oscillator with omega_0 and m* from the seed's pair formulas, written out by hand.
VerifyCase unequal_pair_axial_case(bool quick);

/// The shear frequency by the formula and by the linearised modal analysis of the same pair.
struct ShearFrequencyCheck {
    double omega_formula = 0.0;  ///< [rad/s]
    double omega_modal = 0.0;    ///< the modal frequency closest to it [rad/s]
};
ShearFrequencyCheck shear_pair_frequencies();

/// Free-free axial chain of N spheres excited in its first and last modes:
/// omega_k = 2 sqrt(k_n/m) sin(k pi / (2N)).
VerifyCase axial_chain_case(bool quick);

/// Small-amplitude response of a clamped 3-D helix of unequal spheres against the modal solution
/// of its linearised equations (undamped: generalized eigenproblem; damped: state space).
VerifyCase modal_case(bool damped, bool quick);

/// Undamped 3-D fiber with a random kick: the largest relative energy error over a fixed time.
VerifyCase energy_drift_case(bool quick);

enum class CantileverLoad { tip, gravity };

/// Cantilever settled under a small load (viscous drag) against the exact static solution of the
/// discrete chain: the time-integration (settling) error, reported apart from the model error.
VerifyCase cantilever_static_case(CantileverLoad load, bool quick);

/// First bending frequency of the undamped cantilever against the discrete chain's own first
/// eigenfrequency (the time error); cantilever_model_errors gives the model error.
VerifyCase cantilever_frequency_case(bool quick);

/// Tapered cantilever of touching spheres (radius 4 -> 2 mm) settled under its weight against the
/// exact static solution of the discrete chain (time error); the note gives the model error
/// against Euler–Bernoulli of the linearly tapered section.
VerifyCase tapered_cantilever_case(bool quick);

/// Discrete-chain cantilever against the continuum, N spheres per length L at fixed radius.
struct ModelErrorRow {
    std::string quantity;     ///< "tip load", "gravity", "first frequency"
    int spheres = 0;          ///< N free spheres
    double s_0_over_L = 0.0;  ///< spacing / length
    double discrete = 0.0;    ///< the exact discrete value (deflection [m] or omega [rad/s])
    double euler_bernoulli = 0.0;
    double timoshenko = 0.0;  ///< NaN where no closed form is used
    double error_eb = 0.0;    ///< |discrete / euler_bernoulli - 1|
    double error_timoshenko = 0.0;
    double order_eb = 0.0;  ///< against the previous row of the same quantity (in s_0/L)
    double order_timoshenko = 0.0;
};
std::vector<ModelErrorRow> cantilever_model_errors(const std::vector<int>& spheres);

/// The closed-form static tip deflection of the discrete chain against the linear solve of its
/// finite-difference stiffness (both exact for the discrete model; must agree to round-off).
struct CantileverStaticCheck {
    double closed_form = 0.0;   ///< [m]
    double linear_solve = 0.0;  ///< [m]
};
CantileverStaticCheck cantilever_static_check(CantileverLoad load, int spheres);

enum class HertzMeasure { contact_time, restitution };

/// A sphere hitting a plane wall (lib/wall PlaneWallTerm) at normal incidence, no gravity:
/// e = 1 against Hertz theory (contact time, restitution 1); e < 1 against the requested
/// coefficient of restitution.
VerifyCase hertz_wall_case(HertzMeasure measure, double e, bool quick);

/// A plastic bond turned in one plane to 3x its elastic limit and released: the residual
/// rotation against total - 2 asin(M_p / (2 k_b)) (= total - M_p / k_b to O(phi^3)).
VerifyCase plastic_case(bool quick);

/// A bond pulled at constant speed breaks at the elongation sigma_t s_0 / Y*.
VerifyCase strength_case(bool quick);

/// A cohesive pair at rest settles at the root of Hertz force = k_c A_c(delta).
VerifyCase cohesion_case(bool quick);

/// Every case, in report order.
std::vector<VerifyCase> all_cases(bool quick);

}  // namespace fiberdem::app
