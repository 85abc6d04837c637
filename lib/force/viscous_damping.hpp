#pragma once
// Background (mass-proportional) drag: F = -c m v, T = -c I omega on every sphere. It damps every
// mode at the same rate, zeta_k = c / (2 omega_k), so slow bending modes settle to their static
// shape, which the bond dashpots (stiffness-proportional) cannot do.

#include "lib/force/force_term.hpp"

namespace fiberdem {

class ViscousDampingTerm final : public ForceTerm {
  public:
    explicit ViscousDampingTerm(double c) : c_(c) {}  ///< c [1/s]
    std::string name() const override { return "viscous damping"; }
    std::string describe() const override;
    TermEnergy compute(const Particles& p, ForceTorque& ft, const StepContext& ctx) override;
    /// A pure drag under the integrator (dashpots see the predicted velocity) is stable for
    /// dt < 1/c.
    std::vector<TimeStepLimit> time_step_limits(const Particles&) const override;

  private:
    double c_;
};

}  // namespace fiberdem
