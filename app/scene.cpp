// Scene file parsing and validation (DESIGN.md §1, §8; STYLE.md §6). The one place where the
// TOML keys (LIGGGHTS names where LIGGGHTS has them) meet the typed structs of app/scene.hpp.
// Every message starts with the scene path as given, then the full key, the value and what is
// valid: "scene.toml: materials.glass.fiberPoissonsRatio = 0.7: must be in [0, 0.5)".
// The key reference for users is docs/scene.md; keep the two in step.

#include "app/scene.hpp"

#include <toml++/toml.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <limits>
#include <span>
#include <sstream>
#include <string_view>
#include <system_error>
#include <utility>

#include "geometry/gmsh_source.hpp"

namespace fiberdem::app {
namespace {

using KeyList = std::span<const std::string_view>;

// Valid keys per table, in the documented order (the order they are listed in messages).
constexpr auto root_tables =
    std::to_array<std::string_view>({"simulation", "materials", "fibers", "walls", "contacts"});
constexpr auto contacts_keys = std::to_array<std::string_view>({"sphere_sphere", "skin"});
constexpr auto simulation_keys =
    std::to_array<std::string_view>({"duration", "dt", "dt_safety", "output_interval", "gravity",
                                     "bending", "viscous_damping", "checkpoint_interval"});
constexpr auto material_keys = std::to_array<std::string_view>(
    {"density", "fiberStiffnessYM", "fiberPoissonsRatio", "fiberNormalDampingRatio",
     "fiberTangentialDampingRatio", "youngsModulus", "poissonsRatio", "coefficientRestitution",
     "coefficientFriction"});
constexpr auto fiber_keys = std::to_array<std::string_view>(
    {"file", "material", "radius", "spacing", "maxDistanceBond", "keep_original_shape", "fit",
     "fixed_first", "fixed_last", "velocity", "groups", "scale", "rotate", "translate", "copies"});
/// Keys of a [fibers.groups.NAME] table: the fiber properties a physical group may override.
constexpr auto group_keys = std::to_array<std::string_view>(
    {"material", "radius", "spacing", "maxDistanceBond", "keep_original_shape", "fit"});
constexpr auto rotate_keys =
    std::to_array<std::string_view>({"axis", "angle", "euler", "sequence"});
constexpr auto lattice_keys = std::to_array<std::string_view>({"lattice", "step"});
constexpr auto random_keys = std::to_array<std::string_view>(
    {"random", "box", "mesh", "seed", "max_attempts", "allow_fewer"});
constexpr auto wall_keys = std::to_array<std::string_view>(
    {"type", "point", "normal", "material", "file", "groups", "scale", "rotate", "translate",
     "flip_normals", "centre", "axis", "half_size", "velocity", "angular_velocity",
     "rotation_centre"});
constexpr auto plane_wall_keys = std::to_array<std::string_view>(
    {"type", "point", "normal", "material", "velocity", "angular_velocity", "rotation_centre"});
constexpr auto mesh_wall_keys = std::to_array<std::string_view>(
    {"type", "file", "material", "groups", "scale", "rotate", "translate", "flip_normals",
     "velocity", "angular_velocity", "rotation_centre"});
constexpr auto rectangle_wall_keys =
    std::to_array<std::string_view>({"type", "centre", "normal", "axis", "half_size", "material",
                                     "velocity", "angular_velocity", "rotation_centre"});

constexpr double inf = std::numeric_limits<double>::infinity();

// ---------------------------------------------------------------------------------------------
// Formatting of values and keys for messages.

/// Shortest round-trip decimal, fixed notation for exponents in [-4, 16) (as Python's repr),
/// scientific otherwise: 0.0005, 1e-05, 1e+16, 0.7.
std::string format_double(double x) {
    if (std::isnan(x)) return "nan";
    if (std::isinf(x)) return x > 0 ? "inf" : "-inf";
    std::array<char, 64> buf{};
    const auto sci =
        std::to_chars(buf.data(), buf.data() + buf.size(), x, std::chars_format::scientific);
    const std::string scientific(buf.data(), sci.ptr);
    const int exponent = std::stoi(scientific.substr(scientific.find('e') + 1));
    if (exponent < -4 || exponent >= 16) return scientific;
    const auto fixed =
        std::to_chars(buf.data(), buf.data() + buf.size(), x, std::chars_format::fixed);
    return std::string(buf.data(), fixed.ptr);
}

/// A TOML basic string literal: "fiber.txt".
std::string quote(std::string_view s) {
    std::string out = "\"";
    for (const char c : s) {
        switch (c) {
            case '"':
                out += "\\\"";
                break;
            case '\\':
                out += "\\\\";
                break;
            case '\n':
                out += "\\n";
                break;
            case '\t':
                out += "\\t";
                break;
            case '\r':
                out += "\\r";
                break;
            default:
                if (static_cast<unsigned char>(c) < 0x20) {
                    std::array<char, 8> esc{};
                    std::snprintf(esc.data(), esc.size(), "\\u%04X", static_cast<unsigned>(c));
                    out += esc.data();
                } else {
                    out += c;
                }
        }
    }
    return out + "\"";
}

/// A value as the user would write it in TOML (floats keep a decimal point: 2.0, not 2).
std::string format_value(const toml::node& n) {
    if (const auto* f = n.as_floating_point()) {
        std::string s = format_double(f->get());
        if (s.find_first_of(".eni") == std::string::npos) s += ".0";
        return s;
    }
    if (const auto* i = n.as_integer()) return std::to_string(i->get());
    if (const auto* b = n.as_boolean()) return b->get() ? "true" : "false";
    if (const auto* s = n.as_string()) return quote(s->get());
    if (const auto* a = n.as_array()) {
        std::string out = "[";
        for (std::size_t k = 0; k < a->size(); ++k) {
            if (k > 0) out += ", ";
            out += format_value(*a->get(k));
        }
        return out + "]";
    }
    if (n.is_table()) return "{ ... }";
    std::ostringstream os;  // dates and times
    n.visit([&os](const auto& v) { os << v; });
    return os.str();
}

/// A key part as written in TOML: bare when it may be, quoted otherwise.
std::string format_key_part(std::string_view name) {
    const bool bare = !name.empty() && std::all_of(name.begin(), name.end(), [](char c) {
        return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-';
    });
    return bare ? std::string(name) : quote(name);
}

std::string join_key(const std::string& path, std::string_view name) {
    return path.empty() ? format_key_part(name) : path + "." + format_key_part(name);
}

std::string join(KeyList items, std::string_view separator = ", ") {
    std::string out;
    for (std::size_t k = 0; k < items.size(); ++k) {
        if (k > 0) out += separator;
        out += items[k];
    }
    return out;
}

/// Case-insensitive edit distance, for "did you mean" hints.
std::size_t edit_distance(std::string_view a, std::string_view b) {
    std::vector<std::size_t> row(b.size() + 1);
    for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
    for (std::size_t i = 1; i <= a.size(); ++i) {
        std::size_t diagonal = row[0];
        row[0] = i;
        for (std::size_t j = 1; j <= b.size(); ++j) {
            const bool same = std::tolower(static_cast<unsigned char>(a[i - 1])) ==
                              std::tolower(static_cast<unsigned char>(b[j - 1]));
            const std::size_t next = std::min({row[j] + 1, row[j - 1] + 1, diagonal + !same});
            diagonal = row[j];
            row[j] = next;
        }
    }
    return row[b.size()];
}

// ---------------------------------------------------------------------------------------------
// Valid ranges of numbers.

struct Range {
    double lo = -inf;
    bool lo_closed = true;
    double hi = inf;
    bool hi_closed = true;

    bool contains(double x) const {
        return (lo_closed ? x >= lo : x > lo) && (hi_closed ? x <= hi : x < hi);
    }

    /// "> 0 s", "in [0, 0.5)", "" (any finite number).
    std::string describe(std::string_view unit) const {
        const bool has_lo = lo > -inf;
        const bool has_hi = hi < inf;
        std::string s;
        if (has_lo && has_hi) {
            s = std::string("in ") + (lo_closed ? "[" : "(") + format_double(lo) + ", " +
                format_double(hi) + (hi_closed ? "]" : ")");
        } else if (has_lo) {
            s = (lo_closed ? ">= " : "> ") + format_double(lo);
        } else if (has_hi) {
            s = (hi_closed ? "<= " : "< ") + format_double(hi);
        }
        if (!unit.empty()) s += (s.empty() ? "in " : " ") + std::string(unit);
        return s;
    }
};

constexpr Range positive{0.0, false};
constexpr Range non_negative{0.0, true};
constexpr Range poisson_range{0.0, true, 0.5, false};
constexpr Range fraction_range{0.0, false, 1.0, true};  // (0, 1]

/// " > 0 s" with a leading space, or "" for an unrestricted number without unit.
std::string requirement(const Range& range, std::string_view unit) {
    const std::string d = range.describe(unit);
    return d.empty() ? d : " " + d;
}

// ---------------------------------------------------------------------------------------------

class SceneParser {
  public:
    explicit SceneParser(const std::filesystem::path& file)
        : file_(file), name_(file.string()), folder_(file.parent_path()) {}

    Scene parse() {
        const toml::table root = read_document();
        check_root_keys(root);

        Scene scene;
        scene.file = file_;

        const toml::node* simulation = root.get("simulation");
        if (simulation == nullptr) {
            fail("simulation", "missing required table [simulation] (it must give duration)");
        }
        scene.simulation = parse_simulation(table_of(*simulation, "simulation", "[simulation]"));

        parse_materials(root, scene);

        const toml::node* fibers = root.get("fibers");
        const toml::array* fiber_array =
            fibers == nullptr ? nullptr : array_of_tables(*fibers, "fibers");
        if (fiber_array == nullptr || fiber_array->empty()) {
            fail("fibers",
                 "no fiber source; at least one [[fibers]] table (file, material, radius, "
                 "spacing) is required");
        }
        for (std::size_t k = 0; k < fiber_array->size(); ++k) {
            const std::string key = "fibers[" + std::to_string(k) + "]";
            scene.fibers.push_back(
                parse_fiber(table_of(*fiber_array->get(k), key, "[[fibers]]"), key));
        }

        if (const toml::node* walls = root.get("walls")) {
            const toml::array& wall_array = *array_of_tables(*walls, "walls");
            for (std::size_t k = 0; k < wall_array.size(); ++k) {
                const std::string key = "walls[" + std::to_string(k) + "]";
                scene.walls.push_back(
                    parse_wall(table_of(*wall_array.get(k), key, "[[walls]]"), key));
            }
        }
        if (const toml::node* c = root.get("contacts"))
            scene.contacts = parse_contacts(table_of(*c, "contacts", "[contacts]"));
        return scene;
    }

  private:
    std::filesystem::path file_;
    std::string name_;  ///< the scene path as given, the prefix of every message
    std::filesystem::path folder_;
    std::vector<std::string> material_names_;  ///< in order of appearance

    // -- errors ---------------------------------------------------------------------------------

    [[noreturn]] void fail(const std::string& key, const std::string& what) const {
        throw SceneError(name_ + ": " + key + ": " + what);
    }

    [[noreturn]] void fail_value(const std::string& key, const toml::node& value,
                                 const std::string& what) const {
        throw SceneError(name_ + ": " + key + " = " + format_value(value) + ": " + what);
    }

    [[noreturn]] void fail_missing(const std::string& key, const std::string& expected) const {
        fail(key, "missing required key (" + expected + ")");
    }

    // -- reading --------------------------------------------------------------------------------

    toml::table read_document() const {
        std::error_code ec;
        const auto status = std::filesystem::status(file_, ec);
        if (!std::filesystem::exists(status)) {
            throw SceneError(name_ + ": scene file not found");
        }
        if (std::filesystem::is_directory(status)) {
            throw SceneError(name_ + ": is a directory, not a scene file");
        }
        std::ifstream in(file_, std::ios::binary);
        if (!in) {
            throw SceneError(name_ + ": cannot open scene file: " + std::strerror(errno));
        }
        std::ostringstream content;
        content << in.rdbuf();
        if (in.bad()) {
            throw SceneError(name_ + ": cannot read scene file: " + std::strerror(errno));
        }
        const std::string text = content.str();
        try {
            return toml::parse(std::string_view(text), std::string_view(name_));
        } catch (const toml::parse_error& e) {
            throw SceneError(name_ + ":" + std::to_string(e.source().begin.line) + ":" +
                             std::to_string(e.source().begin.column) +
                             ": TOML syntax error: " + std::string(e.description()));
        }
    }

    /// Every key of `table` must be one of `valid`; otherwise the error lists them.
    void check_keys(const toml::table& table, const std::string& path, KeyList valid,
                    std::string_view what = "key") const {
        // Report the first unknown key in the file (toml++ iterates in key order).
        const toml::key* unknown = nullptr;
        for (const auto& [key, value] : table) {
            if (std::find(valid.begin(), valid.end(), key.str()) != valid.end()) continue;
            const auto& p = key.source().begin;
            if (unknown == nullptr || p.line < unknown->source().begin.line ||
                (p.line == unknown->source().begin.line &&
                 p.column < unknown->source().begin.column)) {
                unknown = &key;
            }
        }
        if (unknown != nullptr) {
            const std::string_view name = unknown->str();
            std::string message = "unknown " + std::string(what);
            std::string_view best;
            std::size_t best_distance = std::numeric_limits<std::size_t>::max();
            for (const std::string_view candidate : valid) {
                const std::size_t d = edit_distance(name, candidate);
                if (d < best_distance) {
                    best_distance = d;
                    best = candidate;
                }
            }
            if (best_distance <= std::max<std::size_t>(2, name.size() / 4)) {
                message += " (did you mean " + std::string(best) + "?)";
            }
            message += "; valid " + std::string(what) + "s: " + join(valid);
            fail(join_key(path, name), message);
        }
    }

    /// A key written above the first table header is the usual slip; say where it belongs.
    void check_root_keys(const toml::table& root) const {
        for (const auto& [key, value] : root) {
            const std::string_view name = key.str();
            if (std::find(root_tables.begin(), root_tables.end(), name) != root_tables.end() ||
                value.is_table()) {
                continue;
            }
            std::string home;
            const auto in = [name](KeyList keys) {
                return std::find(keys.begin(), keys.end(), name) != keys.end();
            };
            if (in(simulation_keys)) home = " (it belongs in [simulation])";
            if (in(material_keys)) home = " (it belongs in a [materials.NAME] table)";
            if (in(fiber_keys)) home = " (it belongs in a [[fibers]] table)";
            if (in(wall_keys) && home.empty()) home = " (it belongs in a [[walls]] table)";
            if (in(contacts_keys) && home.empty()) home = " (it belongs in [contacts])";
            fail(format_key_part(name),
                 "key outside any table" + home + "; valid top-level tables: " + join(root_tables));
        }
        check_keys(root, "", root_tables, "top-level table");
    }

    const toml::table& table_of(const toml::node& node, const std::string& key,
                                std::string_view header) const {
        const toml::table* t = node.as_table();
        if (t == nullptr) {
            fail_value(key, node, "must be a table (" + std::string(header) + ")");
        }
        return *t;
    }

    const toml::array* array_of_tables(const toml::node& node, const std::string& key) const {
        const toml::array* a = node.as_array();
        if (a == nullptr) {
            if (node.is_table()) {
                fail(key, "must be an array of tables: write [[" + key + "]], not [" + key + "]");
            }
            fail_value(key, node, "must be an array of tables ([[" + key + "]])");
        }
        return a;
    }

    double check_number(const toml::node& node, const std::string& key, const Range& range,
                        std::string_view unit) const {
        double x = 0.0;
        if (const auto* i = node.as_integer()) {
            x = static_cast<double>(i->get());
        } else if (const auto* f = node.as_floating_point()) {
            x = f->get();
        } else {
            fail_value(key, node, "must be a number" + requirement(range, unit));
        }
        if (!std::isfinite(x)) {
            fail_value(key, node, "must be a finite number" + requirement(range, unit));
        }
        if (!range.contains(x)) fail_value(key, node, "must be" + requirement(range, unit));
        return x;
    }

    std::optional<double> number(const toml::table& t, const std::string& path,
                                 std::string_view name, const Range& range,
                                 std::string_view unit) const {
        const toml::node* n = t.get(name);
        if (n == nullptr) return std::nullopt;
        return check_number(*n, join_key(path, name), range, unit);
    }

    double required_number(const toml::table& t, const std::string& path, std::string_view name,
                           const Range& range, std::string_view unit) const {
        const auto x = number(t, path, name, range, unit);
        if (!x) fail_missing(join_key(path, name), "a number" + requirement(range, unit));
        return *x;
    }

    std::optional<std::string> text(const toml::table& t, const std::string& path,
                                    std::string_view name, std::string_view expected) const {
        const toml::node* n = t.get(name);
        if (n == nullptr) return std::nullopt;
        const auto* s = n->as_string();
        if (s == nullptr || s->get().empty()) {
            fail_value(join_key(path, name), *n, "must be " + std::string(expected));
        }
        return s->get();
    }

    std::string required_string(const toml::table& t, const std::string& path,
                                std::string_view name, std::string_view expected) const {
        const auto s = text(t, path, name, expected);
        if (!s) fail_missing(join_key(path, name), std::string(expected));
        return *s;
    }

    /// One of `choices` (a string); returns its index.
    std::optional<std::size_t> choice(const toml::table& t, const std::string& path,
                                      std::string_view name, KeyList choices) const {
        const toml::node* n = t.get(name);
        if (n == nullptr) return std::nullopt;
        std::string valid;
        for (std::size_t k = 0; k < choices.size(); ++k) {
            valid += (k > 0 ? ", " : "") + quote(choices[k]);
        }
        if (const auto* s = n->as_string()) {
            const auto it = std::find(choices.begin(), choices.end(), s->get());
            if (it != choices.end()) return static_cast<std::size_t>(it - choices.begin());
        }
        fail_value(join_key(path, name), *n, "must be one of " + valid);
    }

    /// true/false or "on"/"off".
    std::optional<bool> on_off(const toml::table& t, const std::string& path,
                               std::string_view name) const {
        const toml::node* n = t.get(name);
        if (n == nullptr) return std::nullopt;
        if (const auto* b = n->as_boolean()) return b->get();
        if (const auto* s = n->as_string()) {
            if (s->get() == "on") return true;
            if (s->get() == "off") return false;
        }
        fail_value(join_key(path, name), *n, "must be true, false, \"on\" or \"off\"");
    }

    /// An integer >= 0 that fits an int.
    std::optional<int> count(const toml::table& t, const std::string& path,
                             std::string_view name) const {
        const toml::node* n = t.get(name);
        if (n == nullptr) return std::nullopt;
        const auto* i = n->as_integer();
        if (i == nullptr || i->get() < 0 || i->get() > std::numeric_limits<int>::max()) {
            fail_value(join_key(path, name), *n, "must be an integer >= 0");
        }
        return static_cast<int>(i->get());
    }

    std::optional<Vec3> vec3(const toml::table& t, const std::string& path, std::string_view name,
                             std::string_view unit) const {
        const toml::node* n = t.get(name);
        if (n == nullptr) return std::nullopt;
        const std::string key = join_key(path, name);
        const std::string expected =
            "must be an array of 3 finite numbers" +
            (unit.empty() ? std::string() : " [" + std::string(unit) + "]");
        const auto* a = n->as_array();
        if (a == nullptr || a->size() != 3) fail_value(key, *n, expected);
        Vec3 v;
        for (int k = 0; k < 3; ++k) {
            const toml::node& e = *a->get(static_cast<std::size_t>(k));
            if (const auto* i = e.as_integer()) {
                v[k] = static_cast<double>(i->get());
            } else if (const auto* f = e.as_floating_point()) {
                v[k] = f->get();
            } else {
                fail_value(key, *n, expected);
            }
            if (!std::isfinite(v[k])) fail_value(key, *n, expected);
        }
        return v;
    }

    Vec3 required_vec3(const toml::table& t, const std::string& path, std::string_view name,
                       std::string_view unit) const {
        const auto v = vec3(t, path, name, unit);
        if (!v) {
            fail_missing(join_key(path, name),
                         "an array of 3 finite numbers" +
                             (unit.empty() ? std::string() : " [" + std::string(unit) + "]"));
        }
        return *v;
    }

    /// Index into Scene::materials of the material named by `name`.
    int material_index(const toml::table& t, const std::string& path) const {
        const std::string name = required_string(t, path, "material", "a material name");
        const auto it = std::find(material_names_.begin(), material_names_.end(), name);
        if (it == material_names_.end()) {
            std::string defined;
            for (std::size_t k = 0; k < material_names_.size(); ++k) {
                defined += (k > 0 ? ", " : "") + format_key_part(material_names_[k]);
            }
            fail_value(join_key(path, "material"), *t.get("material"),
                       "no such material; defined materials: " + defined);
        }
        return static_cast<int>(it - material_names_.begin());
    }

    // -- tables ---------------------------------------------------------------------------------

    SimulationSpec parse_simulation(const toml::table& t) const {
        const std::string path = "simulation";
        check_keys(t, path, simulation_keys);
        SimulationSpec s;
        s.duration = required_number(t, path, "duration", positive, "s");
        if (const toml::node* dt = t.get("dt")) {
            if (const auto* str = dt->as_string()) {
                if (str->get() != "auto") {
                    fail_value("simulation.dt", *dt, "must be a number > 0 s or \"auto\"");
                }
            } else if (dt->is_number()) {
                s.dt = check_number(*dt, "simulation.dt", positive, "s");
            } else {
                fail_value("simulation.dt", *dt, "must be a number > 0 s or \"auto\"");
            }
        }
        s.dt_safety = number(t, path, "dt_safety", fraction_range, "").value_or(s.dt_safety);
        s.output_interval =
            number(t, path, "output_interval", non_negative, "s").value_or(s.output_interval);
        s.checkpoint_interval = number(t, path, "checkpoint_interval", non_negative, "s")
                                    .value_or(s.checkpoint_interval);
        s.gravity = vec3(t, path, "gravity", "m/s^2").value_or(s.gravity);
        s.bending = on_off(t, path, "bending").value_or(s.bending);
        s.viscous_damping =
            number(t, path, "viscous_damping", non_negative, "1/s").value_or(s.viscous_damping);
        return s;
    }

    void parse_materials(const toml::table& root, Scene& scene) {
        const toml::node* node = root.get("materials");
        if (node == nullptr) {
            fail("materials",
                 "no material defined; at least one [materials.NAME] table is required");
        }
        const toml::table& materials = table_of(*node, "materials", "[materials.NAME]");

        // toml++ keeps tables sorted by key; restore the order of appearance in the file.
        std::vector<std::pair<std::string, const toml::node*>> entries;
        for (const auto& [key, value] : materials) entries.emplace_back(key.str(), &value);
        std::stable_sort(entries.begin(), entries.end(), [](const auto& a, const auto& b) {
            const auto& pa = a.second->source().begin;
            const auto& pb = b.second->source().begin;
            return pa.line != pb.line ? pa.line < pb.line : pa.column < pb.column;
        });
        if (entries.empty()) {
            fail("materials",
                 "no material defined; at least one [materials.NAME] table is required");
        }

        for (const auto& [name, value] : entries) {
            const std::string path = join_key("materials", name);
            if (name.empty()) fail(path, "a material name must not be empty");
            const toml::table& t = table_of(*value, path, "[" + path + "]");
            check_keys(t, path, material_keys);

            MaterialSpec m;
            m.name = name;
            m.density = required_number(t, path, "density", positive, "kg/m^3");
            m.fiber.Y = required_number(t, path, "fiberStiffnessYM", positive, "Pa");
            m.fiber.nu = required_number(t, path, "fiberPoissonsRatio", poisson_range, "");
            m.fiber.D_n =
                number(t, path, "fiberNormalDampingRatio", non_negative, "").value_or(0.0);
            m.fiber.D_t =
                number(t, path, "fiberTangentialDampingRatio", non_negative, "").value_or(0.0);
            m.contact.E = number(t, path, "youngsModulus", positive, "Pa").value_or(m.fiber.Y);
            m.contact.nu = number(t, path, "poissonsRatio", poisson_range, "").value_or(m.fiber.nu);
            m.contact.e =
                number(t, path, "coefficientRestitution", fraction_range, "").value_or(0.5);
            m.contact.mu = number(t, path, "coefficientFriction", non_negative, "").value_or(0.5);

            material_names_.push_back(name);
            scene.materials.push_back(m);
        }
    }

    /// A file key: resolved against the scene's folder; it must exist and not be a folder.
    std::filesystem::path existing_file(const toml::table& t, const std::string& path,
                                        std::string_view name, std::string_view expected) const {
        const std::string given = required_string(t, path, name, expected);
        std::filesystem::path file(given);
        if (file.is_relative()) file = folder_ / file;
        std::error_code ec;
        const auto status = std::filesystem::status(file, ec);
        const std::string key = join_key(path, name);
        if (!std::filesystem::exists(status)) {
            fail_value(key, *t.get(name),
                       "file not found: " + file.string() +
                           " (relative paths are resolved against the scene file's folder)");
        }
        if (std::filesystem::is_directory(status)) {
            fail_value(key, *t.get(name), file.string() + " is a directory, not a geometry file");
        }
        // A device or a pipe (/dev/zero, /dev/stdin) would be read for ever.
        if (!std::filesystem::is_regular_file(status)) {
            fail_value(key, *t.get(name),
                       file.string() + " is not a regular file (a device, pipe or socket)");
        }
        return file;
    }

    /// maxDistanceBond of a fiber source or group with spacing s_0: `given` if set, else
    /// `inherited`, else 1.1 s_0; checked against DESIGN.md §3.1: s_0 < maxDistanceBond < 2 s_0
    /// (the next-but-one sphere of a straight chain), or bonds do not form / skip a sphere.
    double max_distance_bond(const toml::table& t, const std::string& path, double s_0,
                             std::optional<double> inherited) const {
        const std::string range = "(spacing, 2 * spacing) = (" + format_double(s_0) + ", " +
                                  format_double(2.0 * s_0) + ") m";
        const std::string valid = "must be in " + range;
        double s_max = inherited.value_or(1.1 * s_0);
        if (const toml::node* n = t.get("maxDistanceBond")) {
            const auto* i = n->as_integer();
            const auto* x = n->as_floating_point();
            if (i != nullptr) s_max = static_cast<double>(i->get());
            if (x != nullptr) s_max = x->get();
            if ((i == nullptr && x == nullptr) || !std::isfinite(s_max)) {
                fail_value(path + ".maxDistanceBond", *n, "must be a finite number in " + range);
            }
        }
        const std::string stated = path + ".maxDistanceBond = " + format_double(s_max) + " m";
        if (s_max <= s_0) {
            throw SceneError(name_ + ": " + stated + " <= spacing = " + format_double(s_0) +
                             " m: no bond would form; " + valid);
        }
        if (s_max >= 2.0 * s_0) {
            throw SceneError(name_ + ": " + stated + " >= 2 * spacing = " +
                             format_double(2.0 * s_0) + " m: bonds would skip a sphere; " + valid);
        }
        return s_max;
    }

    std::optional<geometry::Fit> fit_of(const toml::table& t, const std::string& path) const {
        constexpr std::array<std::string_view, 2> fits{"spacing", "length"};
        const auto k = choice(t, path, "fit", fits);
        if (!k) return std::nullopt;
        return *k == 0 ? geometry::Fit::spacing : geometry::Fit::length;
    }

    /// rotate = { axis = [x, y, z], angle = rad } or { euler = [a, b, c], sequence = "ZYX" }.
    Quat rotation_of(const toml::table& t, const std::string& path) const {
        const toml::node* n = t.get("rotate");
        if (n == nullptr) return Quat::Identity();
        const std::string key = path + ".rotate";
        const toml::table& r = table_of(*n, key,
                                        "rotate = { axis = [x, y, z], angle = rad } or "
                                        "{ euler = [a, b, c], sequence = \"ZYX\" }");
        check_keys(r, key, rotate_keys);
        const bool axis_angle = r.contains("axis") || r.contains("angle");
        const bool euler = r.contains("euler") || r.contains("sequence");
        if (axis_angle == euler) {
            fail(key, "give either axis and angle [rad], or euler [rad] (and sequence)");
        }
        if (axis_angle) {
            const Vec3 axis = required_vec3(r, key, "axis", "");
            if (!(axis.norm() > 0.0)) {
                fail_value(key + ".axis", *r.get("axis"), "must be a nonzero vector");
            }
            const double angle = required_number(r, key, "angle", Range{}, "rad");
            return geometry::rotation_axis_angle(axis, angle);
        }
        const Vec3 angles = required_vec3(r, key, "euler", "rad");
        const std::string sequence = text(r, key, "sequence",
                                          "a sequence of three axes such as "
                                          "\"ZYX\"")
                                         .value_or("ZYX");
        const auto q = geometry::rotation_euler(sequence, angles);
        if (!q) {
            fail_value(key + ".sequence", *r.get("sequence"),
                       "must be three of X, Y, Z with no axis twice in a row (intrinsic "
                       "rotations: \"ZYX\", \"XYZ\", \"ZXZ\", ...)");
        }
        return *q;
    }

    geometry::Placement placement_of(const toml::table& t, const std::string& path) const {
        geometry::Placement p;
        p.scale = number(t, path, "scale", positive, "").value_or(1.0);
        p.rotation = rotation_of(t, path);
        p.translation = vec3(t, path, "translate", "m").value_or(Vec3::Zero());
        return p;
    }

    /// A positive integer (copies, tries).
    std::size_t positive_count(const toml::table& t, const std::string& path,
                               std::string_view name) const {
        const toml::node* n = t.get(name);
        const auto* i = n->as_integer();
        if (i == nullptr || i->get() < 1 || i->get() > std::numeric_limits<int>::max()) {
            fail_value(join_key(path, name), *n, "must be an integer >= 1");
        }
        return static_cast<std::size_t>(i->get());
    }

    CopiesSpec copies_of(const toml::table& t, const std::string& path) const {
        CopiesSpec c;
        const toml::node* n = t.get("copies");
        if (n == nullptr) return c;
        const std::string key = path + ".copies";
        const toml::table& ct = table_of(*n, key,
                                         "copies = { lattice = [nx, ny, nz], step = [dx, dy, dz] "
                                         "} or { random = N, box = [[lo], [hi]] } or "
                                         "{ random = N, mesh = \"file\" }");
        if (ct.contains("lattice") == ct.contains("random")) {
            fail(key,
                 "give either lattice = [nx, ny, nz] (with step) or random = N (with box or "
                 "mesh)");
        }
        if (ct.contains("lattice")) {
            check_keys(ct, key, lattice_keys);
            c.kind = CopiesSpec::Kind::lattice;
            const toml::node& l = *ct.get("lattice");
            const auto* a = l.as_array();
            const std::string expected =
                "must be an array of 3 integers >= 1 (copies along x, y, z)";
            if (a == nullptr || a->size() != 3) fail_value(key + ".lattice", l, expected);
            for (std::size_t k = 0; k < 3; ++k) {
                const auto* i = a->get(k)->as_integer();
                if (i == nullptr || i->get() < 1 || i->get() > 1000000)
                    fail_value(key + ".lattice", l, expected);
                c.lattice[k] = static_cast<int>(i->get());
            }
            c.step = required_vec3(ct, key, "step", "m");
            return c;
        }
        check_keys(ct, key, random_keys);
        c.kind = CopiesSpec::Kind::random;
        c.count = positive_count(ct, key, "random");
        if (ct.contains("box") == ct.contains("mesh")) {
            fail(key,
                 "random copies need a region: box = [[x0, y0, z0], [x1, y1, z1]] [m] or "
                 "mesh = \"closed surface (.stl, .msh, .geo)\"");
        }
        if (const toml::node* b = ct.get("box")) {
            const std::string expected =
                "must be [[x0, y0, z0], [x1, y1, z1]] [m] with x0 < x1, y0 < y1, z0 < z1";
            const auto* a = b->as_array();
            if (a == nullptr || a->size() != 2 || !a->get(0)->is_array() ||
                !a->get(1)->is_array()) {
                fail_value(key + ".box", *b, expected);
            }
            toml::table corners;
            corners.insert("lo", *a->get(0)->as_array());
            corners.insert("hi", *a->get(1)->as_array());
            const auto lo = vec3(corners, key + ".box", "lo", "m");
            const auto hi = vec3(corners, key + ".box", "hi", "m");
            if (!((lo->array() < hi->array()).all())) fail_value(key + ".box", *b, expected);
            c.box_lo = *lo;
            c.box_hi = *hi;
        } else {
            c.mesh = existing_file(ct, key, "mesh", "a closed surface mesh (.stl, .msh, .geo)");
        }
        if (const toml::node* seed = ct.get("seed")) {
            const auto* i = seed->as_integer();
            if (i == nullptr || i->get() < 0)
                fail_value(key + ".seed", *seed, "must be an integer >= 0");
            c.seed = static_cast<std::uint64_t>(i->get());
        }
        if (ct.contains("max_attempts")) c.max_attempts = positive_count(ct, key, "max_attempts");
        c.allow_fewer = on_off(ct, key, "allow_fewer").value_or(false);
        return c;
    }

    /// The fiber properties of a group table `g` at `path`, defaulting to the source's `base`.
    FiberGroupSpec group_of(const toml::table& g, const std::string& path,
                            const FiberGroupSpec& base, bool base_complete,
                            std::optional<double> base_s_max) const {
        check_keys(g, path, group_keys);
        FiberGroupSpec f = base;
        f.key = path;
        const std::string here = base_complete ? "" : " (here or in the [[fibers]] table)";
        if (g.contains("material")) {
            f.material = material_index(g, path);
        } else if (!base_complete && base.material < 0) {
            fail_missing(path + ".material", "a material name" + here);
        }
        const auto radius = number(g, path, "radius", positive, "m");
        if (!radius && base.radius <= 0.0) fail_missing(path + ".radius", "a number > 0 m" + here);
        f.radius = radius.value_or(base.radius);
        const auto spacing = number(g, path, "spacing", positive, "m");
        if (!spacing && base.spacing <= 0.0) {
            fail_missing(path + ".spacing", "a number > 0 m" + here);
        }
        f.spacing = spacing.value_or(base.spacing);
        // A group with its own spacing gets its own default maxDistanceBond.
        f.max_distance_bond =
            max_distance_bond(g, path, f.spacing, spacing ? std::nullopt : base_s_max);
        f.keep_original_shape =
            on_off(g, path, "keep_original_shape").value_or(f.keep_original_shape);
        f.fit = fit_of(g, path).value_or(f.fit);
        return f;
    }

    std::vector<FiberGroupSpec> groups_of(const toml::table& t, const std::string& path,
                                          const FiberGroupSpec& base, bool base_complete,
                                          std::optional<double> base_s_max) const {
        const toml::node* n = t.get("groups");
        const std::string key = path + ".groups";
        std::vector<FiberGroupSpec> groups;
        if (const auto* a = n->as_array()) {
            if (a->empty()) fail_value(key, *n, "must name at least one physical group");
            for (std::size_t k = 0; k < a->size(); ++k) {
                const auto* name = a->get(k)->as_string();
                if (name == nullptr || name->get().empty()) {
                    fail_value(key, *n, "must be an array of physical group names (strings)");
                }
                FiberGroupSpec g = base;
                g.name = name->get();
                g.key = key + "[" + std::to_string(k) + "]";
                for (const auto& other : groups) {
                    if (other.name == g.name) fail_value(key, *n, "names \"" + g.name + "\" twice");
                }
                groups.push_back(g);
            }
            return groups;
        }
        const toml::table& gt =
            table_of(*n, key, "groups = [\"name\", ...] or [" + key + ".NAME] tables");
        // toml++ keeps tables sorted by key; restore the order of appearance in the file.
        std::vector<std::pair<std::string, const toml::node*>> entries;
        for (const auto& [name, value] : gt) entries.emplace_back(name.str(), &value);
        std::stable_sort(entries.begin(), entries.end(), [](const auto& a, const auto& b) {
            const auto& pa = a.second->source().begin;
            const auto& pb = b.second->source().begin;
            return pa.line != pb.line ? pa.line < pb.line : pa.column < pb.column;
        });
        if (entries.empty()) fail(key, "must name at least one physical group");
        for (const auto& [name, value] : entries) {
            const std::string group_path = join_key(key, name);
            if (name.empty()) fail(group_path, "a physical group name must not be empty");
            FiberGroupSpec g = group_of(table_of(*value, group_path, "[" + group_path + "]"),
                                        group_path, base, base_complete, base_s_max);
            g.name = name;
            groups.push_back(g);
        }
        return groups;
    }

    FiberSpec parse_fiber(const toml::table& t, const std::string& path) const {
        check_keys(t, path, fiber_keys);
        FiberSpec f;
        f.key = path;
        f.file = existing_file(t, path, "file", "a path to a curve file or a gmsh .geo/.msh file");
        const bool gmsh = geometry::is_gmsh_file(f.file);
        const toml::node* groups = t.get("groups");
        if (groups != nullptr && !gmsh) {
            fail(path + ".groups", "physical groups are for gmsh files (.geo, .msh); " +
                                       f.file.string() + " is read as a curve file");
        }
        // With [fibers.groups.NAME] tables, each group may give its own material, radius and
        // spacing; the source's are then defaults and not required.
        const bool group_tables = groups != nullptr && groups->is_table();
        FiberGroupSpec base;
        base.material = -1;
        if (!group_tables || t.contains("material")) base.material = material_index(t, path);
        if (group_tables) {
            base.radius = number(t, path, "radius", positive, "m").value_or(0.0);
            base.spacing = number(t, path, "spacing", positive, "m").value_or(0.0);
        } else {
            base.radius = required_number(t, path, "radius", positive, "m");
            base.spacing = required_number(t, path, "spacing", positive, "m");
        }
        std::optional<double> base_s_max;
        if (base.spacing > 0.0) {
            base.max_distance_bond = max_distance_bond(t, path, base.spacing, std::nullopt);
            if (t.contains("maxDistanceBond")) base_s_max = base.max_distance_bond;
        } else if (t.contains("maxDistanceBond")) {
            fail(path + ".maxDistanceBond", "needs spacing in the same table");
        }
        base.keep_original_shape = on_off(t, path, "keep_original_shape").value_or(false);
        base.fit = fit_of(t, path).value_or(geometry::Fit::spacing);

        f.material = std::max(base.material, 0);
        f.radius = base.radius;
        f.spacing = base.spacing;
        f.max_distance_bond = base.max_distance_bond;
        f.keep_original_shape = base.keep_original_shape;
        f.fit = base.fit;
        if (groups != nullptr) {
            f.groups = groups_of(t, path, base, !group_tables, base_s_max);
        } else if (gmsh) {
            base.key = path;
            f.groups.push_back(base);  // every curve of the file
        }
        f.fixed_first = count(t, path, "fixed_first").value_or(0);
        f.fixed_last = count(t, path, "fixed_last").value_or(0);
        f.velocity = vec3(t, path, "velocity", "m/s").value_or(Vec3::Zero());
        f.placement = placement_of(t, path);
        f.copies = copies_of(t, path);
        return f;
    }

    WallSpec parse_wall(const toml::table& t, const std::string& path) const {
        check_keys(t, path, wall_keys);
        WallSpec w;
        w.key = path;
        constexpr std::array<std::string_view, 3> types{"plane", "mesh", "rectangle"};
        const auto type = choice(t, path, "type", types);
        if (!type) fail_missing(path + ".type", "one of \"plane\", \"mesh\", \"rectangle\"");
        parse_motion(t, path, w);
        if (*type == 1) return parse_mesh_wall(t, path, w);
        if (*type == 2) return parse_rectangle_wall(t, path, w);
        check_type_keys(t, path, plane_wall_keys, "plane");
        w.point = required_vec3(t, path, "point", "m");
        const Vec3 normal = required_vec3(t, path, "normal", "");
        const double length = normal.stableNorm();
        if (!(length > 0.0) || !std::isfinite(length)) {
            fail_value(path + ".normal", *t.get("normal"), "must be a nonzero finite vector");
        }
        w.normal = normal / length;
        w.material = material_index(t, path);
        return w;
    }

    /// velocity, angular_velocity, rotation_centre: the prescribed motion of any wall.
    void parse_motion(const toml::table& t, const std::string& path, WallSpec& w) const {
        w.velocity = vec3(t, path, "velocity", "m/s").value_or(Vec3::Zero());
        w.angular_velocity = vec3(t, path, "angular_velocity", "rad/s").value_or(Vec3::Zero());
        w.rotation_centre = vec3(t, path, "rotation_centre", "m");
    }

    /// A unit vector from a nonzero finite one.
    Vec3 unit_vec3(const toml::table& t, const std::string& path, std::string_view name) const {
        const Vec3 v = required_vec3(t, path, name, "");
        const double length = v.stableNorm();
        if (!(length > 0.0) || !std::isfinite(length)) {
            fail_value(join_key(path, name), *t.get(name), "must be a nonzero finite vector");
        }
        return v / length;
    }

    /// type = "rectangle": a bounded plane (a two-sided plate) with centre, normal, the in-plane
    /// axis of its first half size, and the two half sizes.
    WallSpec parse_rectangle_wall(const toml::table& t, const std::string& path, WallSpec w) const {
        check_type_keys(t, path, rectangle_wall_keys, "rectangle");
        w.type = WallSpec::Type::rectangle;
        w.point = required_vec3(t, path, "centre", "m");
        w.normal = unit_vec3(t, path, "normal");
        // Default axis: the world axis most nearly in the plane, projected onto it.
        Vec3 axis = Vec3::Zero();
        if (t.get("axis") != nullptr) {
            axis = unit_vec3(t, path, "axis");
        } else {
            Eigen::Index k = 0;
            w.normal.cwiseAbs().minCoeff(&k);
            axis = Vec3::Unit(k);
        }
        axis -= axis.dot(w.normal) * w.normal;
        if (axis.norm() < 1e-6) {
            fail_value(path + ".axis", *t.get("axis"),
                       "must not be parallel to the normal (it gives the direction of "
                       "half_size[0] in the plane)");
        }
        w.axis = axis.normalized();
        const toml::node* h = t.get("half_size");
        const std::string expected = "must be an array of 2 numbers > 0 [m]";
        if (h == nullptr) fail_missing(path + ".half_size", "an array of 2 numbers > 0 [m]");
        const auto* a = h->as_array();
        if (a == nullptr || a->size() != 2) fail_value(path + ".half_size", *h, expected);
        double half[2] = {0.0, 0.0};
        for (std::size_t k = 0; k < 2; ++k) {
            const toml::node& e = *a->get(k);
            if (const auto* i = e.as_integer())
                half[k] = static_cast<double>(i->get());
            else if (const auto* f = e.as_floating_point())
                half[k] = f->get();
            else
                fail_value(path + ".half_size", *h, expected);
            if (!std::isfinite(half[k]) || !(half[k] > 0.0))
                fail_value(path + ".half_size", *h, expected);
        }
        w.half_u = half[0];
        w.half_v = half[1];
        w.material = material_index(t, path);
        return w;
    }

    ContactsSpec parse_contacts(const toml::table& t) const {
        const std::string path = "contacts";
        check_keys(t, path, contacts_keys);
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
                fail_value("contacts.sphere_sphere", *n,
                           "must be \"auto\", true, false, \"on\" or \"off\"");
            }
        }
        c.skin = number(t, path, "skin", positive, "m");
        return c;
    }

    /// Keys valid for walls but not for this wall type.
    void check_type_keys(const toml::table& t, const std::string& path, KeyList valid,
                         std::string_view type) const {
        for (const auto& [key, value] : t) {
            if (std::find(valid.begin(), valid.end(), key.str()) != valid.end()) continue;
            fail(join_key(path, key.str()), "not a key of type = \"" + std::string(type) +
                                                "\" walls; valid keys: " + join(valid));
        }
    }

    /// type = "mesh": a triangle mesh from a file, placed like a fiber source.
    WallSpec parse_mesh_wall(const toml::table& t, const std::string& path, WallSpec w) const {
        check_type_keys(t, path, mesh_wall_keys, "mesh");
        w.type = WallSpec::Type::mesh;
        w.file = existing_file(t, path, "file", "a path to a mesh file (.stl, .msh, .geo)");
        w.material = material_index(t, path);
        if (const toml::node* g = t.get("groups")) {
            const auto* a = g->as_array();
            const std::string expected = "must be an array of 2D physical group names (strings)";
            if (a == nullptr || a->empty()) fail_value(path + ".groups", *g, expected);
            for (std::size_t k = 0; k < a->size(); ++k) {
                const auto* name = a->get(k)->as_string();
                if (name == nullptr || name->get().empty())
                    fail_value(path + ".groups", *g, expected);
                w.groups.push_back(name->get());
            }
        }
        w.placement = placement_of(t, path);
        w.flip_normals = on_off(t, path, "flip_normals").value_or(false);
        return w;
    }
};

}  // namespace

Scene load_scene(const std::filesystem::path& file) { return SceneParser(file).parse(); }

std::vector<std::pair<std::string, std::vector<std::string>>> scene_keys() {
    const auto strings = [](KeyList keys) {
        return std::vector<std::string>(keys.begin(), keys.end());
    };
    return {{"simulation", strings(simulation_keys)}, {"materials.NAME", strings(material_keys)},
            {"fibers", strings(fiber_keys)},          {"walls", strings(wall_keys)},
            {"contacts", strings(contacts_keys)},     {"copies", strings(random_keys)}};
}

}  // namespace fiberdem::app
