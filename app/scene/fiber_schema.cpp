// [[fibers]] tables: fiber sources (a curve file or a gmsh file and its physical groups), their
// sphere chains (DESIGN.md §3.1) and where they go.

#include <algorithm>
#include <array>
#include <cmath>
#include <optional>
#include <string>

#include "app/scene/scene_schema.hpp"
#include "geometry/gmsh_source.hpp"

namespace fiberdem::app::schema {
namespace {

/// maxDistanceBond of a fiber source or group with spacing s_0: `given` if set, else
/// `inherited`, else 1.1 s_0; checked against DESIGN.md §3.1: s_0 < maxDistanceBond < 2 s_0
/// (the next-but-one sphere of a straight chain), or bonds do not form / skip a sphere.
double max_distance_bond(const TomlReader& in, const toml::table& t, const std::string& path,
                         double s_0, std::optional<double> inherited) {
    const std::string range =
        "(spacing, 2 * spacing) = (" + format_double(s_0) + ", " + format_double(2.0 * s_0) + ") m";
    const std::string valid = "must be in " + range;
    double s_max = inherited.value_or(1.1 * s_0);
    if (const toml::node* n = t.get("maxDistanceBond")) {
        const auto* i = n->as_integer();
        const auto* x = n->as_floating_point();
        if (i != nullptr) s_max = static_cast<double>(i->get());
        if (x != nullptr) s_max = x->get();
        if ((i == nullptr && x == nullptr) || !std::isfinite(s_max)) {
            in.fail_value(path + ".maxDistanceBond", *n, "must be a finite number in " + range);
        }
    }
    const std::string stated = path + ".maxDistanceBond = " + format_double(s_max) + " m";
    if (s_max <= s_0) {
        in.fail_text(stated + " <= spacing = " + format_double(s_0) + " m: no bond would form; " +
                     valid);
    }
    if (s_max >= 2.0 * s_0) {
        in.fail_text(stated + " >= 2 * spacing = " + format_double(2.0 * s_0) +
                     " m: bonds would skip a sphere; " + valid);
    }
    return s_max;
}

std::optional<geometry::Fit> read_fit(const TomlReader& in, const toml::table& t,
                                      const std::string& path) {
    constexpr std::array<std::string_view, 2> fits{"spacing", "length"};
    const auto k = in.choice(t, path, "fit", fits);
    if (!k) return std::nullopt;
    return *k == 0 ? geometry::Fit::spacing : geometry::Fit::length;
}

/// spacing = "touching" (a curve file's consecutive spheres touch); false for a number.
bool read_touching(const TomlReader& in, const toml::table& t, const std::string& path, bool gmsh) {
    const toml::node* n = t.get("spacing");
    const auto* s = n == nullptr ? nullptr : n->as_string();
    if (s == nullptr) return false;
    if (s->get() != "touching") {
        in.fail_value(path + ".spacing", *n, "must be a number > 0 m or \"touching\"");
    }
    if (gmsh) {
        in.fail_value(path + ".spacing", *n,
                      "\"touching\" is for curve files (their radius column); give a gmsh "
                      "source a spacing [m]");
    }
    return true;
}

/// A fiber source's properties, the defaults of its groups.
struct GroupDefaults {
    FiberGroupSpec base;
    bool complete = true;               ///< base has material, radius and spacing
    std::optional<double> given_s_max;  ///< maxDistanceBond set in the [[fibers]] table
};

/// The fiber properties of a group table `g` at `path`, defaulting to the source's.
FiberGroupSpec read_group(const TomlReader& in, const std::vector<MaterialSpec>& materials,
                          const toml::table& g, const std::string& path, const GroupDefaults& d) {
    in.check_keys(g, path, group_keys);
    FiberGroupSpec f = d.base;
    f.key = path;
    const std::string here = d.complete ? "" : " (here or in the [[fibers]] table)";
    if (g.contains("material")) {
        f.material = material_index(in, materials, g, path);
    } else if (!d.complete && d.base.material < 0) {
        in.fail_missing(path + ".material", "a material name" + here);
    }
    const auto radius = in.number(g, path, "radius", positive, "m");
    if (!radius && d.base.radius <= 0.0) {
        in.fail_missing(path + ".radius", "a number > 0 m" + here);
    }
    f.radius = radius.value_or(d.base.radius);
    const auto spacing = in.number(g, path, "spacing", positive, "m");
    if (!spacing && d.base.spacing <= 0.0) {
        in.fail_missing(path + ".spacing", "a number > 0 m" + here);
    }
    f.spacing = spacing.value_or(d.base.spacing);
    // A group with its own spacing gets its own default maxDistanceBond.
    f.max_distance_bond =
        max_distance_bond(in, g, path, f.spacing, spacing ? std::nullopt : d.given_s_max);
    // A group's own maxDistanceBond replaces the source's factor.
    if (g.contains("maxDistanceBond")) f.max_distance_bond_factor = 0.0;
    f.keep_original_shape =
        in.on_off(g, path, "keep_original_shape").value_or(f.keep_original_shape);
    f.fit = read_fit(in, g, path).value_or(f.fit);
    return f;
}

/// groups = ["name", ...] (the source's properties) or [fibers.groups.NAME] tables.
std::vector<FiberGroupSpec> read_groups(const TomlReader& in,
                                        const std::vector<MaterialSpec>& materials,
                                        const toml::table& t, const std::string& path,
                                        const GroupDefaults& d) {
    const toml::node* n = t.get("groups");
    const std::string key = path + ".groups";
    std::vector<FiberGroupSpec> groups;
    if (const auto* a = n->as_array()) {
        if (a->empty()) in.fail_value(key, *n, "must name at least one physical group");
        for (std::size_t k = 0; k < a->size(); ++k) {
            const auto* name = a->get(k)->as_string();
            if (name == nullptr || name->get().empty()) {
                in.fail_value(key, *n, "must be an array of physical group names (strings)");
            }
            FiberGroupSpec g = d.base;
            g.name = name->get();
            g.key = key + "[" + std::to_string(k) + "]";
            for (const auto& other : groups) {
                if (other.name == g.name) {
                    in.fail_value(key, *n, "names \"" + g.name + "\" twice");
                }
            }
            groups.push_back(g);
        }
        return groups;
    }
    const auto entries = entries_in_file_order(
        in.table_of(*n, key, "groups = [\"name\", ...] or [" + key + ".NAME] tables"));
    if (entries.empty()) in.fail(key, "must name at least one physical group");
    for (const auto& [name, value] : entries) {
        const std::string group_path = join_key(key, name);
        if (name.empty()) in.fail(group_path, "a physical group name must not be empty");
        FiberGroupSpec g = read_group(
            in, materials, in.table_of(*value, group_path, "[" + group_path + "]"), group_path, d);
        g.name = name;
        groups.push_back(g);
    }
    return groups;
}

}  // namespace

FiberSpec read_fiber(const TomlReader& in, const std::vector<MaterialSpec>& materials,
                     const toml::table& t, const std::string& path) {
    in.check_keys(t, path, fiber_keys);
    FiberSpec f;
    f.key = path;
    f.file = in.existing_file(t, path, "file", "a path to a curve file or a gmsh .geo/.msh file");
    const bool gmsh = geometry::is_gmsh_file(f.file);
    const toml::node* groups = t.get("groups");
    if (groups != nullptr && !gmsh) {
        in.fail(path + ".groups", "physical groups are for gmsh files (.geo, .msh); " +
                                      f.file.string() + " is read as a curve file");
    }
    // With [fibers.groups.NAME] tables, each group may give its own material, radius and
    // spacing; the source's are then defaults and not required.
    const bool group_tables = groups != nullptr && groups->is_table();
    GroupDefaults d;
    d.complete = !group_tables;
    FiberGroupSpec& base = d.base;
    base.material = -1;
    if (!group_tables || t.contains("material")) {
        base.material = material_index(in, materials, t, path);
    }
    if (group_tables) {
        base.radius = in.number(t, path, "radius", positive, "m").value_or(0.0);
        base.spacing = in.number(t, path, "spacing", positive, "m").value_or(0.0);
    } else {
        base.radius = in.required_number(t, path, "radius", positive, "m");
        f.touching = read_touching(in, t, path, gmsh);
        if (!f.touching) base.spacing = in.required_number(t, path, "spacing", positive, "m");
    }
    const auto factor =
        in.number(t, path, "maxDistanceBondFactor", Range{1.0, false, 2.0, false}, "");
    if (factor && t.contains("maxDistanceBond")) {
        in.fail(path + ".maxDistanceBondFactor",
                "give maxDistanceBond [m] or maxDistanceBondFactor (times each bond's rest "
                "length), not both");
    }
    if (f.touching && t.contains("maxDistanceBond")) {
        in.fail_value(path + ".maxDistanceBond", *t.get("maxDistanceBond"),
                      "with spacing = \"touching\" the rest lengths vary: give "
                      "maxDistanceBondFactor (times each bond's rest length, in (1, 2)) instead");
    }
    if (base.spacing > 0.0) {
        base.max_distance_bond = factor
                                     ? *factor * base.spacing
                                     : max_distance_bond(in, t, path, base.spacing, std::nullopt);
        if (t.contains("maxDistanceBond")) d.given_s_max = base.max_distance_bond;
    } else if (t.contains("maxDistanceBond")) {
        in.fail(path + ".maxDistanceBond", "needs spacing in the same table");
    }
    // Touching spheres: 1.1 times each bond's rest length, as 1.1 spacing otherwise.
    base.max_distance_bond_factor = factor.value_or(f.touching ? 1.1 : 0.0);
    base.keep_original_shape = in.on_off(t, path, "keep_original_shape").value_or(false);
    base.fit = read_fit(in, t, path).value_or(geometry::Fit::spacing);
    if (f.touching && base.fit == geometry::Fit::length) {
        in.fail_value(path + ".fit", *t.get("fit"),
                      "spacing = \"touching\" fixes every chord (r_k + r_k+1): only fit = "
                      "\"spacing\" applies");
    }

    f.material = std::max(base.material, 0);
    f.radius = base.radius;
    f.spacing = base.spacing;
    f.max_distance_bond = base.max_distance_bond;
    f.max_distance_bond_factor = base.max_distance_bond_factor;
    f.keep_original_shape = base.keep_original_shape;
    f.fit = base.fit;
    if (groups != nullptr) {
        f.groups = read_groups(in, materials, t, path, d);
    } else if (gmsh) {
        base.key = path;
        f.groups.push_back(base);  // every curve of the file
    }
    f.fixed_first = in.count(t, path, "fixed_first").value_or(0);
    f.fixed_last = in.count(t, path, "fixed_last").value_or(0);
    // An end's motion needs its clamp.
    const auto motion = [&](std::string_view key, const char* unit, int clamped,
                            const char* count_key) {
        const std::optional<Vec3> v = in.vec3(t, path, key, unit);
        if (v && clamped == 0)
            in.fail(path + "." + std::string(key),
                    "moves a clamped end, and this source clamps none: give " + path + "." +
                        count_key + " >= 1 as well");
        return v.value_or(Vec3::Zero());
    };
    f.fixed_first_velocity = motion("fixed_first_velocity", "m/s", f.fixed_first, "fixed_first");
    f.fixed_last_velocity = motion("fixed_last_velocity", "m/s", f.fixed_last, "fixed_last");
    f.fixed_first_angular_velocity =
        motion("fixed_first_angular_velocity", "rad/s", f.fixed_first, "fixed_first");
    f.fixed_last_angular_velocity =
        motion("fixed_last_angular_velocity", "rad/s", f.fixed_last, "fixed_last");
    f.velocity = in.vec3(t, path, "velocity", "m/s").value_or(Vec3::Zero());
    f.placement = read_placement(in, t, path);
    f.copies = read_copies(in, t, path);
    return f;
}

}  // namespace fiberdem::app::schema
