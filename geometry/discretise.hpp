#pragma once
// Discretisation of a centreline into a chain of sphere centres with chord spacing s_0.

#include <vector>

#include "geometry/centreline.hpp"

namespace fiberdem::geometry {

enum class Fit {
    spacing,  ///< consecutive centres exactly s_0 apart; the remainder at the end is dropped
    length,   ///< the chain spans the whole curve; spacing adjusted to fit
};

struct SphereChain {
    std::vector<Vec3> centres;     ///< sphere centres [m]
    std::vector<Vec3> velocities;  ///< per centre [m/s], interpolated; empty if the curve has none
    std::vector<Quat> frames;      ///< rotation-minimising frames, world_from_body, body x = tangent
    bool closed = false;
    double spacing = 0.0;         ///< the chord spacing used [m]
    double dropped_length = 0.0;  ///< curve length left beyond the last centre [m]
};

/// Walks along the polyline and places each next centre where the sphere of radius s_0 around
/// the previous one first cuts the curve, so every chord is s_0 (to round-off). Throws
/// GeometryError when the curve is shorter than one spacing.
SphereChain discretise(const Centreline& curve, double s_0, Fit fit = Fit::spacing);

/// Rotation-minimising (double reflection) frames along a chain of centres: body x is the
/// chord tangent (central difference inside, one-sided at open ends).
std::vector<Quat> rotation_minimising_frames(const std::vector<Vec3>& centres, bool closed);

}  // namespace fiberdem::geometry
