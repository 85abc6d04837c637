// The root of a scene file and its run settings: [simulation] and [contacts] (DESIGN.md §1, §8).

#include "app/scene/scene_schema.hpp"

#include <algorithm>
#include <cmath>
#include <string>

namespace fiberdem::app {
namespace schema {
namespace {

/// A key written above the first table header is the usual slip; say where it belongs.
void check_root_keys(const TomlReader& in, const toml::table& root) {
    for (const auto& [key, value] : root) {
        const std::string_view name = key.str();
        if (std::find(root_tables.begin(), root_tables.end(), name) != root_tables.end() ||
            value.is_table()) {
            continue;
        }
        std::string home;
        const auto in_list = [name](KeyList keys) {
            return std::find(keys.begin(), keys.end(), name) != keys.end();
        };
        if (in_list(simulation_keys)) home = " (it belongs in [simulation])";
        if (in_list(material_keys)) home = " (it belongs in a [materials.NAME] table)";
        if (in_list(fiber_keys)) home = " (it belongs in a [[fibers]] table)";
        if (in_list(wall_keys) && home.empty()) home = " (it belongs in a [[walls]] table)";
        if (in_list(contacts_keys) && home.empty()) home = " (it belongs in [contacts])";
        in.fail(format_key_part(name),
                "key outside any table" + home + "; valid top-level tables: " + join(root_tables));
    }
    in.check_keys(root, "", root_tables, "top-level table");
}

}  // namespace

SimulationSpec read_simulation(const TomlReader& in, const toml::table& t) {
    const std::string path = "simulation";
    in.check_keys(t, path, simulation_keys);
    SimulationSpec s;
    s.duration = in.required_number(t, path, "duration", positive, "s");
    if (const toml::node* dt = t.get("dt")) {
        if (const auto* str = dt->as_string()) {
            if (str->get() != "auto") {
                in.fail_value("simulation.dt", *dt, "must be a number > 0 s or \"auto\"");
            }
        } else if (dt->is_number()) {
            s.dt = in.check_number(*dt, "simulation.dt", positive, "s");
        } else {
            in.fail_value("simulation.dt", *dt, "must be a number > 0 s or \"auto\"");
        }
    }
    s.dt_safety = in.number(t, path, "dt_safety", fraction_range, "").value_or(s.dt_safety);
    s.output_interval =
        in.number(t, path, "output_interval", non_negative, "s").value_or(s.output_interval);
    s.checkpoint_interval = in.number(t, path, "checkpoint_interval", non_negative, "s")
                                .value_or(s.checkpoint_interval);
    s.gravity = in.vec3(t, path, "gravity", "m/s^2").value_or(s.gravity);
    s.bending = in.on_off(t, path, "bending").value_or(s.bending);
    s.viscous_damping =
        in.number(t, path, "viscous_damping", non_negative, "1/s").value_or(s.viscous_damping);
    return s;
}

ContactsSpec read_contacts(const TomlReader& in, const toml::table& t) {
    const std::string path = "contacts";
    in.check_keys(t, path, contacts_keys);
    ContactsSpec c;
    if (const toml::node* n = t.get("sphere_sphere")) {
        const auto* s = n->as_string();
        const auto* b = n->as_boolean();
        if (s != nullptr && s->get() == "auto") {
            c.sphere_sphere = ContactsSpec::Mode::automatic;
        } else if ((s != nullptr && s->get() == "on") || (b != nullptr && b->get())) {
            c.sphere_sphere = ContactsSpec::Mode::on;
        } else if ((s != nullptr && s->get() == "off") || (b != nullptr && !b->get())) {
            c.sphere_sphere = ContactsSpec::Mode::off;
        } else {
            in.fail_value("contacts.sphere_sphere", *n,
                          "must be \"auto\", true, false, \"on\" or \"off\"");
        }
    }
    c.skin = in.number(t, path, "skin", positive, "m");
    return c;
}

}  // namespace schema

Scene load_scene(const std::filesystem::path& file) {
    using namespace schema;
    const TomlReader in(file);
    const toml::table root = in.read_document();
    check_root_keys(in, root);

    Scene scene;
    scene.file = file;

    const toml::node* simulation = root.get("simulation");
    if (simulation == nullptr) {
        in.fail("simulation", "missing required table [simulation] (it must give duration)");
    }
    scene.simulation = read_simulation(in, in.table_of(*simulation, "simulation", "[simulation]"));

    scene.materials = read_materials(in, root);
    // Plastic flow moves the rest rotation of the bending and twisting springs: without them
    // there is nothing to yield.
    for (const MaterialSpec& m : scene.materials)
        if (std::isfinite(m.fiber.sigma_y) && !scene.simulation.bending)
            in.fail(join_key(join_key("materials", m.name), "fiberYieldStress"),
                    "a yield stress needs bond bending (simulation.bending = off removes the "
                    "bending and twisting springs that yield); remove one of the two");

    const toml::node* fibers = root.get("fibers");
    const toml::array* fiber_array =
        fibers == nullptr ? nullptr : &in.array_of_tables(*fibers, "fibers");
    const toml::node* spheres = root.get("spheres");
    const toml::array* sphere_array =
        spheres == nullptr ? nullptr : &in.array_of_tables(*spheres, "spheres");
    if ((fiber_array == nullptr || fiber_array->empty()) &&
        (sphere_array == nullptr || sphere_array->empty())) {
        in.fail("fibers",
                "no fiber source; at least one [[fibers]] table (file, material, radius, "
                "spacing) or [[spheres]] table (file, material) is required");
    }
    for (std::size_t k = 0; fiber_array != nullptr && k < fiber_array->size(); ++k) {
        const std::string key = "fibers[" + std::to_string(k) + "]";
        scene.fibers.push_back(read_fiber(
            in, scene.materials, in.table_of(*fiber_array->get(k), key, "[[fibers]]"), key));
    }
    for (std::size_t k = 0; sphere_array != nullptr && k < sphere_array->size(); ++k) {
        const std::string key = "spheres[" + std::to_string(k) + "]";
        scene.spheres.push_back(read_spheres(
            in, scene.materials, in.table_of(*sphere_array->get(k), key, "[[spheres]]"), key));
    }

    if (const toml::node* walls = root.get("walls")) {
        const toml::array& wall_array = in.array_of_tables(*walls, "walls");
        for (std::size_t k = 0; k < wall_array.size(); ++k) {
            const std::string key = "walls[" + std::to_string(k) + "]";
            scene.walls.push_back(read_wall(
                in, scene.materials, in.table_of(*wall_array.get(k), key, "[[walls]]"), key));
        }
    }
    if (const toml::node* c = root.get("contacts"))
        scene.contacts = read_contacts(in, in.table_of(*c, "contacts", "[contacts]"));
    return scene;
}

std::vector<std::pair<std::string, std::vector<std::string>>> scene_keys() {
    using namespace schema;
    const auto strings = [](KeyList keys) {
        return std::vector<std::string>(keys.begin(), keys.end());
    };
    return {{"simulation", strings(simulation_keys)},
            {"materials.NAME", strings(material_keys)},
            {"fibers", strings(fiber_keys)},
            {"spheres", strings(sphere_keys)},
            {"walls", strings(wall_keys)},
            {"contacts", strings(contacts_keys)},
            {"copies", strings(random_keys)}};
}

}  // namespace fiberdem::app
