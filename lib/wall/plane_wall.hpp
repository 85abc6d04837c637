#pragma once
// Infinite plane walls with the Hertz–Mindlin base contact (the fiber bond model is never a wall
// model, DESIGN.md §4).

#include <memory>
#include <vector>

#include "lib/contact/hertz_mindlin.hpp"
#include "lib/force/force_term.hpp"

namespace fiberdem {

struct PlaneWall {
    Vec3 point;   ///< a point on the plane [m]
    Vec3 normal;  ///< unit normal into the domain
    ContactMaterial material;
};

/// All plane walls against all spheres. Cost per sphere and wall: one dot product, plus one
/// Hertz–Mindlin evaluation when in contact. Holds the tangential history per (wall, sphere).
class PlaneWallTerm final : public ForceTerm {
  public:
    /// sphere_materials[k] is the contact material of material index k; v_impact [m/s] is the
    /// expected impact speed used for the collision-time limit.
    PlaneWallTerm(std::vector<PlaneWall> walls, std::vector<ContactMaterial> sphere_materials,
                  double v_impact);

    std::string name() const override { return "plane walls (Hertz-Mindlin)"; }
    std::string describe() const override;
    TermEnergy compute(const Particles& p, ForceTorque& ft, const StepContext& ctx) override;
    std::vector<TimeStepLimit> time_step_limits(const Particles& p) const override;

    /// Total force of the spheres on wall w at the last evaluation [N].
    const std::vector<Vec3>& wall_forces() const { return wall_force_; }
    const std::vector<PlaneWall>& walls() const { return walls_; }

  private:
    std::vector<PlaneWall> walls_;
    std::vector<ContactMaterial> sphere_materials_;
    double v_impact_;
    std::vector<std::vector<Vec3>> history_;  ///< [wall][sphere] tangential displacement [m]
    std::vector<Vec3> wall_force_;
};

/// Hertz limits for one sphere hitting a body at speed v: the stiffness at the largest overlap
/// gives the stability step, and a twentieth of the collision time resolves the impact.
std::vector<TimeStepLimit> hertz_time_step_limits(const std::string& term,
                                                  const HertzMindlinCoefficients& c, double v);

}  // namespace fiberdem
