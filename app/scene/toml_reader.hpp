#pragma once
// Typed reads from a TOML table with the scene's error messages (STYLE.md §6): every message
// starts with the scene path as given, then the full key, the value (as toml++ writes it) and
// what is valid: "scene.toml: materials.glass.fiberPoissonsRatio = 0.7: must be in [0, 0.5)".
// The scene schema (app/scene/*_schema.cpp) says which keys exist; this file how to read one.

#include <toml++/toml.h>

#include <cstddef>
#include <filesystem>
#include <limits>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "lib/math.hpp"

namespace fiberdem::app {

using KeyList = std::span<const std::string_view>;

/// The valid range of a number, for checks and for the "must be ..." part of messages.
struct Range {
    static constexpr double inf = std::numeric_limits<double>::infinity();
    double lo = -inf;
    bool lo_closed = true;
    double hi = inf;
    bool hi_closed = true;

    bool contains(double x) const {
        return (lo_closed ? x >= lo : x > lo) && (hi_closed ? x <= hi : x < hi);
    }
    /// "> 0 s", "in [0, 0.5)", "" (any finite number).
    std::string describe(std::string_view unit) const;
};

inline constexpr Range positive{0.0, false};
inline constexpr Range non_negative{0.0, true};
inline constexpr Range poisson_range{0.0, true, 0.5, false};
inline constexpr Range fraction_range{0.0, false, 1.0, true};  // (0, 1]

/// A number in prose (ranges, computed limits): shortest round-trip decimal, fixed notation for
/// exponents in [-4, 16), scientific otherwise: 0.0005, 1e-05, 1e+16, 0.7.
std::string format_double(double x);

/// A value as TOML writes it, by toml++'s formatter: strings in double quotes with escapes,
/// arrays as [ 1, 2.5 ], floats with 6 significant digits when that is exact for every float of
/// the value (0.7 rather than 0.69999999999999996), else 17. A table of its own is "{ ... }".
std::string format_value(const toml::node& n);

/// A key part as written in TOML: bare when it may be, quoted otherwise ("wet straw").
std::string format_key_part(std::string_view name);

/// "path.name" with name as format_key_part writes it; just the name when path is empty.
std::string join_key(const std::string& path, std::string_view name);

/// The items separated by ", ".
std::string join(KeyList items);

/// The (key, value) entries of a table in their order in the file (toml++ sorts them by key).
std::vector<std::pair<std::string, const toml::node*>> entries_in_file_order(const toml::table& t);

/// Reads one scene file: typed values with range checks, each failure a SceneError.
class TomlReader {
  public:
    explicit TomlReader(const std::filesystem::path& file);

    /// The whole file as a TOML table; a syntax error names the line and column.
    toml::table read_document() const;

    // -- errors --------------------------------------------------------------------------------
    [[noreturn]] void fail(const std::string& key, const std::string& what) const;
    [[noreturn]] void fail_value(const std::string& key, const toml::node& value,
                                 const std::string& what) const;
    [[noreturn]] void fail_missing(const std::string& key, const std::string& expected) const;
    /// A message of its own after the scene path: "scene.toml: <what>".
    [[noreturn]] void fail_text(const std::string& what) const;

    // -- structure -----------------------------------------------------------------------------
    /// Every key of `table` must be one of `valid`; otherwise the error names the first unknown
    /// key in the file, a close valid one, and lists them all ("valid keys: ...").
    void check_keys(const toml::table& table, const std::string& path, KeyList valid,
                    std::string_view what = "key") const;
    const toml::table& table_of(const toml::node& node, const std::string& key,
                                std::string_view header) const;
    const toml::array& array_of_tables(const toml::node& node, const std::string& key) const;

    // -- values (empty when the key is absent; required_* fail instead) ------------------------
    double check_number(const toml::node& node, const std::string& key, const Range& range,
                        std::string_view unit) const;
    std::optional<double> number(const toml::table& t, const std::string& path,
                                 std::string_view name, const Range& range,
                                 std::string_view unit) const;
    double required_number(const toml::table& t, const std::string& path, std::string_view name,
                           const Range& range, std::string_view unit) const;
    /// A non-empty string; `expected` completes "must be ...".
    std::optional<std::string> text(const toml::table& t, const std::string& path,
                                    std::string_view name, std::string_view expected) const;
    std::string required_string(const toml::table& t, const std::string& path,
                                std::string_view name, std::string_view expected) const;
    /// One of `choices` (a string); returns its index.
    std::optional<std::size_t> choice(const toml::table& t, const std::string& path,
                                      std::string_view name, KeyList choices) const;
    /// true/false or "on"/"off".
    std::optional<bool> on_off(const toml::table& t, const std::string& path,
                               std::string_view name) const;
    /// An integer >= 0 that fits an int.
    std::optional<int> count(const toml::table& t, const std::string& path,
                             std::string_view name) const;
    /// An integer >= 1 that fits an int; the key must be present.
    std::size_t positive_count(const toml::table& t, const std::string& path,
                               std::string_view name) const;
    /// An array of 3 finite numbers; `unit` ("m", or "" for none) for the message.
    std::optional<Vec3> vec3(const toml::table& t, const std::string& path, std::string_view name,
                             std::string_view unit) const;
    Vec3 required_vec3(const toml::table& t, const std::string& path, std::string_view name,
                       std::string_view unit) const;
    /// A required nonzero finite vector, normalised.
    Vec3 unit_vec3(const toml::table& t, const std::string& path, std::string_view name) const;
    /// A path resolved against the scene's folder; it must exist and be a regular file.
    std::filesystem::path existing_file(const toml::table& t, const std::string& path,
                                        std::string_view name, std::string_view expected) const;

  private:
    std::filesystem::path file_;
    std::string name_;  ///< the scene path as given, the prefix of every message
    std::filesystem::path folder_;
};

}  // namespace fiberdem::app
