#pragma once
// Background (mass-proportional) drag: F = -c m v, T = -c I omega on every sphere. It damps every
// mode at the same rate, zeta_k = c / (2 omega_k), so slow bending modes settle to their static
// shape, which the bond dashpots (stiffness-proportional) cannot do.

#include "lib/force/force_term.hpp"

namespace fiberdem {

class ViscousDampingTerm final : public TeamForceTerm {
  public:
    explicit ViscousDampingTerm(double c) : c_(c) {}  ///< c [1/s]
    std::string name() const override { return "viscous damping"; }
    std::string describe() const override;
    void prepare(const Particles& p, const StepContext&) override { sums_.prepare(p.size()); }
    void compute_team(const Particles& p, ForceTorque& ft, const StepContext& ctx,
                      const Team& team) override;
    Reads reads() const override { return Reads::own_spheres; }
    TermEnergy finish() override { return sums_.total(); }
    /// A pure drag under the integrator (dashpots see the predicted velocity) is stable for
    /// dt < 1/c.
    std::vector<TimeStepLimit> time_step_limits(const Particles&) const override;

  private:
    double c_;
    BlockSums<TermEnergy> sums_;
};

}  // namespace fiberdem
