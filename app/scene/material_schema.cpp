// [materials.NAME] tables: the bond and contact material of spheres and walls (DESIGN.md §3).

#include <algorithm>
#include <string>

#include "app/scene/scene_schema.hpp"

namespace fiberdem::app::schema {

std::vector<MaterialSpec> read_materials(const TomlReader& in, const toml::table& root) {
    const std::string none = "no material defined; at least one [materials.NAME] table is required";
    const toml::node* node = root.get("materials");
    if (node == nullptr) in.fail("materials", none);
    const auto entries = entries_in_file_order(in.table_of(*node, "materials", "[materials.NAME]"));
    if (entries.empty()) in.fail("materials", none);

    std::vector<MaterialSpec> materials;
    for (const auto& [name, value] : entries) {
        const std::string path = join_key("materials", name);
        if (name.empty()) in.fail(path, "a material name must not be empty");
        const toml::table& t = in.table_of(*value, path, "[" + path + "]");
        in.check_keys(t, path, material_keys);

        MaterialSpec m;
        m.name = name;
        m.density = in.required_number(t, path, "density", positive, "kg/m^3");
        // A material of loose spheres or walls only may give just the contact's modulus and
        // ratio: each pair defaults to the other, and one of them is required.
        const auto either = [&](const char* fiber_key, const char* contact_key, const Range& range,
                                const char* unit) {
            if (const auto v = in.number(t, path, fiber_key, range, unit)) return *v;
            if (const auto v = in.number(t, path, contact_key, range, unit)) return *v;
            return in.required_number(t, path, fiber_key, range, unit);  // fails, naming it
        };
        m.fiber.Y = either("fiberStiffnessYM", "youngsModulus", positive, "Pa");
        m.fiber.nu = either("fiberPoissonsRatio", "poissonsRatio", poisson_range, "");
        m.fiber.D_n = in.number(t, path, "fiberNormalDampingRatio", non_negative, "").value_or(0.0);
        m.fiber.D_t =
            in.number(t, path, "fiberTangentialDampingRatio", non_negative, "").value_or(0.0);
        m.contact.E = in.number(t, path, "youngsModulus", positive, "Pa").value_or(m.fiber.Y);
        m.contact.nu = in.number(t, path, "poissonsRatio", poisson_range, "").value_or(m.fiber.nu);
        m.contact.e =
            in.number(t, path, "coefficientRestitution", fraction_range, "").value_or(0.5);
        m.contact.mu = in.number(t, path, "coefficientFriction", non_negative, "").value_or(0.5);
        // Beam strengths (docs/bond_model.md): absent, a bond breaks only beyond maxDistanceBond.
        if (const auto v = in.number(t, path, "fiberTensileStrength", positive, "Pa"))
            m.fiber.sigma_t = *v;
        if (const auto v = in.number(t, path, "fiberShearStrength", positive, "Pa"))
            m.fiber.tau_s = *v;
        m.contact.k_c =
            in.number(t, path, "cohesionEnergyDensity", non_negative, "J/m^3").value_or(0.0);
        // Elastic-perfectly-plastic bending and twist; absent, the bonds stay elastic.
        if (const auto v = in.number(t, path, "fiberYieldStress", positive, "Pa"))
            m.fiber.sigma_y = *v;
        materials.push_back(m);
    }
    return materials;
}

int material_index(const TomlReader& in, const std::vector<MaterialSpec>& materials,
                   const toml::table& t, const std::string& path) {
    const std::string name = in.required_string(t, path, "material", "a material name");
    const auto it = std::find_if(materials.begin(), materials.end(),
                                 [&name](const MaterialSpec& m) { return m.name == name; });
    if (it == materials.end()) {
        std::string defined;
        for (std::size_t k = 0; k < materials.size(); ++k) {
            defined += (k > 0 ? ", " : "") + format_key_part(materials[k].name);
        }
        in.fail_value(join_key(path, "material"), *t.get("material"),
                      "no such material; defined materials: " + defined);
    }
    return static_cast<int>(it - materials.begin());
}

}  // namespace fiberdem::app::schema
