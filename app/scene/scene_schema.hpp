#pragma once
// The scene schema (DESIGN.md §1, §8): the keys of each table, in the documented order (the
// order messages list them), and one reader per group of tables. The TOML keys keep the
// LIGGGHTS names where LIGGGHTS has them. The key reference for users is docs/scene.md; a test
// checks that it lists exactly these keys (scene_keys()).

#include <toml++/toml.h>

#include <array>
#include <string>
#include <string_view>
#include <vector>

#include "app/scene.hpp"
#include "app/scene/toml_reader.hpp"

namespace fiberdem::app::schema {

inline constexpr auto root_tables = std::to_array<std::string_view>(
    {"simulation", "materials", "fibers", "spheres", "walls", "contacts"});
inline constexpr auto contacts_keys = std::to_array<std::string_view>({"sphere_sphere", "skin"});
inline constexpr auto simulation_keys =
    std::to_array<std::string_view>({"duration", "dt", "dt_safety", "output_interval", "gravity",
                                     "bending", "viscous_damping", "checkpoint_interval"});
inline constexpr auto material_keys = std::to_array<std::string_view>(
    {"density", "fiberStiffnessYM", "fiberPoissonsRatio", "fiberNormalDampingRatio",
     "fiberTangentialDampingRatio", "youngsModulus", "poissonsRatio", "coefficientRestitution",
     "coefficientFriction", "fiberTensileStrength", "fiberShearStrength", "fiberYieldStress",
     "cohesionEnergyDensity"});
inline constexpr auto fiber_keys = std::to_array<std::string_view>({"file",
                                                                    "material",
                                                                    "radius",
                                                                    "spacing",
                                                                    "maxDistanceBond",
                                                                    "maxDistanceBondFactor",
                                                                    "keep_original_shape",
                                                                    "fit",
                                                                    "fixed_first",
                                                                    "fixed_last",
                                                                    "velocity",
                                                                    "groups",
                                                                    "scale",
                                                                    "rotate",
                                                                    "translate",
                                                                    "copies",
                                                                    "fixed_first_velocity",
                                                                    "fixed_last_velocity",
                                                                    "fixed_first_angular_velocity",
                                                                    "fixed_last_angular_velocity"});
/// Keys of a [[spheres]] table: loose spheres from a sphere file.
inline constexpr auto sphere_keys =
    std::to_array<std::string_view>({"file", "material", "radius", "copies"});
/// Keys of a [fibers.groups.NAME] table: the fiber properties a physical group may override.
inline constexpr auto group_keys = std::to_array<std::string_view>(
    {"material", "radius", "spacing", "maxDistanceBond", "keep_original_shape", "fit"});
inline constexpr auto rotate_keys =
    std::to_array<std::string_view>({"axis", "angle", "euler", "sequence"});
inline constexpr auto lattice_keys = std::to_array<std::string_view>({"lattice", "step"});
inline constexpr auto random_keys = std::to_array<std::string_view>(
    {"random", "box", "mesh", "seed", "max_attempts", "allow_fewer"});
inline constexpr auto wall_keys = std::to_array<std::string_view>(
    {"type", "point", "normal", "material", "file", "groups", "scale", "rotate", "translate",
     "flip_normals", "centre", "axis", "half_size", "velocity", "angular_velocity",
     "rotation_centre"});
inline constexpr auto plane_wall_keys = std::to_array<std::string_view>(
    {"type", "point", "normal", "material", "velocity", "angular_velocity", "rotation_centre"});
inline constexpr auto mesh_wall_keys = std::to_array<std::string_view>(
    {"type", "file", "material", "groups", "scale", "rotate", "translate", "flip_normals",
     "velocity", "angular_velocity", "rotation_centre"});
inline constexpr auto rectangle_wall_keys =
    std::to_array<std::string_view>({"type", "centre", "normal", "axis", "half_size", "material",
                                     "velocity", "angular_velocity", "rotation_centre"});

// -- scene_schema.cpp (with load_scene and the root table) ---------------------------------------
SimulationSpec read_simulation(const TomlReader& in, const toml::table& t);
ContactsSpec read_contacts(const TomlReader& in, const toml::table& t);

// -- material_schema.cpp ------------------------------------------------------------------------
/// The [materials.NAME] tables of the root, in their order in the file.
std::vector<MaterialSpec> read_materials(const TomlReader& in, const toml::table& root);
/// Index into `materials` of the one named by the `material` key of `t` (required).
int material_index(const TomlReader& in, const std::vector<MaterialSpec>& materials,
                   const toml::table& t, const std::string& path);

// -- placement_schema.cpp -----------------------------------------------------------------------
/// scale, rotate, translate of a fiber source or a mesh wall.
geometry::Placement read_placement(const TomlReader& in, const toml::table& t,
                                   const std::string& path);
/// The copies = { ... } of a fiber source (Kind::none when absent).
CopiesSpec read_copies(const TomlReader& in, const toml::table& t, const std::string& path);

// -- fiber_schema.cpp ---------------------------------------------------------------------------
FiberSpec read_fiber(const TomlReader& in, const std::vector<MaterialSpec>& materials,
                     const toml::table& t, const std::string& path);

// -- sphere_schema.cpp -------------------------------------------------------------------------
SphereSpec read_spheres(const TomlReader& in, const std::vector<MaterialSpec>& materials,
                        const toml::table& t, const std::string& path);

// -- wall_schema.cpp ----------------------------------------------------------------------------
WallSpec read_wall(const TomlReader& in, const std::vector<MaterialSpec>& materials,
                   const toml::table& t, const std::string& path);

}  // namespace fiberdem::app::schema
