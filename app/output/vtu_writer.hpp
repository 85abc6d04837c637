#pragma once
// VTK XML unstructured-grid (.vtu) writers for spheres, bonds and walls (DESIGN.md §6). Files are
// binary, inline (base64), zlib-compressed where zlib finds something (app/output/vtu_stream.hpp),
// with Float64 points and real arrays (so doubles round-trip exactly) and Int32 integer arrays.
// Each is replaced atomically (written to "<path>.tmp", then renamed), so a .vtu that exists is
// complete. No VTK type appears here: VTK stays inside the .cpp files.

#include <cstdint>
#include <filesystem>
#include <span>

#include "app/output/wall_mesh.hpp"
#include "lib/state/bonds.hpp"
#include "lib/state/particles.hpp"

namespace fiberdem::app {

/// The arrays of a particles file, one entry per sphere: views of the engine's arrays or of a
/// copy (the output thread's, app/output/output_thread.hpp).
struct SphereArrays {
    std::span<const Vec3> position, velocity, angular_velocity, force, torque;
    std::span<const Quat> orientation;
    std::span<const double> radius, mass;
    std::span<const std::int32_t> fiber_id;
    std::span<const std::uint8_t> fixed;
};

/// Views of `particles` and `ft`.
SphereArrays sphere_arrays(const Particles& particles, const ForceTorque& ft);

/// Writes one VTK_VERTEX per sphere, at its centre x [m]. Point data, one tuple per sphere:
/// `id` (int, the sphere index), `fiber_id` (int), `radius` [m], `mass` [kg], `fixed` (uint8, 1 if
/// held), `velocity` [m/s] (3), `angular_velocity` [rad/s] (3, world frame), `force` [N] (3),
/// `torque` [N m] (3, world frame), `orientation` (4: w, x, y, z of world_from_body).
/// Throws std::runtime_error naming `path` if an array of `particles` or `ft` has the wrong length
/// or the file cannot be written.
void write_particles_vtu(const std::filesystem::path& path, const Particles& particles,
                         const ForceTorque& ft);
/// As above, from views (their lengths are checked as the arrays' are above).
void write_particles_vtu(const std::filesystem::path& path, const SphereArrays& spheres);

/// Writes the bond network: the points are all sphere centres x [m] (so point id = sphere id) and
/// there is one VTK_LINE (i, j) per bond listed in `observables.bond`, in that order. Cell data:
/// `bond_id` (int, index into `bonds`), `normal_force` [N], `shear_force` [N] (magnitude),
/// `bending_moment` [N m] (magnitude), `twist_moment` [N m], `strain` ((s - s_0)/s_0, 1),
/// `energy` [J]. With no bond listed the file holds one polygon of no points instead, with
/// `bond_id` -1 and NaN values (meshio 5.0 reads no file without cells).
/// Throws std::runtime_error naming `path` if the observables' arrays differ in
/// length, a listed bond is out of range or broken, or the file cannot be written.
void write_bonds_vtu(const std::filesystem::path& path, const Particles& particles,
                     const Bonds& bonds, const BondObservables& observables);
/// As above, with the points from `position` [m] (one per sphere).
void write_bonds_vtu(const std::filesystem::path& path, std::span<const Vec3> position,
                     const Bonds& bonds, const BondObservables& observables);

/// Writes the wall triangles (VTK_TRIANGLE) with cell data `wall_id` (int). Vertices in [m].
/// Throws std::runtime_error naming `path` if `wall_id` and `triangles` differ in length, a vertex
/// index is out of range, or the file cannot be written.
void write_walls_vtu(const std::filesystem::path& path, const WallMesh& walls);

}  // namespace fiberdem::app
