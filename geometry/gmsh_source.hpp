#pragma once
// Fiber centrelines from gmsh files (DESIGN.md §1), discretised into sphere chains while the
// file is open (one gmsh session per file):
//   - .geo: every 1D CAD entity of a group is a centreline piece, sampled on the curve itself
//     through gmsh::model::getValue over getParametrizationBounds (lines, circle arcs, splines,
//     B-splines, ellipses; built-in and OpenCASCADE kernels, any parameter range);
//   - .msh (2.2 and 4.1): the 1D line elements of a group (first to fifth order), each element
//     a piece interpolated through its nodes (Lagrange on gmsh's reference nodes).
// The pieces of a group are chained end to end where they touch (shared nodes or end points
// within 1e-8 of the model size); a closed loop becomes a ring. Three pieces at one point
// (branching) are an error that names the group and the point (the node for a mesh).

#include <filesystem>
#include <limits>
#include <string>
#include <vector>

#include "geometry/discretise.hpp"

namespace fiberdem::geometry {

/// Which curves to read and how to discretise them.
struct GmshGroupRequest {
    /// A 1D physical group, by name (or, for a group without a name, its tag as text). Empty:
    /// every 1D entity of the file, chained together.
    std::string name;
    double spacing = 0.0;  ///< s_0 [m] (after scaling) > 0
    Fit fit = Fit::spacing;
    /// Most spheres the request's curves may give together: over it, SphereCountError is
    /// thrown before a curve is discretised (its length from a coarse sampling / spacing).
    double max_spheres = std::numeric_limits<double>::infinity();
};

struct GmshFiber {
    SphereChain chain;
    std::size_t request = 0;  ///< index into the requests
    std::string label;        ///< for messages: helix.geo: group "helix": fiber 1 (curve 1)
};

/// Reads and discretises the fibers of each request, in request order and, within one, in
/// chain order (chains ordered by their smallest curve or element tag). `scale` multiplies all
/// coordinates before discretisation. Throws GeometryError (naming the file, the group, the
/// curve or node) for a missing, empty or unreadable file, a gmsh error, an unknown group
/// (listing the groups of the file), a group without curves, a branching, a degenerate curve,
/// and the discretisation errors (curve shorter than one spacing).
std::vector<GmshFiber> read_gmsh_fibers(const std::filesystem::path& file,
                                        const std::vector<GmshGroupRequest>& requests,
                                        double scale = 1.0);

/// True for the extensions read by gmsh: .geo, .msh (case-insensitive).
bool is_gmsh_file(const std::filesystem::path& file);

}  // namespace fiberdem::geometry
