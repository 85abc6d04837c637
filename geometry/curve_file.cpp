#include "geometry/curve_file.hpp"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <fstream>
#include <optional>
#include <set>
#include <string>
#include <string_view>
#include <system_error>

namespace fiberdem::geometry {
namespace {

constexpr std::string_view separators_text = " \t,";

std::string_view trim(std::string_view s) {
    const auto first = s.find_first_not_of(" \t\r");
    if (first == std::string_view::npos) return {};
    return s.substr(first, s.find_last_not_of(" \t\r") - first + 1);
}

/// Text format: fields separated by any run of blanks and commas.
std::vector<std::string_view> split_text(std::string_view line) {
    std::vector<std::string_view> fields;
    std::size_t pos = 0;
    while ((pos = line.find_first_not_of(separators_text, pos)) != std::string_view::npos) {
        const auto end = std::min(line.find_first_of(separators_text, pos), line.size());
        fields.push_back(line.substr(pos, end - pos));
        pos = end;
    }
    return fields;
}

/// CSV: exactly one field per comma, so an empty field is reported rather than skipped.
std::vector<std::string_view> split_csv(std::string_view line) {
    std::vector<std::string_view> fields;
    std::size_t pos = 0;
    while (true) {
        const auto comma = line.find(',', pos);
        fields.push_back(trim(line.substr(pos, comma - pos)));
        if (comma == std::string_view::npos) return fields;
        pos = comma + 1;
    }
}

/// Where a problem is, as "file:line".
std::string at(const std::filesystem::path& file, std::size_t line) {
    return file.string() + ":" + std::to_string(line);
}

/// Parses a whole field as a finite double; `what` names it in the message ("coordinate").
double parse_number(std::string_view field, const std::filesystem::path& file, std::size_t line,
                    const char* what) {
    std::string_view digits = field;
    if (digits.size() > 1 && digits[0] == '+') digits.remove_prefix(1);  // from_chars rejects '+'
    double value = 0.0;
    const auto [end, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), value);
    const bool whole = end == digits.data() + digits.size();
    if ((ec != std::errc() && ec != std::errc::result_out_of_range) || !whole) {
        throw GeometryError(at(file, line) + ": " + what + " '" + std::string(field) +
                            "' is not a number");
    }
    if (ec == std::errc::result_out_of_range || !std::isfinite(value)) {
        throw GeometryError(at(file, line) + ": " + what + " '" + std::string(field) +
                            "' is not a finite number");
    }
    return value;
}

/// The optional per-vertex values of one CSV row.
struct VertexData {
    std::optional<Vec3> v;      ///< velocity [m/s]
    std::optional<Vec3> omega;  ///< angular velocity [rad/s]
    std::optional<double> r;    ///< radius [m]
    std::optional<std::string> material;
    std::size_t line = 0;
};

/// The fiber being read: its vertices so far and the line of its first vertex.
struct FiberReader {
    Centreline curve;
    std::size_t first_line = 0;
    std::string name;  ///< "3" in "fiber 3": its ordinal (text) or its fiber value (CSV)

    bool empty() const { return curve.points.empty(); }

    void add(const Vec3& x, const VertexData& d) {
        // Exact duplicates only: they give zero-length segments (no tangent) and nothing else.
        if (!curve.points.empty() && curve.points.back() == x) return;
        curve.points.push_back(x);
        if (d.v) curve.velocities.push_back(*d.v);
        if (d.omega) curve.angular_velocities.push_back(*d.omega);
        if (d.r) curve.radii.push_back(*d.r);
        if (d.material) curve.materials.push_back(*d.material);
        curve.lines.push_back(d.line);
    }

    /// Moves the finished fiber into `fibers`, after checking it has two distinct points.
    void finish(const std::filesystem::path& file, std::vector<Centreline>& fibers) {
        if (empty()) return;
        if (curve.points.size() < 2) {
            throw GeometryError(at(file, first_line) + ": fiber " + name +
                                " has only one distinct point; a fiber needs at least two");
        }
        curve.label =
            file.string() + ": fiber " + name + " (line " + std::to_string(first_line) + ")";
        fibers.push_back(std::move(curve));
        *this = FiberReader{};
    }
};

std::ifstream open_curve_file(const std::filesystem::path& file) {
    std::error_code ec;
    if (!std::filesystem::exists(file, ec)) {
        throw GeometryError("cannot open '" + file.string() + "': no such file");
    }
    if (std::filesystem::is_directory(file, ec)) {
        throw GeometryError("cannot read '" + file.string() + "': it is a directory");
    }
    std::ifstream in(file);
    if (!in) {
        const int error = errno;  // set by the underlying open(2)
        throw GeometryError("cannot read '" + file.string() + "': " +
                            (error ? std::generic_category().message(error) : "unreadable"));
    }
    return in;
}

void check_read(const std::ifstream& in, const std::filesystem::path& file) {
    if (in.bad()) throw GeometryError("cannot read '" + file.string() + "': read error");
}

std::vector<Centreline> read_text(const std::filesystem::path& file) {
    std::ifstream in = open_curve_file(file);
    std::vector<Centreline> fibers;
    FiberReader fiber;
    std::string raw;
    for (std::size_t line = 1; std::getline(in, raw); ++line) {
        const std::string_view text = trim(raw);
        if (text.empty() || text.front() == '#') {
            fiber.finish(file, fibers);  // nothing happens for a run of separators
            continue;
        }
        const auto fields = split_text(text);
        if (fields.size() != 3) {
            throw GeometryError(
                at(file, line) + ": expected 3 values 'x y z' [m], found " +
                std::to_string(fields.size()) + " in '" + std::string(text) + "'" +
                (fields.size() == 6 ? " (velocities need a .csv file with columns vx,vy,vz)" : ""));
        }
        if (fiber.empty()) {
            fiber.first_line = line;
            fiber.name = std::to_string(fibers.size() + 1);
        }
        VertexData d;
        d.line = line;
        fiber.add(Vec3(parse_number(fields[0], file, line, "coordinate"),
                       parse_number(fields[1], file, line, "coordinate"),
                       parse_number(fields[2], file, line, "coordinate")),
                  d);
    }
    check_read(in, file);
    fiber.finish(file, fibers);
    if (fibers.empty()) {
        throw GeometryError(file.string() + ": no points found; expected lines 'x y z' [m]");
    }
    return fibers;
}

/// Column positions of a CSV header.
struct CsvColumns {
    std::size_t count = 0;
    std::optional<std::size_t> fiber;
    std::size_t x = 0, y = 0, z = 0;
    std::optional<std::size_t> vx, vy, vz, wx, wy, wz, radius, material;
};

/// The header of a curve file (with_fiber: the fiber column is required) or of a sphere file
/// (without one).
CsvColumns parse_csv_header(std::string_view header, const std::filesystem::path& file,
                            std::size_t line, bool with_fiber) {
    const auto fields = split_csv(header);
    constexpr std::size_t n_names = 12;
    const char* names[n_names] = {"fiber", "x",  "y",  "z",  "vx",     "vy",
                                  "vz",    "wx", "wy", "wz", "radius", "material"};
    std::optional<std::size_t> index[n_names];
    for (std::size_t i = 0; i < fields.size(); ++i) {
        std::string name(fields[i]);
        std::transform(name.begin(), name.end(), name.begin(),
                       [](unsigned char c) { return std::tolower(c); });
        for (std::size_t k = 0; k < n_names; ++k) {
            if (name != names[k] || (k == 0 && !with_fiber)) continue;
            if (index[k]) {
                throw GeometryError(at(file, line) + ": column '" + name + "' appears twice");
            }
            index[k] = i;
        }
        // Other columns are ignored, so files written by other tools can carry extra data.
    }
    std::string missing;
    for (std::size_t k = with_fiber ? 0 : 1; k < 4; ++k) {
        if (index[k]) continue;
        if (!missing.empty()) missing += ',';
        missing += names[k];
    }
    const int velocity_columns = !!index[4] + !!index[5] + !!index[6];
    const int spin_columns = !!index[7] + !!index[8] + !!index[9];
    if (!missing.empty() || velocity_columns % 3 != 0 || spin_columns % 3 != 0) {
        const std::string partial = velocity_columns % 3 != 0 ? "vx,vy,vz" : "wx,wy,wz";
        throw GeometryError(
            at(file, line) + ": the header must name the columns " +
            (with_fiber ? "fiber,x,y,z" : "x,y,z") +
            " and optionally all of vx,vy,vz, all of wx,wy,wz, radius and material; found '" +
            std::string(header) + "'" +
            (missing.empty() ? " (only some of " + partial + ")" : " (missing " + missing + ")"));
    }
    return {fields.size(), index[0], *index[1], *index[2], *index[3], index[4], index[5],
            index[6],      index[7], index[8],  index[9],  index[10], index[11]};
}

/// The optional values of one CSV row, checked: a radius must be positive, a material named.
VertexData parse_vertex_data(const std::vector<std::string_view>& fields, const CsvColumns& c,
                             const std::filesystem::path& file, std::size_t line) {
    const auto number = [&](std::size_t column, const char* what) {
        return parse_number(fields[column], file, line, what);
    };
    VertexData d;
    d.line = line;
    if (c.vx)
        d.v = Vec3(number(*c.vx, "velocity"), number(*c.vy, "velocity"), number(*c.vz, "velocity"));
    if (c.wx)
        d.omega = Vec3(number(*c.wx, "angular velocity"), number(*c.wy, "angular velocity"),
                       number(*c.wz, "angular velocity"));
    if (c.radius) {
        d.r = number(*c.radius, "radius");
        if (!(*d.r > 0.0)) {
            throw GeometryError(at(file, line) + ": radius " + std::string(fields[*c.radius]) +
                                " m must be positive");
        }
    }
    if (c.material) {
        d.material = std::string(fields[*c.material]);
        if (d.material->empty()) {
            throw GeometryError(at(file, line) +
                                ": the material value is empty; give a material name");
        }
    }
    return d;
}

/// The rows of a CSV file after its header; `row` sees each split row and its line.
template <class Row>
std::optional<CsvColumns> read_csv_rows(const std::filesystem::path& file, bool with_fiber,
                                        Row row) {
    std::ifstream in = open_curve_file(file);
    std::optional<CsvColumns> columns;
    std::string raw;
    for (std::size_t line = 1; std::getline(in, raw); ++line) {
        const std::string_view text = trim(raw);
        if (text.empty() || text.front() == '#') continue;
        if (!columns) {
            columns = parse_csv_header(text, file, line, with_fiber);
            continue;
        }
        const auto fields = split_csv(text);
        if (fields.size() != columns->count) {
            throw GeometryError(at(file, line) + ": expected " + std::to_string(columns->count) +
                                " comma-separated values as in the header, found " +
                                std::to_string(fields.size()));
        }
        row(fields, *columns, line);
    }
    check_read(in, file);
    if (!columns) {
        throw GeometryError(file.string() + ": empty file; expected a header naming the columns " +
                            (with_fiber ? "fiber,x,y,z" : "x,y,z"));
    }
    return columns;
}

Vec3 parse_position(const std::vector<std::string_view>& fields, const CsvColumns& c,
                    const std::filesystem::path& file, std::size_t line) {
    return Vec3(parse_number(fields[c.x], file, line, "coordinate"),
                parse_number(fields[c.y], file, line, "coordinate"),
                parse_number(fields[c.z], file, line, "coordinate"));
}

std::vector<Centreline> read_csv(const std::filesystem::path& file) {
    std::vector<Centreline> fibers;
    std::set<std::string> finished_names;
    FiberReader fiber;
    read_csv_rows(file, true, [&](const auto& fields, const CsvColumns& columns, std::size_t line) {
        const std::string name(fields[*columns.fiber]);
        if (name.empty()) throw GeometryError(at(file, line) + ": the fiber value is empty");
        if (fiber.empty() || name != fiber.name) {
            fiber.finish(file, fibers);
            // A fiber's rows must be consecutive; a repeat is most likely an unsorted file.
            if (!finished_names.insert(name).second) {
                throw GeometryError(at(file, line) + ": fiber " + name +
                                    " appears again after other fibers; the rows of a fiber "
                                    "must be consecutive");
            }
            fiber.first_line = line;
            fiber.name = name;
        }
        const Vec3 x = parse_position(fields, columns, file, line);
        fiber.add(x, parse_vertex_data(fields, columns, file, line));
    });
    fiber.finish(file, fibers);
    if (fibers.empty()) throw GeometryError(file.string() + ": no points found after the header");
    return fibers;
}

}  // namespace

std::vector<Centreline> read_curve_file(const std::filesystem::path& file) {
    std::string extension = file.extension().string();
    std::transform(extension.begin(), extension.end(), extension.begin(),
                   [](unsigned char c) { return std::tolower(c); });
    return extension == ".csv" ? read_csv(file) : read_text(file);
}

std::vector<LooseSphere> read_sphere_file(const std::filesystem::path& file) {
    std::vector<LooseSphere> spheres;
    read_csv_rows(
        file, false, [&](const auto& fields, const CsvColumns& columns, std::size_t line) {
            const VertexData d = parse_vertex_data(fields, columns, file, line);
            spheres.push_back(LooseSphere{parse_position(fields, columns, file, line),
                                          d.v.value_or(Vec3::Zero()),
                                          d.omega.value_or(Vec3::Zero()), d.r, d.material, line});
        });
    if (spheres.empty()) {
        throw GeometryError(file.string() + ": no spheres found after the header");
    }
    return spheres;
}

}  // namespace fiberdem::geometry
