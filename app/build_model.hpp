#pragma once
// Scene -> Model: reads the centrelines, discretises them into sphere chains, creates the bonds,
// and assembles only the force terms the scene needs (DESIGN.md §1).

#include <memory>
#include <string>
#include <vector>

#include "app/scene.hpp"
#include "lib/force/force_term.hpp"
#include "lib/state/bonds.hpp"
#include "lib/wall/plane_wall.hpp"

namespace fiberdem::app {

struct FiberRecord {
    std::size_t first = 0;  ///< first sphere
    std::size_t count = 0;  ///< spheres, stored consecutively
    bool closed = false;
    int source = 0;        ///< index into Scene::fibers
    std::string label;     ///< where the centreline came from
    double spacing = 0.0;  ///< chord spacing used [m]
};

struct Model {
    Particles particles;
    Bonds bonds;
    std::vector<FiberRecord> fibers;
    std::vector<PlaneWall> walls;
    std::vector<FiberMaterial> fiber_materials;      ///< by material index
    std::vector<ContactMaterial> contact_materials;  ///< by material index
    std::vector<std::string> notes;                  ///< what discretisation adjusted or dropped
    bool bending = true;
    bool damping = true;  ///< any nonzero bond damping ratio
};

/// Builds spheres and bonds. Throws SceneError naming the scene key and the geometry problem.
Model build_model(const Scene& scene);

/// The force terms of the scene, each only when needed: bonds when there are any, gravity when
/// g != 0, plane walls when there are any. The terms reference model.bonds.
std::vector<std::unique_ptr<ForceTerm>> assemble_terms(const Scene& scene, Model& model);

/// Bounding box of the sphere surfaces [m].
struct Box {
    Vec3 lo, hi;
};
Box bounding_box(const Particles& p);

/// Energy below which a balance error is round-off [J], from the model's own energy scales.
double energy_floor(const Scene& scene, const Model& model);

}  // namespace fiberdem::app
