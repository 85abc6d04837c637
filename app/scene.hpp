#pragma once
// The validated, typed description of a run (DESIGN.md §1), parsed from a TOML scene file.
// Every unit-bearing value has been checked here; lib/ receives plain values.

#include <filesystem>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "geometry/discretise.hpp"
#include "lib/bond/bond_coefficients.hpp"
#include "lib/contact/contact_material.hpp"
#include "lib/math.hpp"

namespace fiberdem::app {

/// A scene problem: the message names the file, the key, the value and what is valid.
struct SceneError : std::runtime_error {
    using std::runtime_error::runtime_error;
};

struct MaterialSpec {
    std::string name;
    double density = 0.0;       ///< [kg/m^3]
    FiberMaterial fiber{};      ///< fiberStiffnessYM [Pa], fiberPoissonsRatio, damping ratios
    ContactMaterial contact{};  ///< youngsModulus [Pa], poissonsRatio, restitution, friction
};

struct SimulationSpec {
    double duration = 0.0;          ///< [s]
    std::optional<double> dt;       ///< [s]; empty = "auto"
    double dt_safety = 0.5;         ///< fraction of the critical step used by dt = auto
    double output_interval = 0.0;   ///< [s]; 0 = only the first and last state
    Vec3 gravity{0.0, 0.0, -9.81};  ///< [m/s^2]
    bool bending = true;            ///< bond bending/twisting resistance (off = seed model)
    double viscous_damping = 0.0;   ///< background drag c [1/s]: F = -c m v, T = -c I omega
};

struct FiberSpec {
    std::filesystem::path file;        ///< curve file, resolved against the scene's folder
    std::string key;                   ///< "fibers[2]", for messages
    double radius = 0.0;               ///< [m]
    double spacing = 0.0;              ///< s_0 [m]
    double max_distance_bond = 0.0;    ///< maxDistanceBond [m]
    int material = 0;                  ///< index into Scene::materials
    bool keep_original_shape = false;  ///< on: rest shape = inserted shape; off: straight
    geometry::Fit fit = geometry::Fit::spacing;
    int fixed_first = 0;           ///< clamp the first k spheres of every fiber of this source
    int fixed_last = 0;            ///< clamp the last k spheres
    Vec3 velocity = Vec3::Zero();  ///< initial velocity added to every sphere [m/s]
};

struct WallSpec {
    std::string key;            ///< "walls[0]"
    Vec3 point = Vec3::Zero();  ///< a point on the plane [m]
    Vec3 normal{0, 0, 1};       ///< unit normal, pointing into the domain
    int material = 0;           ///< index into Scene::materials
};

struct Scene {
    std::filesystem::path file;  ///< the scene file itself
    SimulationSpec simulation;
    std::vector<MaterialSpec> materials;
    std::vector<FiberSpec> fibers;
    std::vector<WallSpec> walls;
};

/// Parses and validates a scene file. Throws SceneError on any problem (unknown key with the
/// list of valid ones, wrong type, value out of range with its valid range, missing key).
Scene load_scene(const std::filesystem::path& file);

}  // namespace fiberdem::app
