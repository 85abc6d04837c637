#pragma once
// Plane walls with the Hertz–Mindlin base contact (the fiber bond model is never a wall model,
// DESIGN.md §4): infinite planes (a half space: a sphere is pushed out along the normal however
// deep it is) and bounded rectangles (a two-sided plate of zero thickness with face, edge and
// corner contact), either of them fixed or moving with a prescribed velocity and angular velocity.

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "lib/contact/hertz_mindlin.hpp"
#include "lib/force/force_term.hpp"
#include "lib/parallel.hpp"
#include "lib/wall/wall_motion.hpp"

namespace fiberdem {

/// An infinite plane, or a rectangle when half_u > 0 and half_v > 0.
struct PlaneWall {
    Vec3 point;   ///< a point on the plane at t = 0 [m]; a rectangle's centre
    Vec3 normal;  ///< unit normal at t = 0, into the domain (a rectangle is two-sided)
    ContactMaterial material;
    WallMotion motion{};       ///< prescribed motion; none by default
    Vec3 axis = Vec3::Zero();  ///< rectangle: unit in-plane direction of the half size half_u
    double half_u = 0.0;       ///< rectangle half size along axis [m]
    double half_v = 0.0;       ///< rectangle half size along normal x axis [m]

    bool bounded() const { return half_u > 0.0 && half_v > 0.0; }
};

/// A rectangle with centre, normal, in-plane axis and half sizes [m].
inline PlaneWall rectangle_wall(const Vec3& centre, const Vec3& normal, const Vec3& axis,
                                double half_u, double half_v, const ContactMaterial& material,
                                const WallMotion& motion = {}) {
    return PlaneWall{centre, normal, material, motion, axis, half_u, half_v};
}

/// All plane walls against all free spheres. Cost per sphere and wall: one dot product (plane)
/// or a clamp of two coordinates (rectangle), plus one Hertz–Mindlin evaluation in contact.
/// Holds the tangential history of the spheres touching each wall (32 bytes per contact, none
/// for the spheres away from it); it is dropped when the contact opens.
class PlaneWallTerm final : public ForceTerm, public TermState {
  public:
    /// sphere_materials[k] is the contact material of material index k; v_impact [m/s] is the
    /// expected impact speed used for the time-step limits.
    PlaneWallTerm(std::vector<PlaneWall> walls, std::vector<ContactMaterial> sphere_materials,
                  double v_impact);

    std::string name() const override { return "plane walls (Hertz-Mindlin)"; }
    std::string describe() const override;
    TermEnergy compute(const Particles& p, ForceTorque& ft, const StepContext& ctx) override;
    std::vector<TimeStepLimit> time_step_limits(const Particles& p) const override;
    /// The tangential histories of the spheres touching each wall.
    TermState* state() override { return this; }
    void export_state(StateArchive& out, const std::string& prefix) const override;
    void import_state(const StateArchive& in, const std::string& prefix) override;

    /// Total force of the spheres on wall w at the last evaluation [N].
    const std::vector<Vec3>& wall_forces() const { return wall_force_; }
    /// Spheres touching wall w at the last evaluation.
    const std::vector<std::size_t>& wall_contacts() const { return wall_contacts_; }
    const std::vector<PlaneWall>& walls() const { return walls_; }

    /// Tangential histories of the spheres touching one wall, ascending by sphere.
    struct Touching {
        std::vector<std::int32_t> sphere;
        std::vector<Vec3> history;  ///< tangential displacement [m]
        void clear() {
            sphere.clear();
            history.clear();
        }
    };

    /// Where a wall is at this step.
    struct Now {
        Vec3 point, normal, axis_u, axis_v;
    };
    /// What one block of spheres adds up against one wall.
    struct Partial {
        TermEnergy energy;
        Vec3 force_on_wall = Vec3::Zero();
        std::size_t contacts = 0;
        Partial& operator+=(const Partial& o);
    };

  private:
    void prepare(const Particles& p, const StepContext& ctx);
    TermEnergy finish();

    std::vector<PlaneWall> walls_;
    std::vector<ContactMaterial> sphere_materials_;
    std::vector<std::vector<HertzMindlinPair>> pairs_;  ///< [wall][sphere material]
    double v_impact_;
    std::vector<Touching> touching_;            ///< [wall], from the last evaluation
    std::vector<Touching> next_;                ///< scratch for the next list
    std::vector<std::vector<Touching>> block_;  ///< [wall][block]: what each block found
    std::vector<Now> now_;                      ///< [wall], at this step
    std::vector<BlockSums<Partial>> sums_;      ///< [wall]
    std::vector<Vec3> wall_force_;
    std::vector<std::size_t> wall_contacts_;
};

/// Where a sphere touches a wall: the overlap delta [m] (> 0 in contact) and the unit normal n
/// from the wall towards the sphere centre.
struct WallContactPoint {
    double delta;
    Vec3 n;
};

/// Where a sphere of radius r [m] centred at x touches plane wall `wall`, which stands at `at`
/// now (Bounded: wall.bounded()). An infinite plane is a half space: delta = r - h however deep
/// the centre is. A rectangle is a two-sided plate: its face on the centre's side, or its nearest
/// edge or corner. The loop of PlaneWallTerm and the tests call this one function.
template <bool Bounded>
inline WallContactPoint plane_contact_point(const PlaneWall& wall, const PlaneWallTerm::Now& at,
                                            const Vec3& x, double r) {
    const Vec3 d = x - at.point;
    const double h = d.dot(at.normal);  // signed distance from the plane
    if constexpr (!Bounded) {
        return {r - h, at.normal};
    } else {
        if (std::abs(h) >= r) return {0.0, at.normal};
        // Closest point of the plate: clamp the in-plane coordinates.
        const double a = d.dot(at.axis_u), b = d.dot(at.axis_v);
        const double a_c = std::clamp(a, -wall.half_u, wall.half_u);
        const double b_c = std::clamp(b, -wall.half_v, wall.half_v);
        // Face: the side the centre is on.
        if (a_c == a && b_c == b) return {r - std::abs(h), h < 0.0 ? Vec3(-at.normal) : at.normal};
        // Edge or corner.
        const Vec3 gap = d - a_c * at.axis_u - b_c * at.axis_v;
        const double dist = gap.norm();
        const double delta = r - dist;
        return {delta, delta > 0.0 ? Vec3(gap / dist) : at.normal};
    }
}

}  // namespace fiberdem
