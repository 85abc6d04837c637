#pragma once
// Uniform gravity: F = m g on every sphere, potential energy -m g.x.

#include <memory>

#include "lib/force/force_term.hpp"

namespace fiberdem {

class GravityTerm final : public ForceTerm {
  public:
    explicit GravityTerm(const Vec3& g) : g_(g) {}  ///< g [m/s^2]
    std::string name() const override { return "gravity"; }
    std::string describe() const override;
    TermEnergy compute(const Particles& p, ForceTorque& ft, const StepContext& ctx) override;
    std::vector<TimeStepLimit> time_step_limits(const Particles&) const override { return {}; }
    /// Uniform: sum_i m_i g . (v_i - v_cm) = 0.
    bool centre_of_mass_neutral() const override { return true; }

  private:
    Vec3 g_;
};

}  // namespace fiberdem
