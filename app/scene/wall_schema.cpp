// [[walls]] tables: infinite planes, rectangles (two-sided plates) and triangle meshes from a
// file, each with an optional prescribed motion (docs/contact_model.md).

#include <algorithm>
#include <array>
#include <cmath>
#include <string>

#include "app/scene/scene_schema.hpp"

namespace fiberdem::app::schema {
namespace {

/// Keys valid for walls but not for this wall type.
void check_type_keys(const TomlReader& in, const toml::table& t, const std::string& path,
                     KeyList valid, std::string_view type) {
    for (const auto& [key, value] : t) {
        if (std::find(valid.begin(), valid.end(), key.str()) != valid.end()) continue;
        in.fail(join_key(path, key.str()), "not a key of type = \"" + std::string(type) +
                                               "\" walls; valid keys: " + join(valid));
    }
}

/// velocity, angular_velocity, rotation_centre: the prescribed motion of any wall.
void read_motion(const TomlReader& in, const toml::table& t, const std::string& path, WallSpec& w) {
    w.velocity = in.vec3(t, path, "velocity", "m/s").value_or(Vec3::Zero());
    w.angular_velocity = in.vec3(t, path, "angular_velocity", "rad/s").value_or(Vec3::Zero());
    w.rotation_centre = in.vec3(t, path, "rotation_centre", "m");
}

/// The two half sizes of a rectangle [m].
std::array<double, 2> read_half_size(const TomlReader& in, const toml::table& t,
                                     const std::string& path) {
    const toml::node* h = t.get("half_size");
    const std::string expected = "must be an array of 2 numbers > 0 [m]";
    if (h == nullptr) in.fail_missing(path + ".half_size", "an array of 2 numbers > 0 [m]");
    const auto* a = h->as_array();
    if (a == nullptr || a->size() != 2) in.fail_value(path + ".half_size", *h, expected);
    std::array<double, 2> half{0.0, 0.0};
    for (std::size_t k = 0; k < 2; ++k) {
        const toml::node& e = *a->get(k);
        if (const auto* i = e.as_integer()) {
            half[k] = static_cast<double>(i->get());
        } else if (const auto* f = e.as_floating_point()) {
            half[k] = f->get();
        } else {
            in.fail_value(path + ".half_size", *h, expected);
        }
        if (!std::isfinite(half[k]) || !(half[k] > 0.0)) {
            in.fail_value(path + ".half_size", *h, expected);
        }
    }
    return half;
}

/// type = "rectangle": a bounded plane (a two-sided plate) with centre, normal, the in-plane
/// axis of its first half size, and the two half sizes.
WallSpec read_rectangle_wall(const TomlReader& in, const std::vector<MaterialSpec>& materials,
                             const toml::table& t, const std::string& path, WallSpec w) {
    check_type_keys(in, t, path, rectangle_wall_keys, "rectangle");
    w.type = WallSpec::Type::rectangle;
    w.point = in.required_vec3(t, path, "centre", "m");
    w.normal = in.unit_vec3(t, path, "normal");
    // Default axis: the world axis most nearly in the plane, projected onto it.
    Vec3 axis = Vec3::Zero();
    if (t.get("axis") != nullptr) {
        axis = in.unit_vec3(t, path, "axis");
    } else {
        Eigen::Index k = 0;
        w.normal.cwiseAbs().minCoeff(&k);
        axis = Vec3::Unit(k);
    }
    axis -= axis.dot(w.normal) * w.normal;
    if (axis.norm() < 1e-6) {
        in.fail_value(path + ".axis", *t.get("axis"),
                      "must not be parallel to the normal (it gives the direction of "
                      "half_size[0] in the plane)");
    }
    w.axis = axis.normalized();
    const auto half = read_half_size(in, t, path);
    w.half_u = half[0];
    w.half_v = half[1];
    w.material = material_index(in, materials, t, path);
    return w;
}

/// type = "mesh": a triangle mesh from a file, placed like a fiber source.
WallSpec read_mesh_wall(const TomlReader& in, const std::vector<MaterialSpec>& materials,
                        const toml::table& t, const std::string& path, WallSpec w) {
    check_type_keys(in, t, path, mesh_wall_keys, "mesh");
    w.type = WallSpec::Type::mesh;
    w.file = in.existing_file(t, path, "file", "a path to a mesh file (.stl, .msh, .geo)");
    w.material = material_index(in, materials, t, path);
    if (const toml::node* g = t.get("groups")) {
        const auto* a = g->as_array();
        const std::string expected = "must be an array of 2D physical group names (strings)";
        if (a == nullptr || a->empty()) in.fail_value(path + ".groups", *g, expected);
        for (std::size_t k = 0; k < a->size(); ++k) {
            const auto* name = a->get(k)->as_string();
            if (name == nullptr || name->get().empty()) {
                in.fail_value(path + ".groups", *g, expected);
            }
            w.groups.push_back(name->get());
        }
    }
    w.placement = read_placement(in, t, path);
    w.flip_normals = in.on_off(t, path, "flip_normals").value_or(false);
    return w;
}

}  // namespace

WallSpec read_wall(const TomlReader& in, const std::vector<MaterialSpec>& materials,
                   const toml::table& t, const std::string& path) {
    in.check_keys(t, path, wall_keys);
    WallSpec w;
    w.key = path;
    constexpr std::array<std::string_view, 3> types{"plane", "mesh", "rectangle"};
    const auto type = in.choice(t, path, "type", types);
    if (!type) in.fail_missing(path + ".type", "one of \"plane\", \"mesh\", \"rectangle\"");
    read_motion(in, t, path, w);
    if (*type == 1) return read_mesh_wall(in, materials, t, path, w);
    if (*type == 2) return read_rectangle_wall(in, materials, t, path, w);
    check_type_keys(in, t, path, plane_wall_keys, "plane");
    w.point = in.required_vec3(t, path, "point", "m");
    w.normal = in.unit_vec3(t, path, "normal");
    w.material = material_index(in, materials, t, path);
    return w;
}

}  // namespace fiberdem::app::schema
