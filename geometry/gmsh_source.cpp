#include "geometry/gmsh_source.hpp"

#include <gmsh.h>

#include <algorithm>
#include <cctype>
#include <sstream>
#include <unordered_map>

#include "geometry/curve_chain.hpp"
#include "geometry/gmsh_session.hpp"
#include "geometry/parametric_curve.hpp"

namespace fiberdem::geometry {
namespace {

/// End points closer than this fraction of the model's bounding-box diagonal are one point
/// (gmsh evaluates a curve end to ~1e-16 relative of its own point; 1e-8 is gmsh's own
/// Geometry.Tolerance).
constexpr double touch_tolerance = 1e-8;

std::string lower_extension(const std::filesystem::path& file) {
    std::string e = file.extension().string();
    std::transform(e.begin(), e.end(), e.begin(),
                   [](unsigned char c) { return char(std::tolower(c)); });
    return e;
}

std::string format_point(const Vec3& x) {
    std::ostringstream s;
    s.precision(9);
    s << "(" << x.x() << ", " << x.y() << ", " << x.z() << ")";
    return s.str();
}

template <class T>
std::string join_numbers(const std::vector<T>& values) {
    std::ostringstream s;
    for (std::size_t k = 0; k < values.size(); ++k) {
        if (k > 0) s << (k + 1 == values.size() ? " and " : ", ");
        s << values[k];
    }
    return s.str();
}

/// A 1D physical group of the open model.
struct GmshGroup {
    int tag = 0;
    std::string name;  ///< empty when the file gives none
};

std::vector<GmshGroup> curve_groups() {
    gmsh::vectorpair dim_tags;
    gmsh::model::getPhysicalGroups(dim_tags, 1);
    std::vector<GmshGroup> groups;
    for (const auto& [dim, tag] : dim_tags) {
        std::string name;
        gmsh::model::getPhysicalName(dim, tag, name);
        groups.push_back(GmshGroup{tag, name});
    }
    return groups;
}

std::string describe_groups(const std::vector<GmshGroup>& groups) {
    if (groups.empty()) return "the file has no 1D physical groups";
    std::string s = "its 1D physical groups: ";
    for (std::size_t k = 0; k < groups.size(); ++k) {
        if (k > 0) s += ", ";
        s += groups[k].name.empty() ? std::to_string(groups[k].tag) + " (unnamed)"
                                    : "\"" + groups[k].name + "\"";
    }
    return s;
}

/// Size of the model [m] (after scaling), the reference of the touch tolerance.
double model_size(double scale) {
    double x0, y0, z0, x1, y1, z1;
    gmsh::model::getBoundingBox(-1, -1, x0, y0, z0, x1, y1, z1);
    const double d = Vec3(x1 - x0, y1 - y0, z1 - z0).norm();
    return std::isfinite(d) && d > 0.0 ? scale * d : 1.0;
}

/// One 1D source of pieces: the CAD curves or the line elements of a group.
struct PieceSet {
    std::vector<CurvePiece> forward;  ///< each piece walked a -> b
    std::vector<ChainEdge> edges;
    std::vector<std::size_t> ids;  ///< curve tag / element tag of each piece
    int n_vertices = 0;
    std::vector<Vec3> vertex_x;               ///< position of each vertex [m]
    std::vector<std::size_t> node_of_vertex;  ///< mesh node tag of each vertex (mesh only)
};

CurvePiece reversed(CurvePiece p) {
    std::swap(p.t_begin, p.t_end);
    return p;
}

/// The CAD curves `tags` of a .geo model.
PieceSet cad_pieces(const std::vector<int>& tags, double scale, double tolerance) {
    PieceSet set;
    std::vector<Vec3> ends;
    for (const int tag : tags) {
        std::vector<double> lo, hi;
        gmsh::model::getParametrizationBounds(1, tag, lo, hi);
        std::string type;
        gmsh::model::getType(1, tag, type);
        CurvePiece piece;
        piece.point = [tag, scale](double t) {
            std::vector<double> x;
            gmsh::model::getValue(1, tag, {t}, x);
            return Vec3(scale * x[0], scale * x[1], scale * x[2]);
        };
        piece.t_begin = lo.at(0);
        piece.t_end = hi.at(0);
        piece.intervals = type == "Line" ? 1 : 16;
        ends.push_back(piece.point(piece.t_begin));
        ends.push_back(piece.point(piece.t_end));
        set.forward.push_back(std::move(piece));
        set.ids.push_back(std::size_t(tag));
    }
    const std::vector<int> id = merge_points(ends, tolerance, set.n_vertices);
    set.vertex_x.resize(std::size_t(set.n_vertices));
    for (std::size_t k = 0; k < ends.size(); ++k) set.vertex_x[std::size_t(id[k])] = ends[k];
    for (std::size_t e = 0; e < tags.size(); ++e) set.edges.push_back({id[2 * e], id[2 * e + 1]});
    return set;
}

/// Lagrange interpolation through the nodes x_i at reference coordinates xi_i in [-1, 1].
struct LagrangeLine {
    std::vector<Vec3> x;
    std::vector<double> xi;
    Vec3 operator()(double u) const {
        Vec3 p = Vec3::Zero();
        for (std::size_t i = 0; i < x.size(); ++i) {
            double N = 1.0;
            for (std::size_t j = 0; j < x.size(); ++j) {
                if (j != i) N *= (u - xi[j]) / (xi[i] - xi[j]);
            }
            p += N * x[i];
        }
        // Exact at the end nodes, so consecutive elements join exactly.
        if (u == xi[0]) return x[0];
        if (u == xi[1]) return x[1];
        return p;
    }
};

/// The line elements of the mesh entities `entities` (all 1D entities when empty).
PieceSet mesh_pieces(const std::vector<int>& entities, const std::string& where, double scale,
                     double tolerance) {
    // Node coordinates by tag.
    std::vector<std::size_t> node_tags;
    std::vector<double> coord, parametric;
    gmsh::model::mesh::getNodes(node_tags, coord, parametric, -1, -1, true, false);
    std::unordered_map<std::size_t, Vec3> node_x;
    node_x.reserve(node_tags.size());
    for (std::size_t n = 0; n < node_tags.size(); ++n)
        node_x[node_tags[n]] = scale * Vec3(coord[3 * n], coord[3 * n + 1], coord[3 * n + 2]);

    PieceSet set;
    std::unordered_map<std::size_t, int> vertex_of_node;
    const auto vertex = [&](std::size_t tag) {
        const auto [it, inserted] = vertex_of_node.try_emplace(tag, set.n_vertices);
        if (inserted) {
            ++set.n_vertices;
            set.vertex_x.push_back(node_x.at(tag));
            set.node_of_vertex.push_back(tag);
        }
        return it->second;
    };
    const std::vector<int> all{-1};
    for (const int entity : entities.empty() ? all : entities) {
        std::vector<int> types;
        std::vector<std::vector<std::size_t>> element_tags, element_nodes;
        gmsh::model::mesh::getElements(types, element_tags, element_nodes, 1, entity);
        for (std::size_t t = 0; t < types.size(); ++t) {
            std::string name;
            int dim = 0, order = 0, n_nodes = 0, n_primary = 0;
            std::vector<double> reference;
            gmsh::model::mesh::getElementProperties(types[t], name, dim, order, n_nodes, reference,
                                                    n_primary);
            if (dim != 1 || n_nodes < 2) {
                throw GeometryError(where + ": unsupported 1D element type " + name);
            }
            for (std::size_t e = 0; e < element_tags[t].size(); ++e) {
                LagrangeLine line;
                line.xi = reference;
                for (int i = 0; i < n_nodes; ++i) {
                    const std::size_t tag = element_nodes[t][e * std::size_t(n_nodes) + i];
                    line.x.push_back(node_x.at(tag));
                }
                const int a = vertex(element_nodes[t][e * std::size_t(n_nodes)]);
                const int b = vertex(element_nodes[t][e * std::size_t(n_nodes) + 1]);
                CurvePiece piece;
                piece.point = line;
                piece.t_begin = reference[0];
                piece.t_end = reference[1];
                piece.intervals = order;
                set.forward.push_back(std::move(piece));
                set.edges.push_back({a, b});
                set.ids.push_back(element_tags[t][e]);
            }
        }
    }
    // Path ends of different entities (or files merged) that touch are one point.
    std::vector<int> degree(std::size_t(set.n_vertices), 0);
    for (const ChainEdge& e : set.edges) ++degree[std::size_t(e.a)], ++degree[std::size_t(e.b)];
    std::vector<int> ends;
    std::vector<Vec3> end_x;
    for (int v = 0; v < set.n_vertices; ++v) {
        if (degree[std::size_t(v)] == 1) ends.push_back(v), end_x.push_back(set.vertex_x[v]);
    }
    int n_merged = 0;
    const std::vector<int> merged = merge_points(end_x, tolerance, n_merged);
    std::vector<int> first_of(std::size_t(n_merged), -1);
    std::vector<int> remap(std::size_t(set.n_vertices));
    for (int v = 0; v < set.n_vertices; ++v) remap[std::size_t(v)] = v;
    for (std::size_t k = 0; k < ends.size(); ++k) {
        int& first = first_of[std::size_t(merged[k])];
        if (first < 0) first = ends[k];
        remap[std::size_t(ends[k])] = first;
    }
    for (ChainEdge& e : set.edges) e.a = remap[std::size_t(e.a)], e.b = remap[std::size_t(e.b)];
    return set;
}

/// Chains the pieces; throws on a branching.
std::vector<Chain> chains_of(const PieceSet& set, const std::string& where, bool mesh) {
    ChainResult result = chain_edges(set.edges, set.n_vertices);
    if (result.branching) {
        const Branching& b = *result.branching;
        std::vector<std::size_t> ids;
        for (const std::size_t e : b.edges) ids.push_back(set.ids[e]);
        std::ostringstream message;
        if (mesh) {
            message << where << ": node " << set.node_of_vertex[std::size_t(b.vertex)] << " at "
                    << format_point(set.vertex_x[std::size_t(b.vertex)]) << " is shared by "
                    << b.edges.size() << " line elements (" << join_numbers(ids)
                    << "): a fiber cannot branch; split it into separate physical groups";
        } else {
            message << where << ": curves " << join_numbers(ids) << " meet at the point "
                    << format_point(set.vertex_x[std::size_t(b.vertex)])
                    << ": a fiber cannot branch; split it into separate physical groups";
        }
        throw GeometryError(message.str());
    }
    return result.chains;
}

std::string chain_label(const std::string& where, std::size_t n, const PieceSet& set,
                        const Chain& chain, bool mesh) {
    std::ostringstream s;
    s << where << ": fiber " << n << " (";
    if (mesh) {
        s << chain.edges.size() << (chain.edges.size() == 1 ? " element" : " elements")
          << ", first element " << set.ids[chain.edges.front()] << ")";
    } else {
        std::vector<std::size_t> ids;
        for (const std::size_t e : chain.edges) ids.push_back(set.ids[e]);
        s << (ids.size() == 1 ? "curve " : "curves ") << join_numbers(ids) << ")";
    }
    return s.str();
}

}  // namespace

bool is_gmsh_file(const std::filesystem::path& file) {
    const std::string e = lower_extension(file);
    return e == ".geo" || e == ".msh";
}

std::vector<GmshFiber> read_gmsh_fibers(const std::filesystem::path& file,
                                        const std::vector<GmshGroupRequest>& requests,
                                        double scale) {
    if (!is_gmsh_file(file)) {
        throw GeometryError(file.string() + ": not a gmsh file (.geo or .msh)");
    }
    if (!(scale > 0.0) || !std::isfinite(scale)) {
        throw GeometryError(file.string() + ": scale must be a positive number");
    }
    const bool mesh = lower_extension(file) == ".msh";
    GmshSession session;
    session.open(file);
    std::vector<GmshFiber> fibers;
    try {
        const std::vector<GmshGroup> groups = curve_groups();
        const double tolerance = touch_tolerance * model_size(scale);
        for (std::size_t r = 0; r < requests.size(); ++r) {
            const GmshGroupRequest& request = requests[r];
            // The entities of the group (or every 1D entity).
            std::vector<int> entities;
            std::string where = file.string();
            if (request.name.empty()) {
                gmsh::vectorpair dim_tags;
                gmsh::model::getEntities(dim_tags, 1);
                for (const auto& dt : dim_tags) entities.push_back(dt.second);
            } else {
                const auto it = std::find_if(groups.begin(), groups.end(), [&](const auto& g) {
                    return g.name == request.name ||
                           (g.name.empty() && std::to_string(g.tag) == request.name);
                });
                if (it == groups.end()) {
                    throw GeometryError(file.string() + ": no 1D physical group \"" + request.name +
                                        "\"; " + describe_groups(groups));
                }
                gmsh::model::getEntitiesForPhysicalGroup(1, it->tag, entities);
                where += ": group \"" + request.name + "\"";
            }
            std::sort(entities.begin(), entities.end());
            if (entities.empty()) throw GeometryError(where + ": no curves (1D entities)");

            const PieceSet set = mesh ? mesh_pieces(entities, where, scale, tolerance)
                                      : cad_pieces(entities, scale, tolerance);
            if (set.edges.empty()) {
                throw GeometryError(where + ": no 1D line elements (is the file meshed in 1D?)");
            }
            const std::vector<Chain> chains = chains_of(set, where, mesh);
            double spheres = 0.0;  // estimated, for request.max_spheres
            for (std::size_t c = 0; c < chains.size(); ++c) {
                const Chain& chain = chains[c];
                ParametricCurve curve;
                curve.closed = chain.closed;
                curve.label = chain_label(where, c + 1, set, chain, mesh);
                for (std::size_t k = 0; k < chain.edges.size(); ++k) {
                    const CurvePiece& p = set.forward[chain.edges[k]];
                    curve.pieces.push_back(chain.reversed[k] ? reversed(p) : p);
                }
                // Sampled at its pieces' own resolution: the count is known before a fine
                // spacing allocates it.
                spheres +=
                    curve_length(curve, std::numeric_limits<double>::infinity()) / request.spacing +
                    1.0;
                if (spheres > request.max_spheres) {
                    std::ostringstream what;
                    what << curve.label << " at spacing " << request.spacing << " m";
                    throw SphereCountError(what.str(), spheres);
                }
                GmshFiber fiber;
                fiber.chain = discretise(curve, request.spacing, request.fit);
                fiber.request = r;
                fiber.label = curve.label;
                fibers.push_back(std::move(fiber));
            }
        }
    } catch (const std::string& message) {
        throw GeometryError(file.string() + ": gmsh: " + message);
    }
    return fibers;
}

}  // namespace fiberdem::geometry
