#pragma once
// The normal impact of the Hertz contact with LIGGGHTS' restitution damping and no attraction
// (docs/contact_model.md): restitution and contact duration as functions of the damping
// parameter beta, and the beta that gives a requested restitution.
//
// In units of the impact (delta = delta_s x, t = tau s with tau = (m*/K)^(2/5) v^(-1/5),
// delta_s = v tau, K = 4/3 Y* sqrt(R*)) the normal force F = K delta^(3/2) + gamma_n delta' with
// gamma_n = -2 sqrt(5/6) beta sqrt(2 Y* sqrt(R* delta) m*) becomes
//     x'' = -max(0, x^(3/2) + c x^(1/4) x'),   c = sqrt(5) |beta|,   x(0) = 0, x'(0) = 1:
// the restitution depends on beta only, not on the speed, the masses or the stiffness.

namespace fiberdem {

/// Outcome of a normal impact of the clamped Hertz model, in impact units.
struct HertzImpact {
    double restitution;  ///< rebound speed / approach speed [-]
    double duration;     ///< contact duration in units of tau = (m*/K)^(2/5) v^(-1/5) [-]
};

/// Integrates the dimensionless impact for damping parameter beta <= 0 (RK4 with steps graded
/// from 1e-9 to 1e-3 near the singular start; relative error below 1e-7). The contact ends
/// when the normal force reaches zero while separating (from then on the clamp holds it at zero).
HertzImpact hertz_impact(double beta);

/// The damping parameter beta <= 0 for which the clamped model rebounds with restitution e in
/// (0, 1] (root of hertz_impact(beta).restitution = e to 1e-10, about 15 integrations, ~1 ms).
/// For the unclamped model LIGGGHTS' beta = ln e / sqrt(ln^2 e + pi^2) is exact; the clamp,
/// which removes the dashpot's pull at the end of the contact, needs a larger |beta|.
double hertz_beta_for_restitution(double e);

/// Undamped contact duration in impact units: 2 (5/4)^(2/5) (2/5) sqrt(pi) Gamma(2/5)/Gamma(9/10)
/// = 3.2181 (Hertz: t_c = 2.868 (m*^2 / (R* Y*^2 v))^(1/5)).
double hertz_undamped_duration();

}  // namespace fiberdem
