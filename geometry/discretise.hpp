#pragma once
// Discretisation of a centreline into a chain of sphere centres with chord spacing s_0.

#include <string>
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
    std::vector<Vec3> angular_velocities;  ///< per centre [rad/s], as velocities
    std::vector<double> radii;             ///< per centre [m], interpolated; empty: the source's
    std::vector<std::string> materials;    ///< per centre: the nearest vertex's; empty: none
    std::vector<std::size_t> lines;        ///< per centre: the nearest vertex's file line
    std::vector<Quat> frames;  ///< rotation-minimising frames, world_from_body, body x = tangent
    bool closed = false;
    double spacing = 0.0;         ///< the chord spacing used [m]
    double dropped_length = 0.0;  ///< curve length left beyond the last centre [m]
};

/// Walks along the polyline and places each next centre where the sphere of radius s_0 around
/// the previous one first cuts the curve, so every chord is s_0 (to round-off). Throws
/// GeometryError when the curve is shorter than one spacing.
///
/// s_0 [m] > 0. The first centre is the first vertex. A vertex within 1e-9 s_0 of the cutting
/// sphere is taken as the cut, so a polyline whose vertices are already s_0 apart gives exactly
/// its vertices (that chord is then s_0 to 1e-9; all others to round-off).
/// - Fit::spacing: dropped_length = arc length [m] from the last centre to the curve end (for a
///   ring: back to its first vertex; the closing chord, last to first centre, is then shorter
///   than s_0, possibly much shorter, so rings normally want Fit::length).
/// - Fit::length: the remainder is rounded to a whole number of chords m (stretch or squeeze,
///   whichever is nearer s_0) and the spacing solved so that the m-th centre is the curve end
///   (last centre = last vertex exactly) or, for a ring, the first centre again (closing chord
///   = spacing to 1e-10 relative). dropped_length = 0. Refused if no such spacing exists.
/// A ring needs three centres. Velocities, angular velocities and radii are linear along each
/// segment (so linear in arc length); a centre takes the material and the line of the vertex
/// nearest to it in arc length (the earlier one at a tie).
SphereChain discretise(const Centreline& curve, double s_0, Fit fit = Fit::spacing);

/// spacing = "touching": consecutive centres exactly r_k + r_{k+1} apart (chord, to
/// round-off), r the radius at each centre, linear in arc length between the vertices' radii
/// (curve.radii), or `radius` [m] everywhere without them. The first centre is the first
/// vertex; the walk stops where the next sphere would leave the curve (dropped_length: the rest,
/// spacing: the mean chord). Open curves only. As in discretise, a vertex within 1e-9 of its
/// touching distance is taken as the next centre. Throws GeometryError naming the file line and
/// the radius: a radius that changes along a segment by more than the segment's length (a
/// sphere would swallow its neighbour); a chain of fewer than two spheres; two spheres that are
/// not neighbours and overlap (the curve bends too sharply for the radius).
SphereChain discretise_touching(const Centreline& curve, double radius);

/// Rotation-minimising (double reflection) frames along a chain of centres: body x is the
/// chord tangent (central difference inside, one-sided at open ends).
///
/// centres [m]; a closed chain (>= 3 centres) wraps its tangents around. The first frame has
/// body y = e x T_0, e the world axis least aligned with T_0 (ties go to z): the identity for
/// a chain along world x, body z = world z for a chain in the xy plane. Frames then follow by
/// the double reflection method (Wang, Juettler, Zheng, Liu 2008), so a straight chain has
/// one frame and a planar chain keeps the plane normal fixed in the body. Around a ring the
/// last frame is not twisted to match the first. Returns world_from_body, unit quaternions.
std::vector<Quat> rotation_minimising_frames(const std::vector<Vec3>& centres, bool closed);

}  // namespace fiberdem::geometry
