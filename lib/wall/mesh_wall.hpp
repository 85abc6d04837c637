#pragma once
// Triangle-mesh walls with the Hertz–Mindlin base contact (DESIGN.md §4, docs/contact_model.md):
// face, edge and vertex contact, each shared edge and vertex counted once, fixed or moving with a
// prescribed velocity and angular velocity (a rotating drum).

#include <span>
#include <string>
#include <vector>

#include "lib/contact/hertz_mindlin.hpp"
#include "lib/force/force_term.hpp"
#include "lib/wall/mesh_topology.hpp"
#include "lib/wall/triangle_grid.hpp"
#include "lib/wall/triangle_mesh.hpp"
#include "lib/wall/wall_motion.hpp"

namespace fiberdem {

/// A rigid triangle-mesh wall. The mesh is given at t = 0 and moves with `motion`. The surface
/// is two-sided: the winding (lib/wall/triangle_mesh.hpp) only gives the normal of a sphere whose
/// centre lies exactly on a face.
struct MeshWall {
    TriangleMesh mesh;
    ContactMaterial material;
    WallMotion motion{};
};

/// One sphere–feature contact of a mesh wall.
struct MeshContact {
    std::int32_t sphere;   ///< sphere index
    std::int32_t feature;  ///< face t, edge T + e, vertex T + E + v (MeshTopology)
    Vec3 xi;               ///< tangential history [m], world frame
    Vec3 n;                ///< contact normal, wall to sphere, world frame
};

/// All mesh walls against all free spheres. Per sphere and wall: one grid cell lookup (the
/// sphere centre taken into the wall's frame when it moves), and for each triangle listed there
/// a plane-distance test and, when within reach, the closest point (about 40 flops). Contacts
/// are counted once per feature and point: a face always; an edge or vertex only when every
/// triangle sharing it has its closest point there (the sphere centre lies in the feature's
/// Voronoi region) and only from its lowest-numbered triangle.
/// One point where a sphere touches a mesh wall.
struct MeshContactPoint {
    std::int32_t feature;   ///< MeshTopology's feature id (face, edge or vertex)
    std::int32_t triangle;  ///< a triangle that holds it
    Vec3 q;                 ///< the closest point, wall frame at t = 0 [m]
    double dist2;           ///< squared distance to the sphere centre [m^2]
};

class MeshWallTerm final : public ForceTerm, public TermState {
  public:
    /// sphere_materials[k] is the contact material of material index k; v_impact [m/s] is the
    /// expected impact speed used for the time-step limits. Every triangle must have three
    /// distinct vertices in range and a nonzero area.
    MeshWallTerm(std::vector<MeshWall> walls, std::vector<ContactMaterial> sphere_materials,
                 double v_impact);

    std::string name() const override { return "mesh walls (Hertz-Mindlin)"; }
    std::string describe() const override;
    TermEnergy compute(const Particles& p, ForceTorque& ft, const StepContext& ctx) override;
    std::vector<TimeStepLimit> time_step_limits(const Particles& p) const override;
    /// The contacts of each wall (sphere, feature, tangential history, normal).
    TermState* state() override { return this; }
    void export_state(StateArchive& out, const std::string& prefix) const override;
    void import_state(const StateArchive& in, const std::string& prefix) override;

    /// Total force of the spheres on wall w at the last evaluation [N].
    const std::vector<Vec3>& wall_forces() const { return wall_force_; }
    /// The contacts of wall w at the last evaluation, ordered by sphere.
    const std::vector<MeshContact>& contacts(std::size_t w) const { return walls_[w].contacts; }
    std::size_t wall_count() const { return walls_.size(); }
    const MeshTopology& topology(std::size_t w) const { return walls_[w].topology; }
    const MeshWall& wall(std::size_t w) const { return walls_[w].def; }

    /// Where a sphere of radius r [m] centred at x touches wall w (x in the wall's frame at
    /// t = 0): one closest point per mesh feature (face, edge or vertex) it touches, each
    /// counted once, however many triangles share it. The loop calls the same function on the
    /// triangles its grid lists near x; this one takes every triangle (for tests).
    std::vector<MeshContactPoint> contact_points(std::size_t w, const Vec3& x, double r) const;

  private:
    struct Wall {
        MeshWall def;
        MeshTopology topology;
        std::vector<Vec3> face_normal;  ///< unit, by winding, at t = 0
        std::vector<HertzMindlinPair> pairs;
        TriangleGrid grid;  ///< at t = 0, built at the first evaluation (needs the radii)
        double reach = 0.0;
        std::vector<MeshContact> contacts, previous;
    };
    TermEnergy compute_wall(Wall& w, std::size_t index, const Particles& p, ForceTorque& ft,
                            const StepContext& ctx);
    /// contact_points among `candidates`, into found (room for max_features); returns how many.
    static int contact_points(const Wall& w, const Vec3& x, double r,
                              std::span<const std::int32_t> candidates, MeshContactPoint* found);

    std::vector<Wall> walls_;
    std::vector<ContactMaterial> sphere_materials_;
    double v_impact_;
    std::vector<Vec3> wall_force_;
};

}  // namespace fiberdem
