#pragma once
// A fiber centreline as read from a source (curve file, later gmsh), before discretisation.

#include <stdexcept>
#include <string>
#include <vector>

#include "lib/math.hpp"

namespace fiberdem::geometry {

/// A geometry input problem; the message names the file, line or entity, and what is valid.
struct GeometryError : std::runtime_error {
    using std::runtime_error::runtime_error;
};

/// Curves that would give more spheres than the caller allows, found before discretising them.
struct SphereCountError : GeometryError {
    SphereCountError(const std::string& message, double spheres)
        : GeometryError(message), spheres(spheres) {}
    double spheres;  ///< the estimated sphere count (an upper bound: length / spacing + 1 each)
};

/// The error for a curve that holds too few spheres at spacing s_0: shorter than one spacing,
/// folding back within one, or a ring of fewer than three (n_centres: the spheres it held).
GeometryError too_short_error(const std::string& label, double L, double s_0, bool closed,
                              std::size_t n_centres);

/// Fit by length: the number m of equal chords that changes the spacing least, after a walk at
/// s_0 placed `walked` centres, the last `remainder` [m] short of the curve's end (the remainder
/// rounds to a whole chord). Throws too_short_error when m chords give fewer centres than the
/// curve needs (2 open, 3 closed).
std::size_t length_fit_chords(const std::string& label, double L, double s_0, bool closed,
                              std::size_t walked, double remainder);

struct Centreline {
    std::vector<Vec3> points;      ///< polyline vertices [m], consecutive duplicates removed
    std::vector<Vec3> velocities;  ///< empty, or the initial velocity at each vertex [m/s]
    /// Empty, or the initial angular velocity at each vertex [rad/s] (world frame).
    std::vector<Vec3> angular_velocities;
    std::vector<double> radii;           ///< empty, or the sphere radius at each vertex [m], > 0
    std::vector<std::string> materials;  ///< empty, or a material name at each vertex
    std::vector<std::size_t> lines;      ///< empty, or the file line of each vertex (messages)
    bool closed = false;                 ///< a ring: last sphere bonds to the first
    std::string label;  ///< where it came from, for messages: "fibers.csv: fiber 3"

    /// Length along the polyline [m] (including the closing segment of a ring).
    double length() const;
};

}  // namespace fiberdem::geometry
