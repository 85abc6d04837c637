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

namespace fiberdem::app {
namespace {

using KeyList = std::span<const std::string_view>;

// Valid keys per table, in the documented order (the order they are listed in messages).
constexpr auto root_tables =
    std::to_array<std::string_view>({"simulation", "materials", "fibers", "walls"});
constexpr auto simulation_keys = std::to_array<std::string_view>(
    {"duration", "dt", "dt_safety", "output_interval", "gravity", "bending", "viscous_damping"});
constexpr auto material_keys = std::to_array<std::string_view>(
    {"density", "fiberStiffnessYM", "fiberPoissonsRatio", "fiberNormalDampingRatio",
     "fiberTangentialDampingRatio", "youngsModulus", "poissonsRatio", "coefficientRestitution",
     "coefficientFriction"});
constexpr auto fiber_keys = std::to_array<std::string_view>(
    {"file", "material", "radius", "spacing", "maxDistanceBond", "keep_original_shape", "fit",
     "fixed_first", "fixed_last", "velocity"});
constexpr auto wall_keys = std::to_array<std::string_view>({"type", "point", "normal", "material"});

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

    FiberSpec parse_fiber(const toml::table& t, const std::string& path) const {
        check_keys(t, path, fiber_keys);
        FiberSpec f;
        f.key = path;

        const std::string file = required_string(t, path, "file", "a path to a curve file");
        f.file = std::filesystem::path(file);
        if (f.file.is_relative()) f.file = folder_ / f.file;
        std::error_code ec;
        const auto status = std::filesystem::status(f.file, ec);
        if (!std::filesystem::exists(status)) {
            fail_value(path + ".file", *t.get("file"),
                       "file not found: " + f.file.string() +
                           " (relative paths are resolved against the scene file's folder)");
        }
        if (std::filesystem::is_directory(status)) {
            fail_value(path + ".file", *t.get("file"),
                       f.file.string() + " is a directory, not a geometry file");
        }

        f.material = material_index(t, path);
        f.radius = required_number(t, path, "radius", positive, "m");
        f.spacing = required_number(t, path, "spacing", positive, "m");

        // DESIGN.md §3.1: s_0 < maxDistanceBond < 2 s_0 (the next-but-one sphere of a straight
        // chain), or bonds do not form / skip a sphere.
        const double s_0 = f.spacing;
        const std::string range = "(spacing, 2 * spacing) = (" + format_double(s_0) + ", " +
                                  format_double(2.0 * s_0) + ") m";
        const std::string valid = "must be in " + range;
        f.max_distance_bond = 1.1 * s_0;
        if (const toml::node* n = t.get("maxDistanceBond")) {
            const auto* i = n->as_integer();
            const auto* x = n->as_floating_point();
            if (i != nullptr) f.max_distance_bond = static_cast<double>(i->get());
            if (x != nullptr) f.max_distance_bond = x->get();
            if ((i == nullptr && x == nullptr) || !std::isfinite(f.max_distance_bond)) {
                fail_value(path + ".maxDistanceBond", *n, "must be a finite number in " + range);
            }
        }
        const std::string stated =
            path + ".maxDistanceBond = " + format_double(f.max_distance_bond) + " m";
        if (f.max_distance_bond <= s_0) {
            throw SceneError(name_ + ": " + stated + " <= spacing = " + format_double(s_0) +
                             " m: no bond would form; " + valid);
        }
        if (f.max_distance_bond >= 2.0 * s_0) {
            throw SceneError(name_ + ": " + stated + " >= 2 * spacing = " +
                             format_double(2.0 * s_0) + " m: bonds would skip a sphere; " + valid);
        }

        f.keep_original_shape = on_off(t, path, "keep_original_shape").value_or(false);
        constexpr std::array<std::string_view, 2> fits{"spacing", "length"};
        if (const auto k = choice(t, path, "fit", fits)) {
            f.fit = *k == 0 ? geometry::Fit::spacing : geometry::Fit::length;
        }
        f.fixed_first = count(t, path, "fixed_first").value_or(0);
        f.fixed_last = count(t, path, "fixed_last").value_or(0);
        f.velocity = vec3(t, path, "velocity", "m/s").value_or(Vec3::Zero());
        return f;
    }

    WallSpec parse_wall(const toml::table& t, const std::string& path) const {
        check_keys(t, path, wall_keys);
        WallSpec w;
        w.key = path;
        constexpr std::array<std::string_view, 1> types{"plane"};
        if (!choice(t, path, "type", types)) {
            fail_missing(path + ".type", "one of \"plane\"");
        }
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
};

}  // namespace

Scene load_scene(const std::filesystem::path& file) { return SceneParser(file).parse(); }

}  // namespace fiberdem::app
