#include "geometry/mesh_file.hpp"

#include <gmsh.h>

#include <algorithm>
#include <cctype>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <sstream>
#include <unordered_map>

#include "geometry/centreline.hpp"
#include "geometry/curve_chain.hpp"
#include "geometry/gmsh_session.hpp"
#include "geometry/mesh_query.hpp"

namespace fiberdem::geometry {
namespace {

/// Vertices closer than this fraction of the mesh's bounding-box diagonal are one vertex (STL
/// repeats every vertex per facet; float output rounds them alike).
constexpr double merge_tolerance = 1e-9;

std::string lower_extension(const std::filesystem::path& file) {
    std::string e = file.extension().string();
    std::transform(e.begin(), e.end(), e.begin(),
                   [](unsigned char c) { return char(std::tolower(c)); });
    return e;
}

/// Triangles as triples of points, before vertices are merged.
using Soup = std::vector<std::array<Vec3, 3>>;

Soup read_binary_stl(const std::string& bytes, const std::string& name) {
    std::uint32_t n = 0;
    std::memcpy(&n, bytes.data() + 80, 4);
    Soup soup(n);
    for (std::uint32_t t = 0; t < n; ++t) {
        const char* facet = bytes.data() + 84 + 50 * std::size_t(t) + 12;  // skip the normal
        for (int v = 0; v < 3; ++v) {
            float x[3];
            std::memcpy(x, facet + 12 * v, 12);
            soup[t][std::size_t(v)] = Vec3(x[0], x[1], x[2]);
            if (!soup[t][std::size_t(v)].allFinite()) {
                throw GeometryError(name + ": facet " + std::to_string(t + 1) +
                                    " has a non-finite vertex");
            }
        }
    }
    return soup;
}

Soup read_ascii_stl(const std::string& text, const std::string& name) {
    Soup soup;
    std::istringstream in(text);
    std::string line;
    int line_number = 0;
    std::vector<Vec3> loop;
    int loop_line = 0;
    while (std::getline(in, line)) {
        ++line_number;
        std::istringstream words(line);
        std::string word;
        if (!(words >> word)) continue;
        std::transform(word.begin(), word.end(), word.begin(),
                       [](unsigned char c) { return char(std::tolower(c)); });
        const std::string at = name + ":" + std::to_string(line_number) + ": ";
        if (word == "outer") {
            loop.clear();
            loop_line = line_number;
        } else if (word == "vertex") {
            Vec3 x;
            if (!(words >> x.x() >> x.y() >> x.z()) || !x.allFinite()) {
                throw GeometryError(at + "a vertex needs three finite numbers: " + line);
            }
            loop.push_back(x);
        } else if (word == "endloop") {
            if (loop.size() != 3) {
                throw GeometryError(name + ":" + std::to_string(loop_line) + ": a facet loop has " +
                                    std::to_string(loop.size()) + " vertices; STL needs 3");
            }
            soup.push_back({loop[0], loop[1], loop[2]});
            loop.clear();
        } else if (word != "solid" && word != "facet" && word != "endfacet" && word != "endsolid") {
            throw GeometryError(at + "unexpected \"" + word + "\" in an ASCII STL file");
        }
    }
    return soup;
}

Soup read_stl(const std::filesystem::path& file) {
    const std::string name = file.string();
    std::ifstream in(file, std::ios::binary);
    std::ostringstream content;
    content << in.rdbuf();
    const std::string bytes = content.str();
    // Binary: an 80-byte header, a count, 50 bytes per facet. ASCII files start with "solid",
    // but so do many binary headers: the size decides.
    if (bytes.size() >= 84) {
        std::uint32_t n = 0;
        std::memcpy(&n, bytes.data() + 80, 4);
        if (bytes.size() == 84 + 50 * std::size_t(n)) return read_binary_stl(bytes, name);
    }
    const std::size_t first = bytes.find_first_not_of(" \t\r\n");
    if (first == std::string::npos || bytes.compare(first, 5, "solid") != 0) {
        throw GeometryError(name +
                            ": neither an ASCII STL (starting with \"solid\") nor a "
                            "binary STL (84 + 50 n bytes for n facets)");
    }
    return read_ascii_stl(bytes, name);
}

std::vector<std::pair<int, std::string>> surface_groups() {
    gmsh::vectorpair dim_tags;
    gmsh::model::getPhysicalGroups(dim_tags, 2);
    std::vector<std::pair<int, std::string>> groups;
    for (const auto& [dim, tag] : dim_tags) {
        std::string name;
        gmsh::model::getPhysicalName(dim, tag, name);
        groups.emplace_back(tag, name);
    }
    return groups;
}

/// The 2D elements of a gmsh model as corner-node triangles (quadrangles split in two).
Soup read_gmsh_surface(const std::filesystem::path& file, const std::vector<std::string>& groups) {
    const std::string name = file.string();
    GmshSession session;
    session.open(file);
    Soup soup;
    try {
        if (lower_extension(file) == ".geo") gmsh::model::mesh::generate(2);
        std::vector<int> entities;
        if (groups.empty()) {
            entities.push_back(-1);
        } else {
            const auto available = surface_groups();
            for (const std::string& g : groups) {
                const auto it =
                    std::find_if(available.begin(), available.end(), [&](const auto& a) {
                        return a.second == g || (a.second.empty() && std::to_string(a.first) == g);
                    });
                if (it == available.end()) {
                    std::string list;
                    for (const auto& [tag, n] : available) {
                        list += (list.empty() ? "" : ", ") +
                                (n.empty() ? std::to_string(tag) + " (unnamed)" : "\"" + n + "\"");
                    }
                    throw GeometryError(name + ": no 2D physical group \"" + g + "\"; " +
                                        (list.empty() ? "the file has no 2D physical groups"
                                                      : "its 2D physical groups: " + list));
                }
                std::vector<int> tags;
                gmsh::model::getEntitiesForPhysicalGroup(2, it->first, tags);
                entities.insert(entities.end(), tags.begin(), tags.end());
            }
            std::sort(entities.begin(), entities.end());
            entities.erase(std::unique(entities.begin(), entities.end()), entities.end());
        }
        std::vector<std::size_t> node_tags;
        std::vector<double> coord, parametric;
        gmsh::model::mesh::getNodes(node_tags, coord, parametric, -1, -1, true, false);
        std::unordered_map<std::size_t, Vec3> node_x;
        for (std::size_t n = 0; n < node_tags.size(); ++n)
            node_x[node_tags[n]] = Vec3(coord[3 * n], coord[3 * n + 1], coord[3 * n + 2]);
        for (const int entity : entities) {
            std::vector<int> types;
            std::vector<std::vector<std::size_t>> element_tags, element_nodes;
            gmsh::model::mesh::getElements(types, element_tags, element_nodes, 2, entity);
            for (std::size_t t = 0; t < types.size(); ++t) {
                std::string type_name;
                int dim = 0, order = 0, n_nodes = 0, n_corners = 0;
                std::vector<double> reference;
                gmsh::model::mesh::getElementProperties(types[t], type_name, dim, order, n_nodes,
                                                        reference, n_corners);
                if (n_corners != 3 && n_corners != 4) {
                    throw GeometryError(name + ": unsupported 2D element type " + type_name);
                }
                for (std::size_t e = 0; e < element_tags[t].size(); ++e) {
                    const std::size_t* nodes = &element_nodes[t][e * std::size_t(n_nodes)];
                    const auto x = [&](int i) { return node_x.at(nodes[i]); };
                    soup.push_back({x(0), x(1), x(2)});
                    if (n_corners == 4) soup.push_back({x(0), x(2), x(3)});
                }
            }
        }
    } catch (const std::string& message) {
        throw GeometryError(name + ": gmsh: " + message);
    }
    return soup;
}

/// Merges the soup's vertices and drops zero-area triangles.
TriangleMesh mesh_of(const Soup& soup) {
    std::vector<Vec3> points;
    points.reserve(3 * soup.size());
    Vec3 lo = Vec3::Constant(INFINITY), hi = Vec3::Constant(-INFINITY);
    for (const auto& t : soup) {
        for (const Vec3& x : t) {
            points.push_back(x);
            lo = lo.cwiseMin(x), hi = hi.cwiseMax(x);
        }
    }
    TriangleMesh mesh;
    if (points.empty()) return mesh;
    int n = 0;
    const std::vector<int> id = merge_points(points, merge_tolerance * (hi - lo).norm(), n);
    mesh.vertices.assign(std::size_t(n), Vec3::Zero());
    for (std::size_t k = 0; k < points.size(); ++k) mesh.vertices[std::size_t(id[k])] = points[k];
    for (std::size_t t = 0; t < soup.size(); ++t) {
        const std::array<int, 3> tri{id[3 * t], id[3 * t + 1], id[3 * t + 2]};
        if (tri[0] == tri[1] || tri[1] == tri[2] || tri[0] == tri[2]) continue;
        const Vec3& a = mesh.vertices[std::size_t(tri[0])];
        if ((mesh.vertices[std::size_t(tri[1])] - a)
                .cross(mesh.vertices[std::size_t(tri[2])] - a)
                .squaredNorm() == 0.0)
            continue;
        mesh.triangles.push_back(tri);
    }
    return mesh;
}

std::uint64_t edge_key(int a, int b) {
    return (std::uint64_t(std::uint32_t(std::min(a, b))) << 32) | std::uint32_t(std::max(a, b));
}

}  // namespace

double signed_volume(const TriangleMesh& mesh) {
    double six_v = 0.0;
    for (const auto& t : mesh.triangles) {
        six_v += mesh.vertices[std::size_t(t[0])].dot(
            mesh.vertices[std::size_t(t[1])].cross(mesh.vertices[std::size_t(t[2])]));
    }
    return six_v / 6.0;
}

void flip_normals(TriangleMesh& mesh) {
    for (auto& t : mesh.triangles) std::swap(t[1], t[2]);
}

OrientationReport orient_triangles(TriangleMesh& mesh, const std::string& label) {
    const std::size_t n = mesh.triangles.size();
    // Each edge with the triangles using it, and the direction they walk it (+1: low -> high).
    struct Use {
        std::size_t triangle;
        int direction;
    };
    std::unordered_map<std::uint64_t, std::vector<Use>> edges;
    edges.reserve(3 * n);
    for (std::size_t t = 0; t < n; ++t) {
        const auto& tri = mesh.triangles[t];
        for (int e = 0; e < 3; ++e) {
            const int a = tri[std::size_t(e)], b = tri[std::size_t((e + 1) % 3)];
            edges[edge_key(a, b)].push_back(Use{t, a < b ? +1 : -1});
        }
    }

    // Flood fill each component, flipping neighbours that walk a shared edge the same way.
    std::vector<int> component(n, -1);
    std::vector<bool> flip(n, false);
    std::vector<std::vector<std::size_t>> members;
    for (std::size_t seed = 0; seed < n; ++seed) {
        if (component[seed] >= 0) continue;
        const int c = int(members.size());
        members.emplace_back();
        std::vector<std::size_t> stack{seed};
        component[seed] = c;
        while (!stack.empty()) {
            const std::size_t t = stack.back();
            stack.pop_back();
            members.back().push_back(t);
            const auto& tri = mesh.triangles[t];
            for (int e = 0; e < 3; ++e) {
                const auto& uses =
                    edges[edge_key(tri[std::size_t(e)], tri[std::size_t((e + 1) % 3)])];
                if (uses.size() != 2) continue;  // a boundary or a non-manifold edge
                const Use& mine = uses[0].triangle == t ? uses[0] : uses[1];
                const Use& other = uses[0].triangle == t ? uses[1] : uses[0];
                // Consistent: the two walk the edge in opposite directions.
                const int d_mine = flip[t] ? -mine.direction : mine.direction;
                const bool other_flip = other.direction == d_mine;
                if (component[other.triangle] < 0) {
                    component[other.triangle] = c;
                    flip[other.triangle] = other_flip;
                    stack.push_back(other.triangle);
                } else if (flip[other.triangle] != other_flip) {
                    throw GeometryError(label +
                                        ": the surface is not orientable (a Moebius "
                                        "strip): no consistent normals");
                }
            }
        }
    }

    OrientationReport report;
    report.components = int(members.size());
    std::vector<bool> closed(members.size(), true);
    for (std::size_t c = 0; c < members.size(); ++c) {
        // Keep the winding of the majority as given.
        const auto flipped = std::count_if(members[c].begin(), members[c].end(),
                                           [&](std::size_t t) { return bool(flip[t]); });
        if (2 * std::size_t(flipped) > members[c].size()) {
            for (const std::size_t t : members[c]) flip[t] = !flip[t];
        }
        for (const std::size_t t : members[c]) {
            const auto& tri = mesh.triangles[t];
            for (int e = 0; e < 3; ++e) {
                if (edges[edge_key(tri[std::size_t(e)], tri[std::size_t((e + 1) % 3)])].size() != 2)
                    closed[c] = false;
            }
        }
    }
    for (std::size_t t = 0; t < n; ++t) {
        if (flip[t]) std::swap(mesh.triangles[t][1], mesh.triangles[t][2]);
    }

    // Closed components: normals into the domain, by nesting depth.
    std::vector<TriangleMesh> shells(members.size());
    for (std::size_t c = 0; c < members.size(); ++c) {
        if (!closed[c]) continue;
        ++report.closed_components;
        shells[c].vertices = mesh.vertices;
        for (const std::size_t t : members[c]) shells[c].triangles.push_back(mesh.triangles[t]);
    }
    for (std::size_t c = 0; c < members.size(); ++c) {
        if (!closed[c]) continue;
        const auto& tri = mesh.triangles[members[c].front()];
        const Vec3 p = (mesh.vertices[std::size_t(tri[0])] + mesh.vertices[std::size_t(tri[1])] +
                        mesh.vertices[std::size_t(tri[2])]) /
                       3.0;
        int depth = 0;
        for (std::size_t d = 0; d < members.size(); ++d) {
            if (d != c && closed[d] && std::abs(winding_number(shells[d], p)) > 0.5) ++depth;
        }
        const bool outward = signed_volume(shells[c]) > 0.0;
        const bool want_outward = depth % 2 == 1;
        if (outward != want_outward) {
            for (const std::size_t t : members[c]) {
                std::swap(mesh.triangles[t][1], mesh.triangles[t][2]);
                flip[t] = !flip[t];
            }
        }
    }
    report.flipped = int(std::count(flip.begin(), flip.end(), true));
    return report;
}

TriangleMesh read_triangle_mesh(const std::filesystem::path& file,
                                const std::vector<std::string>& groups, OrientationReport* report) {
    const std::string name = file.string();
    const std::string extension = lower_extension(file);
    check_readable(file);
    Soup soup;
    if (extension == ".stl") {
        if (!groups.empty()) {
            throw GeometryError(name +
                                ": an STL file has no physical groups; groups are for "
                                "gmsh files (.msh, .geo)");
        }
        soup = read_stl(file);
    } else if (extension == ".msh" || extension == ".geo") {
        soup = read_gmsh_surface(file, groups);
    } else {
        throw GeometryError(name + ": unknown mesh format \"" + extension +
                            "\"; valid: .stl, .msh, .geo");
    }
    TriangleMesh mesh = mesh_of(soup);
    if (mesh.triangles.empty()) {
        throw GeometryError(name + ": no triangles (a gmsh file needs 2D elements or surfaces)");
    }
    const OrientationReport r = orient_triangles(mesh, name);
    if (report != nullptr) *report = r;
    return mesh;
}

}  // namespace fiberdem::geometry
