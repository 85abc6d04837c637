#include "app/scene/toml_reader.hpp"

#include <algorithm>
#include <array>
#include <cctype>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>
#include <system_error>

#include "app/scene.hpp"

namespace fiberdem::app {
namespace {

/// toml++'s float formatting at 6 significant digits reads back as `x` (or x is not finite).
bool relaxed_is_exact(double x) {
    if (!std::isfinite(x)) return true;
    std::ostringstream os;
    os << toml::toml_formatter(toml::value<double>(x), toml::format_flags::relaxed_float_precision);
    return std::strtod(os.str().c_str(), nullptr) == x;
}

/// Every float in `n` (an array's elements, an inline table's values) prints exactly at 6 digits.
bool floats_relaxed_exact(const toml::node& n) {
    if (const auto* f = n.as_floating_point()) return relaxed_is_exact(f->get());
    if (const auto* a = n.as_array()) {
        return std::all_of(a->begin(), a->end(),
                           [](const toml::node& e) { return floats_relaxed_exact(e); });
    }
    if (const auto* t = n.as_table()) {
        return std::all_of(t->begin(), t->end(),
                           [](const auto& kv) { return floats_relaxed_exact(kv.second); });
    }
    return true;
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

/// " > 0 s" with a leading space, or "" for an unrestricted number without unit.
std::string requirement(const Range& range, std::string_view unit) {
    const std::string d = range.describe(unit);
    return d.empty() ? d : " " + d;
}

/// " [m/s]", or "" without a unit.
std::string bracketed(std::string_view unit) {
    return unit.empty() ? std::string() : " [" + std::string(unit) + "]";
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// Formatting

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

std::string Range::describe(std::string_view unit) const {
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

std::string format_value(const toml::node& n) {
    // A [table] of its own would print as a document of several lines.
    if (const auto* t = n.as_table(); t != nullptr && !t->is_inline()) return "{ ... }";
    // Basic strings (double quotes), bare dates, UTF-8 as written.
    auto flags = toml::format_flags::allow_unicode_strings;
    if (floats_relaxed_exact(n)) flags |= toml::format_flags::relaxed_float_precision;
    std::ostringstream os;
    os << toml::toml_formatter(n, flags);
    // toml++ wraps an array it estimates wider than 120 columns (or holding nan or inf) onto
    // lines of its own; a message is one line. Strings have their newlines escaped, so every
    // newline here is layout.
    std::string s = os.str();
    std::replace(s.begin(), s.end(), '\n', ' ');
    return s;
}

std::string format_key_part(std::string_view name) {
    const bool bare = !name.empty() && std::all_of(name.begin(), name.end(), [](char c) {
        return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-';
    });
    return bare ? std::string(name) : format_value(toml::value<std::string>(std::string(name)));
}

std::string join_key(const std::string& path, std::string_view name) {
    return path.empty() ? format_key_part(name) : path + "." + format_key_part(name);
}

std::string join(KeyList items) {
    std::string out;
    for (std::size_t k = 0; k < items.size(); ++k) {
        if (k > 0) out += ", ";
        out += items[k];
    }
    return out;
}

std::vector<std::pair<std::string, const toml::node*>> entries_in_file_order(const toml::table& t) {
    std::vector<std::pair<std::string, const toml::node*>> entries;
    for (const auto& [key, value] : t) entries.emplace_back(key.str(), &value);
    std::stable_sort(entries.begin(), entries.end(), [](const auto& a, const auto& b) {
        const auto& pa = a.second->source().begin;
        const auto& pb = b.second->source().begin;
        return pa.line != pb.line ? pa.line < pb.line : pa.column < pb.column;
    });
    return entries;
}

// ---------------------------------------------------------------------------------------------
// TomlReader

TomlReader::TomlReader(const std::filesystem::path& file)
    : file_(file), name_(file.string()), folder_(file.parent_path()) {}

void TomlReader::fail(const std::string& key, const std::string& what) const {
    throw SceneError(name_ + ": " + key + ": " + what);
}

void TomlReader::fail_value(const std::string& key, const toml::node& value,
                            const std::string& what) const {
    throw SceneError(name_ + ": " + key + " = " + format_value(value) + ": " + what);
}

void TomlReader::fail_missing(const std::string& key, const std::string& expected) const {
    fail(key, "missing required key (" + expected + ")");
}

void TomlReader::fail_text(const std::string& what) const { throw SceneError(name_ + ": " + what); }

toml::table TomlReader::read_document() const {
    std::error_code ec;
    const auto status = std::filesystem::status(file_, ec);
    if (!std::filesystem::exists(status)) fail_text("scene file not found");
    if (std::filesystem::is_directory(status)) fail_text("is a directory, not a scene file");
    std::ifstream in(file_, std::ios::binary);
    if (!in) fail_text(std::string("cannot open scene file: ") + std::strerror(errno));
    std::ostringstream content;
    content << in.rdbuf();
    if (in.bad()) fail_text(std::string("cannot read scene file: ") + std::strerror(errno));
    const std::string text = content.str();
    try {
        return toml::parse(std::string_view(text), std::string_view(name_));
    } catch (const toml::parse_error& e) {
        throw SceneError(name_ + ":" + std::to_string(e.source().begin.line) + ":" +
                         std::to_string(e.source().begin.column) +
                         ": TOML syntax error: " + std::string(e.description()));
    }
}

void TomlReader::check_keys(const toml::table& table, const std::string& path, KeyList valid,
                            std::string_view what) const {
    // Report the first unknown key in the file (toml++ iterates in key order).
    const toml::key* unknown = nullptr;
    for (const auto& [key, value] : table) {
        if (std::find(valid.begin(), valid.end(), key.str()) != valid.end()) continue;
        const auto& p = key.source().begin;
        if (unknown == nullptr || p.line < unknown->source().begin.line ||
            (p.line == unknown->source().begin.line && p.column < unknown->source().begin.column)) {
            unknown = &key;
        }
    }
    if (unknown == nullptr) return;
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

const toml::table& TomlReader::table_of(const toml::node& node, const std::string& key,
                                        std::string_view header) const {
    const toml::table* t = node.as_table();
    if (t == nullptr) fail_value(key, node, "must be a table (" + std::string(header) + ")");
    return *t;
}

const toml::array& TomlReader::array_of_tables(const toml::node& node,
                                               const std::string& key) const {
    const toml::array* a = node.as_array();
    if (a == nullptr) {
        if (node.is_table()) {
            fail(key, "must be an array of tables: write [[" + key + "]], not [" + key + "]");
        }
        fail_value(key, node, "must be an array of tables ([[" + key + "]])");
    }
    return *a;
}

double TomlReader::check_number(const toml::node& node, const std::string& key, const Range& range,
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

std::optional<double> TomlReader::number(const toml::table& t, const std::string& path,
                                         std::string_view name, const Range& range,
                                         std::string_view unit) const {
    const toml::node* n = t.get(name);
    if (n == nullptr) return std::nullopt;
    return check_number(*n, join_key(path, name), range, unit);
}

double TomlReader::required_number(const toml::table& t, const std::string& path,
                                   std::string_view name, const Range& range,
                                   std::string_view unit) const {
    const auto x = number(t, path, name, range, unit);
    if (!x) fail_missing(join_key(path, name), "a number" + requirement(range, unit));
    return *x;
}

std::optional<std::string> TomlReader::text(const toml::table& t, const std::string& path,
                                            std::string_view name,
                                            std::string_view expected) const {
    const toml::node* n = t.get(name);
    if (n == nullptr) return std::nullopt;
    const auto* s = n->as_string();
    if (s == nullptr || s->get().empty()) {
        fail_value(join_key(path, name), *n, "must be " + std::string(expected));
    }
    return s->get();
}

std::string TomlReader::required_string(const toml::table& t, const std::string& path,
                                        std::string_view name, std::string_view expected) const {
    const auto s = text(t, path, name, expected);
    if (!s) fail_missing(join_key(path, name), std::string(expected));
    return *s;
}

std::optional<std::size_t> TomlReader::choice(const toml::table& t, const std::string& path,
                                              std::string_view name, KeyList choices) const {
    const toml::node* n = t.get(name);
    if (n == nullptr) return std::nullopt;
    if (const auto* s = n->as_string()) {
        const auto it = std::find(choices.begin(), choices.end(), s->get());
        if (it != choices.end()) return static_cast<std::size_t>(it - choices.begin());
    }
    std::string valid;
    for (std::size_t k = 0; k < choices.size(); ++k) {
        valid += (k > 0 ? ", " : "") + format_value(toml::value<std::string>(choices[k]));
    }
    fail_value(join_key(path, name), *n, "must be one of " + valid);
}

std::optional<bool> TomlReader::on_off(const toml::table& t, const std::string& path,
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

std::optional<int> TomlReader::count(const toml::table& t, const std::string& path,
                                     std::string_view name) const {
    const toml::node* n = t.get(name);
    if (n == nullptr) return std::nullopt;
    const auto* i = n->as_integer();
    if (i == nullptr || i->get() < 0 || i->get() > std::numeric_limits<int>::max()) {
        fail_value(join_key(path, name), *n, "must be an integer >= 0");
    }
    return static_cast<int>(i->get());
}

std::size_t TomlReader::positive_count(const toml::table& t, const std::string& path,
                                       std::string_view name) const {
    const toml::node* n = t.get(name);
    const auto* i = n->as_integer();
    if (i == nullptr || i->get() < 1 || i->get() > std::numeric_limits<int>::max()) {
        fail_value(join_key(path, name), *n, "must be an integer >= 1");
    }
    return static_cast<std::size_t>(i->get());
}

std::optional<Vec3> TomlReader::vec3(const toml::table& t, const std::string& path,
                                     std::string_view name, std::string_view unit) const {
    const toml::node* n = t.get(name);
    if (n == nullptr) return std::nullopt;
    const std::string key = join_key(path, name);
    const std::string expected = "must be an array of 3 finite numbers" + bracketed(unit);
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

Vec3 TomlReader::required_vec3(const toml::table& t, const std::string& path, std::string_view name,
                               std::string_view unit) const {
    const auto v = vec3(t, path, name, unit);
    if (!v) fail_missing(join_key(path, name), "an array of 3 finite numbers" + bracketed(unit));
    return *v;
}

Vec3 TomlReader::unit_vec3(const toml::table& t, const std::string& path,
                           std::string_view name) const {
    const Vec3 v = required_vec3(t, path, name, "");
    const double length = v.stableNorm();
    if (!(length > 0.0) || !std::isfinite(length)) {
        fail_value(join_key(path, name), *t.get(name), "must be a nonzero finite vector");
    }
    return v / length;
}

std::filesystem::path TomlReader::existing_file(const toml::table& t, const std::string& path,
                                                std::string_view name,
                                                std::string_view expected) const {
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

}  // namespace fiberdem::app
