#pragma once
// Plain curve files (DESIGN.md §1):
//   - text polylines: "x y z" per line [m]; a blank line or a line starting with '#' ends a fiber;
//   - CSV with a header naming the columns fiber,x,y,z and optionally vx,vy,vz [m/s]
//     (one row per vertex, in order; a new fiber value starts a new fiber).

#include <filesystem>
#include <vector>

#include "geometry/centreline.hpp"

namespace fiberdem::geometry {

/// Reads every fiber of a curve file. The format is chosen by the extension (.csv = CSV, any
/// other = text). Throws GeometryError naming file and line for a missing or unreadable file,
/// a non-numeric or non-finite value, a wrong column count, or a fiber with fewer than two
/// distinct points.
std::vector<Centreline> read_curve_file(const std::filesystem::path& file);

}  // namespace fiberdem::geometry
