#pragma once
// The validated, typed description of a run (DESIGN.md §1), parsed from a TOML scene file.
// Every unit-bearing value has been checked here; lib/ receives plain values.

#include <array>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "geometry/discretise.hpp"
#include "geometry/placement.hpp"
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
    /// [s] between checkpoints; 0 = one only at the end and when a signal stops the run
    double checkpoint_interval = 0.0;
};

/// Fiber properties of one 1D physical group of a gmsh source; the source's values unless the
/// group's table overrides them.
struct FiberGroupSpec {
    std::string name;                       ///< physical group name (or tag); empty = every curve
    std::string key;                        ///< "fibers[0].groups.thick", for messages
    int material = 0;                       ///< index into Scene::materials
    double radius = 0.0;                    ///< [m]
    double spacing = 0.0;                   ///< s_0 [m]
    double max_distance_bond = 0.0;         ///< maxDistanceBond [m]
    double max_distance_bond_factor = 0.0;  ///< > 0: maxDistanceBond = this x each rest length
    bool keep_original_shape = false;       ///< on: rest shape = inserted shape; off: straight
    geometry::Fit fit = geometry::Fit::spacing;
};

/// Copies of a fiber source: on a lattice, or at random positions and orientations.
struct CopiesSpec {
    enum class Kind { none, lattice, random };
    Kind kind = Kind::none;
    std::array<int, 3> lattice{1, 1, 1};  ///< copies along x, y, z
    Vec3 step = Vec3::Zero();             ///< lattice step along x, y, z [m]
    std::size_t count = 0;                ///< random copies
    std::uint64_t seed = 1;
    std::size_t max_attempts = 1000;  ///< tries per copy
    bool allow_fewer = false;         ///< keep the copies placed when not all fit (a note)
    Vec3 box_lo = Vec3::Zero(), box_hi = Vec3::Zero();  ///< region: a box [m] ...
    std::filesystem::path mesh;                         ///< ... or inside a closed mesh
};

struct FiberSpec {
    std::filesystem::path file;  ///< curve or gmsh file, resolved against the scene's folder
    std::string key;             ///< "fibers[2]", for messages
    /// A curve file's fiber properties; for a gmsh file the defaults of its groups (radius and
    /// spacing 0, material 0 when [fibers.groups.NAME] tables give them instead).
    double radius = 0.0;                    ///< [m]
    double spacing = 0.0;                   ///< s_0 [m]; 0 with touching
    bool touching = false;                  ///< spacing = "touching": chords r_k + r_{k+1}
    double max_distance_bond = 0.0;         ///< maxDistanceBond [m]
    double max_distance_bond_factor = 0.0;  ///< > 0: maxDistanceBond = this x each rest length
    int material = 0;                       ///< index into Scene::materials
    bool keep_original_shape = false;       ///< on: rest shape = inserted shape; off: straight
    geometry::Fit fit = geometry::Fit::spacing;
    int fixed_first = 0;  ///< clamp the first k spheres of every fiber of this source
    int fixed_last = 0;   ///< clamp the last k spheres
    /// The clamped ends' motion: velocity [m/s] and angular velocity about each fiber's clamped
    /// group's centre [rad/s] (zero: at rest).
    Vec3 fixed_first_velocity = Vec3::Zero(), fixed_last_velocity = Vec3::Zero();
    Vec3 fixed_first_angular_velocity = Vec3::Zero(), fixed_last_angular_velocity = Vec3::Zero();
    Vec3 velocity = Vec3::Zero();  ///< initial velocity added to every sphere [m/s]
    /// gmsh file: the groups read, each with its properties (one group with an empty name
    /// when the scene names none: every curve). Empty for a curve file.
    std::vector<FiberGroupSpec> groups;
    geometry::Placement placement;  ///< scale, rotate, translate (in that order)
    CopiesSpec copies;
};

/// A [[spheres]] source: loose spheres (fiber_id -1) from a sphere file, with copies.
struct SphereSpec {
    std::filesystem::path file;    ///< sphere file (CSV), resolved against the scene's folder
    std::string key;               ///< "spheres[0]", for messages
    int material = 0;              ///< default index into Scene::materials
    std::optional<double> radius;  ///< default radius [m]; needed unless the file gives radii
    CopiesSpec copies;
};

struct WallSpec {
    enum class Type { plane, mesh, rectangle };
    std::string key;  ///< "walls[0]"
    Type type = Type::plane;
    Vec3 point = Vec3::Zero();          ///< plane: a point on the plane; rectangle: its centre [m]
    Vec3 normal{0, 0, 1};               ///< plane, rectangle: unit normal, into the domain
    int material = 0;                   ///< index into Scene::materials
    std::filesystem::path file;         ///< mesh: .stl, .msh or .geo, resolved like fibers.file
    std::vector<std::string> groups;    ///< mesh: 2D physical groups read (empty: all)
    geometry::Placement placement;      ///< mesh: scale, rotate, translate
    bool flip_normals = false;          ///< mesh: reverse the normals after orientation
    Vec3 axis = Vec3::Zero();           ///< rectangle: unit in-plane direction of half_size[0]
    double half_u = 0.0, half_v = 0.0;  ///< rectangle: half sizes along axis, normal x axis [m]
    Vec3 velocity = Vec3::Zero();       ///< prescribed velocity [m/s]
    Vec3 angular_velocity = Vec3::Zero();  ///< prescribed angular velocity [rad/s]
    std::optional<Vec3> rotation_centre;   ///< [m]; default: point/centre, a mesh's box centre
};

/// The [contacts] table: sphere–sphere contacts and the neighbour search.
struct ContactsSpec {
    enum class Mode { automatic, on, off };
    Mode sphere_sphere = Mode::automatic;  ///< build the sphere–sphere term (auto: when needed)
    std::optional<double> skin;            ///< Verlet skin [m]; default: 0.5 x largest radius
};

struct Scene {
    std::filesystem::path file;  ///< the scene file itself
    SimulationSpec simulation;
    std::vector<MaterialSpec> materials;
    std::vector<FiberSpec> fibers;
    std::vector<SphereSpec> spheres;
    std::vector<WallSpec> walls;
    ContactsSpec contacts;
};

/// Parses and validates a scene file. Throws SceneError on any problem (unknown key with the
/// list of valid ones, wrong type, value out of range with its valid range, missing key).
Scene load_scene(const std::filesystem::path& file);

/// The keys the parser accepts in each table a user writes, by the table's name as docs/scene.md
/// writes it ("simulation", "materials.NAME", "fibers", "walls", "contacts"), and the keys of
/// random copies ("copies"); a test checks that docs/scene.md lists exactly these.
std::vector<std::pair<std::string, std::vector<std::string>>> scene_keys();

}  // namespace fiberdem::app
