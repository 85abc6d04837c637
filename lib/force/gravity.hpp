#pragma once
// Uniform gravity: F = m g on every sphere, potential energy -m g.x.

#include <memory>

#include "lib/force/force_term.hpp"

namespace fiberdem {

class GravityTerm final : public TeamForceTerm {
  public:
    explicit GravityTerm(const Vec3& g) : g_(g) {}  ///< g [m/s^2]
    std::string name() const override { return "gravity"; }
    std::string describe() const override;
    void prepare(const Particles& p, const StepContext&) override { sums_.prepare(p.size()); }
    void compute_team(const Particles& p, ForceTorque& ft, const StepContext& ctx,
                      const Team& team) override;
    Reads reads() const override { return Reads::own_spheres; }
    TermEnergy finish() override { return sums_.total(); }
    std::vector<TimeStepLimit> time_step_limits(const Particles&) const override { return {}; }
    /// Uniform: sum_i m_i g . (v_i - v_cm) = 0.
    bool centre_of_mass_neutral() const override { return true; }

  private:
    Vec3 g_;
    BlockSums<TermEnergy> sums_;
};

}  // namespace fiberdem
