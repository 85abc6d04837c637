// Where a fiber source or a mesh wall goes: scale, rotate, translate, and a fiber source's
// copies on a lattice or at random (docs/scene.md, [[fibers]] copies).

#include <cstdint>
#include <string>

#include "app/scene/scene_schema.hpp"
#include "geometry/placement.hpp"

namespace fiberdem::app::schema {
namespace {

/// rotate = { axis = [x, y, z], angle = rad } or { euler = [a, b, c], sequence = "ZYX" }.
Quat read_rotation(const TomlReader& in, const toml::table& t, const std::string& path) {
    const toml::node* n = t.get("rotate");
    if (n == nullptr) return Quat::Identity();
    const std::string key = path + ".rotate";
    const toml::table& r = in.table_of(*n, key,
                                       "rotate = { axis = [x, y, z], angle = rad } or "
                                       "{ euler = [a, b, c], sequence = \"ZYX\" }");
    in.check_keys(r, key, rotate_keys);
    const bool axis_angle = r.contains("axis") || r.contains("angle");
    const bool euler = r.contains("euler") || r.contains("sequence");
    if (axis_angle == euler) {
        in.fail(key, "give either axis and angle [rad], or euler [rad] (and sequence)");
    }
    if (axis_angle) {
        const Vec3 axis = in.required_vec3(r, key, "axis", "");
        if (!(axis.norm() > 0.0)) {
            in.fail_value(key + ".axis", *r.get("axis"), "must be a nonzero vector");
        }
        const double angle = in.required_number(r, key, "angle", Range{}, "rad");
        return geometry::rotation_axis_angle(axis, angle);
    }
    const Vec3 angles = in.required_vec3(r, key, "euler", "rad");
    const std::string sequence =
        in.text(r, key, "sequence", "a sequence of three axes such as \"ZYX\"").value_or("ZYX");
    const auto q = geometry::rotation_euler(sequence, angles);
    if (!q) {
        in.fail_value(key + ".sequence", *r.get("sequence"),
                      "must be three of X, Y, Z with no axis twice in a row (intrinsic "
                      "rotations: \"ZYX\", \"XYZ\", \"ZXZ\", ...)");
    }
    return *q;
}

/// copies = { lattice = [nx, ny, nz], step = [dx, dy, dz] }.
CopiesSpec read_lattice(const TomlReader& in, const toml::table& ct, const std::string& key) {
    in.check_keys(ct, key, lattice_keys);
    CopiesSpec c;
    c.kind = CopiesSpec::Kind::lattice;
    const toml::node& l = *ct.get("lattice");
    const auto* a = l.as_array();
    const std::string expected = "must be an array of 3 integers >= 1 (copies along x, y, z)";
    if (a == nullptr || a->size() != 3) in.fail_value(key + ".lattice", l, expected);
    for (std::size_t k = 0; k < 3; ++k) {
        const auto* i = a->get(k)->as_integer();
        if (i == nullptr || i->get() < 1 || i->get() > 1000000) {
            in.fail_value(key + ".lattice", l, expected);
        }
        c.lattice[k] = static_cast<int>(i->get());
    }
    c.step = in.required_vec3(ct, key, "step", "m");
    return c;
}

/// copies = { random = N, box = [[lo], [hi]] } or { random = N, mesh = "file" }.
CopiesSpec read_random(const TomlReader& in, const toml::table& ct, const std::string& key) {
    in.check_keys(ct, key, random_keys);
    CopiesSpec c;
    c.kind = CopiesSpec::Kind::random;
    c.count = in.positive_count(ct, key, "random");
    if (ct.contains("box") == ct.contains("mesh")) {
        in.fail(key,
                "random copies need a region: box = [[x0, y0, z0], [x1, y1, z1]] [m] or "
                "mesh = \"closed surface (.stl, .msh, .geo)\"");
    }
    if (const toml::node* b = ct.get("box")) {
        const std::string expected =
            "must be [[x0, y0, z0], [x1, y1, z1]] [m] with x0 < x1, y0 < y1, z0 < z1";
        const auto* a = b->as_array();
        if (a == nullptr || a->size() != 2 || !a->get(0)->is_array() || !a->get(1)->is_array()) {
            in.fail_value(key + ".box", *b, expected);
        }
        toml::table corners;
        corners.insert("lo", *a->get(0)->as_array());
        corners.insert("hi", *a->get(1)->as_array());
        const auto lo = in.vec3(corners, key + ".box", "lo", "m");
        const auto hi = in.vec3(corners, key + ".box", "hi", "m");
        if (!((lo->array() < hi->array()).all())) in.fail_value(key + ".box", *b, expected);
        c.box_lo = *lo;
        c.box_hi = *hi;
    } else {
        c.mesh = in.existing_file(ct, key, "mesh", "a closed surface mesh (.stl, .msh, .geo)");
    }
    if (const toml::node* seed = ct.get("seed")) {
        const auto* i = seed->as_integer();
        if (i == nullptr || i->get() < 0) {
            in.fail_value(key + ".seed", *seed, "must be an integer >= 0");
        }
        c.seed = static_cast<std::uint64_t>(i->get());
    }
    if (ct.contains("max_attempts")) c.max_attempts = in.positive_count(ct, key, "max_attempts");
    c.allow_fewer = in.on_off(ct, key, "allow_fewer").value_or(false);
    return c;
}

}  // namespace

geometry::Placement read_placement(const TomlReader& in, const toml::table& t,
                                   const std::string& path) {
    geometry::Placement p;
    p.scale = in.number(t, path, "scale", positive, "").value_or(1.0);
    p.rotation = read_rotation(in, t, path);
    p.translation = in.vec3(t, path, "translate", "m").value_or(Vec3::Zero());
    return p;
}

CopiesSpec read_copies(const TomlReader& in, const toml::table& t, const std::string& path) {
    const toml::node* n = t.get("copies");
    if (n == nullptr) return CopiesSpec{};
    const std::string key = path + ".copies";
    const toml::table& ct = in.table_of(*n, key,
                                        "copies = { lattice = [nx, ny, nz], step = [dx, dy, dz] "
                                        "} or { random = N, box = [[lo], [hi]] } or "
                                        "{ random = N, mesh = \"file\" }");
    if (ct.contains("lattice") == ct.contains("random")) {
        in.fail(key,
                "give either lattice = [nx, ny, nz] (with step) or random = N (with box or "
                "mesh)");
    }
    return ct.contains("lattice") ? read_lattice(in, ct, key) : read_random(in, ct, key);
}

}  // namespace fiberdem::app::schema
