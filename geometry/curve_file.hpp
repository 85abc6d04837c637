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
///
/// Details: text values may be separated by blanks and/or commas, and a run of separator lines
/// gives no empty fibers. In CSV, column names are case-insensitive, columns may come in any
/// order, other columns are ignored, blank and '#' lines are skipped, and a fiber whose rows
/// are not consecutive is an error. Consecutive exactly equal points are merged (the first
/// one's velocity is kept). Velocities come only from CSV. Labels read
/// "<file as given>: fiber <n> (line <first line>)", n the 1-based ordinal (text) or the fiber
/// value (CSV). Curve files give open fibers only (closed = false).
std::vector<Centreline> read_curve_file(const std::filesystem::path& file);

}  // namespace fiberdem::geometry
