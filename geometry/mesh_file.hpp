#pragma once
// Wall meshes from files (DESIGN.md §4, §6): STL (ASCII or binary) and gmsh 2D elements (.msh,
// or a .geo meshed in 2D here), with consistent normals by the convention of
// lib/wall/triangle_mesh.hpp: (v1 - v0) x (v2 - v0) points into the domain.

#include <filesystem>
#include <string>
#include <vector>

#include "lib/wall/triangle_mesh.hpp"

namespace fiberdem::geometry {

/// What orient_triangles did.
struct OrientationReport {
    int components = 0;         ///< edge-connected pieces of the surface
    int closed_components = 0;  ///< of which closed (every edge shared by exactly two triangles)
    int flipped = 0;            ///< triangles whose winding was reversed
};

/// Reads a triangle mesh: .stl (ASCII or binary, told apart by the size of the file), .msh
/// (triangles and quadrangles of any order, by their corner nodes; quadrangles split in two),
/// .geo (meshed in 2D with the file's own mesh settings). `groups` names 2D physical groups to
/// read (a gmsh file only); empty reads every 2D entity. Vertices closer than 1e-9 of the mesh
/// size are merged, zero-area triangles dropped, and the triangles oriented by
/// orient_triangles. Throws GeometryError naming the file for a missing, empty or unreadable
/// file, a malformed STL, an unknown group (listing the file's groups), no triangles, or a
/// non-orientable surface.
TriangleMesh read_triangle_mesh(const std::filesystem::path& file,
                                const std::vector<std::string>& groups = {},
                                OrientationReport* report = nullptr);

/// Makes the winding consistent across every edge shared by two triangles, then:
/// - a closed component gets its normals pointing into the domain, which is inside it when it
///   is nested in an even number of other closed components (a container: normals inwards)
///   and outside it when nested in an odd number (an obstacle inside a container: outwards);
/// - an open component keeps the winding of the majority of its triangles as given.
/// Edges shared by three or more triangles do not propagate the orientation. Throws
/// GeometryError (with `label`) for a non-orientable component (a Moebius strip).
OrientationReport orient_triangles(TriangleMesh& mesh, const std::string& label);

/// Reverses every triangle (normals point the other way).
void flip_normals(TriangleMesh& mesh);

/// Signed volume [m^3] of the mesh: positive when a closed mesh's normals point outwards.
double signed_volume(const TriangleMesh& mesh);

}  // namespace fiberdem::geometry
