#pragma once
// One [[fibers]] source of a scene as sphere chains: its file read (curve file or gmsh
// .geo/.msh, by extension), scaled, discretised per physical group, rotated and translated;
// and the rigid motions of its copies (lattice, or random with overlap rejection).

#include <limits>
#include <string>
#include <vector>

#include "app/scene.hpp"
#include "geometry/placement.hpp"
#include "lib/state/particles.hpp"
#include "lib/wall/triangle_mesh.hpp"

namespace fiberdem::app {

/// One fiber of a source before copies, in scene coordinates.
struct SourceFiber {
    geometry::SphereChain chain;
    std::size_t group = 0;  ///< index into FiberSpec::groups (0 for a curve file)
    std::string label;      ///< where it came from, for messages
};

/// The properties of the fibers of group g: FiberSpec::groups[g], or the source's own values
/// for a curve file.
FiberGroupSpec group_properties(const FiberSpec& spec, std::size_t g);

/// Reads and discretises every fiber of the source: the geometry is scaled before
/// discretisation (spacing and radius are not scaled), then rotated and translated. Throws
/// geometry::GeometryError naming the file and the curve; geometry::SphereCountError, before
/// discretising, when the curves would give more than `max_spheres` spheres (curve length /
/// spacing + 1 each).
std::vector<SourceFiber> read_fiber_source(
    const FiberSpec& spec, double max_spheres = std::numeric_limits<double>::infinity());

/// How many copies of the source the scene asks for (1 without copies), as a double: a lattice
/// of 1000^3 is counted, never allocated.
double copy_count(const CopiesSpec& copies);

/// The rigid motions of the source's copies: the identity alone without copies; lattice
/// offsets; or random copies placed off every sphere in `placed`, the planes (half-spaces),
/// rectangles (plates) and mesh walls of the scene. Random insertion that stops early is an error
/// naming the source, unless allow_fewer is set (then a note says how many were placed and why it
/// stopped). Appends what it did to `notes`. Throws SceneError.
std::vector<geometry::RigidTransform> copy_transforms(const Scene& scene, const FiberSpec& spec,
                                                      const std::vector<SourceFiber>& fibers,
                                                      const Particles& placed,
                                                      const std::vector<TriangleMesh>& mesh_walls,
                                                      std::vector<std::string>& notes);

/// The same for any rigid body of spheres (centres [m], radii [m]; used by random copies only):
/// `key` names the table in messages ("spheres[0]").
std::vector<geometry::RigidTransform> copy_transforms(
    const Scene& scene, const std::string& key, const CopiesSpec& copies,
    const std::vector<Vec3>& centres, const std::vector<double>& radii, const Particles& placed,
    const std::vector<TriangleMesh>& mesh_walls, std::vector<std::string>& notes);

}  // namespace fiberdem::app
