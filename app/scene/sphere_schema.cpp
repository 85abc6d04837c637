// [[spheres]] tables: loose spheres from a sphere file (fiber_id -1), and their copies.

#include <string>

#include "app/scene/scene_schema.hpp"

namespace fiberdem::app::schema {

SphereSpec read_spheres(const TomlReader& in, const std::vector<MaterialSpec>& materials,
                        const toml::table& t, const std::string& path) {
    in.check_keys(t, path, sphere_keys);
    SphereSpec s;
    s.key = path;
    s.file = in.existing_file(t, path, "file", "a path to a sphere file (CSV with x,y,z)");
    s.material = material_index(in, materials, t, path);
    s.radius = in.number(t, path, "radius", positive, "m");
    s.copies = read_copies(in, t, path);
    return s;
}

}  // namespace fiberdem::app::schema
