#pragma once
// Scene -> Model: reads the centrelines, discretises them into sphere chains, creates the bonds,
// and assembles only the force terms the scene needs (DESIGN.md §1).

#include <memory>
#include <string>
#include <vector>

#include "app/run_limits.hpp"
#include "app/scene.hpp"
#include "lib/force/force_term.hpp"
#include "lib/state/bonds.hpp"
#include "lib/wall/mesh_wall.hpp"
#include "lib/wall/plane_wall.hpp"
#include "lib/wall/triangle_mesh.hpp"

namespace fiberdem::app {

struct FiberRecord {
    std::size_t first = 0;  ///< first sphere
    std::size_t count = 0;  ///< spheres, stored consecutively
    bool closed = false;
    int source = 0;        ///< index into Scene::fibers
    std::string label;     ///< where the centreline came from
    double spacing = 0.0;  ///< chord spacing used [m]
};

/// The loose spheres of one [[spheres]] source (fiber_id -1): every copy of the file's rows,
/// stored consecutively, copy by copy.
struct LooseRecord {
    std::size_t first = 0;           ///< first sphere
    std::size_t count = 0;           ///< spheres: rows x copies
    int source = 0;                  ///< index into Scene::spheres
    std::vector<std::size_t> lines;  ///< the file line of each row, for messages
};

/// The live state of a run built from a Scene (DESIGN.md §1 calls it the System): the spheres,
/// the bonds, the fibers they came from and the walls.
struct Model {
    Particles particles;
    Bonds bonds;
    std::vector<FiberRecord> fibers;
    std::vector<LooseRecord> loose;  ///< by [[spheres]] source
    std::vector<PlaneWall> walls;
    /// Triangle-mesh walls (the [[walls]] of type "mesh", in scene order), placed, with
    /// normals into the domain (lib/wall/triangle_mesh.hpp); the material index of each.
    std::vector<TriangleMesh> mesh_walls;
    std::vector<int> mesh_wall_material;
    std::vector<FiberMaterial> fiber_materials;      ///< by material index
    std::vector<ContactMaterial> contact_materials;  ///< by material index
    std::vector<std::string> notes;                  ///< what discretisation adjusted or dropped
    bool bending = true;
    bool damping = true;    ///< any nonzero bond damping ratio
    MemoryEstimate memory;  ///< of the model while it runs (app/run_limits.hpp)
};

/// Builds spheres and bonds. Throws SceneError naming the scene key and the geometry problem;
/// a source whose sphere count (from its curve lengths / spacing and its copies, before they
/// are allocated) needs more memory than the machine has available; a sphere that starts
/// behind a plane wall or overlapping a wall by more than wall_overlap_limit of its radius.
Model build_model(const Scene& scene);

/// The largest overlap with a wall a sphere may start with, as a fraction of its radius: a
/// settled state exported from a run touches its walls by a little (reported as a note).
inline constexpr double wall_overlap_limit = 0.01;

/// Throws SceneError for a sphere of `model` whose centre is behind a plane wall or which
/// overlaps a wall (plane, rectangle or mesh) by more than wall_overlap_limit of its radius,
/// naming the fiber, the sphere and the wall; adds a note for smaller overlaps.
void check_wall_overlaps(const Scene& scene, Model& model);

/// "sphere 3 of fiber '...'" or "sphere 2 of spheres[0] (bed.csv:4, copy 7)", for messages.
std::string sphere_name(const Scene& scene, const Model& model, std::size_t i);

/// True when some bond can break by its strength (a material sets fiberTensileStrength or
/// fiberShearStrength): the bond term checks them and energy.csv counts the breaks by cause.
bool bond_strengths(const Model& model);

/// True when some bond is plastic (a material sets fiberYieldStress): the bond term caps the
/// bending and twisting moments and energy.csv books the plastic work.
bool plastic_bonds(const Model& model);

/// The force terms of the scene, each only when needed: bonds when there are any, gravity when
/// g != 0, sphere–sphere contacts when two unbonded spheres can meet (sphere_contacts_needed),
/// plane and rectangle walls, mesh walls when there are any. The terms reference model.bonds.
/// Adds a note saying whether sphere–sphere contacts were built and why.
std::vector<std::unique_ptr<ForceTerm>> assemble_terms(const Scene& scene, Model& model);

/// Why the scene needs the sphere–sphere contact term, or nothing when no two unbonded spheres
/// can ever meet. With [contacts] sphere_sphere = "auto" (the default) it is needed when there
/// are two or more fibers; or one fiber of 2 spheres and walls (its bond can break and a wall
/// bring the two back together); or one fiber of 3 or more spheres with walls, or closed, or
/// curved, or with initial velocities that are not all equal (it can fold onto itself). A single
/// straight fiber translating rigidly in free space (uniform gravity, clamped or not) needs none.
std::optional<std::string> sphere_contacts_needed(const Scene& scene, const Model& model);

/// The mesh walls of the scene with their materials and motions, in scene order.
std::vector<MeshWall> mesh_walls(const Scene& scene, const Model& model);

/// The prescribed motion of each mesh wall, in scene order (a rotation about the mesh's box
/// centre unless the scene gives one).
std::vector<WallMotion> mesh_wall_motions(const Scene& scene, const Model& model);

/// Bounding box of the sphere surfaces [m].
struct Box {
    Vec3 lo, hi;
};
Box bounding_box(const Particles& p);

/// Energy below which a balance error is round-off [J], from the model's own energy scales.
double energy_floor(const Scene& scene, const Model& model);

}  // namespace fiberdem::app
