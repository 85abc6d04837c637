#pragma once
// Plain curve files (DESIGN.md §1):
//   - text polylines: "x y z" per line [m]; a blank line or a line starting with '#' ends a fiber;
//   - CSV with a header naming the columns fiber,x,y,z and optionally vx,vy,vz [m/s],
//     wx,wy,wz [rad/s], radius [m] and material (one row per vertex, in order; a new fiber
//     value starts a new fiber);
//   - sphere files: CSV with x,y,z and the same optional columns, one loose sphere a row.

#include <filesystem>
#include <optional>
#include <string>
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
/// one's values are kept). Velocities, angular velocities, radii and materials come only from
/// CSV; a radius must be positive and a material value non-empty. Labels read
/// "<file as given>: fiber <n> (line <first line>)", n the 1-based ordinal (text) or the fiber
/// value (CSV). Curve files give open fibers only (closed = false).
std::vector<Centreline> read_curve_file(const std::filesystem::path& file);

/// One row of a sphere file.
struct LooseSphere {
    Vec3 x = Vec3::Zero();         ///< centre [m]
    Vec3 v = Vec3::Zero();         ///< initial velocity [m/s] (0 without the columns)
    Vec3 omega = Vec3::Zero();     ///< initial angular velocity [rad/s] (0 without the columns)
    std::optional<double> radius;  ///< [m], > 0; empty: the source's default
    std::optional<std::string> material;  ///< empty: the source's default
    std::size_t line = 0;                 ///< the file line, for messages
};

/// Reads a sphere file: CSV with a header naming x,y,z and optionally vx,vy,vz, wx,wy,wz,
/// radius and material, one sphere a row, with the rules of curve CSV files (no fiber column;
/// a fiber column is ignored like any other). Throws GeometryError naming file and line.
std::vector<LooseSphere> read_sphere_file(const std::filesystem::path& file);

}  // namespace fiberdem::geometry
