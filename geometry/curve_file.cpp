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

/// The fiber being read: its vertices so far and the line of its first vertex.
struct FiberReader {
    Centreline curve;
    std::size_t first_line = 0;
    std::string name;  ///< "3" in "fiber 3": its ordinal (text) or its fiber value (CSV)

    bool empty() const { return curve.points.empty(); }

    void add(const Vec3& x, const std::optional<Vec3>& v) {
        // Exact duplicates only: they give zero-length segments (no tangent) and nothing else.
        if (!curve.points.empty() && curve.points.back() == x) return;
        curve.points.push_back(x);
        if (v) curve.velocities.push_back(*v);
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
        fiber.add(Vec3(parse_number(fields[0], file, line, "coordinate"),
                       parse_number(fields[1], file, line, "coordinate"),
                       parse_number(fields[2], file, line, "coordinate")),
                  std::nullopt);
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
    std::size_t fiber = 0, x = 0, y = 0, z = 0;
    std::optional<std::size_t> vx, vy, vz;
};

CsvColumns parse_csv_header(std::string_view header, const std::filesystem::path& file,
                            std::size_t line) {
    const auto fields = split_csv(header);
    const char* names[] = {"fiber", "x", "y", "z", "vx", "vy", "vz"};
    std::optional<std::size_t> index[7];
    for (std::size_t i = 0; i < fields.size(); ++i) {
        std::string name(fields[i]);
        std::transform(name.begin(), name.end(), name.begin(),
                       [](unsigned char c) { return std::tolower(c); });
        for (std::size_t k = 0; k < 7; ++k) {
            if (name != names[k]) continue;
            if (index[k]) {
                throw GeometryError(at(file, line) + ": column '" + name + "' appears twice");
            }
            index[k] = i;
        }
        // Other columns are ignored, so files written by other tools can carry extra data.
    }
    std::string missing;
    for (std::size_t k = 0; k < 4; ++k) {
        if (index[k]) continue;
        if (!missing.empty()) missing += ',';
        missing += names[k];
    }
    const int velocity_columns = !!index[4] + !!index[5] + !!index[6];
    if (!missing.empty() || velocity_columns % 3 != 0) {
        throw GeometryError(
            at(file, line) +
            ": the header must name the columns fiber,x,y,z and optionally "
            "all of vx,vy,vz; found '" +
            std::string(header) + "'" +
            (missing.empty() ? " (only some of vx,vy,vz)" : " (missing " + missing + ")"));
    }
    return {fields.size(), *index[0], *index[1], *index[2],
            *index[3],     index[4],  index[5],  index[6]};
}

std::vector<Centreline> read_csv(const std::filesystem::path& file) {
    std::ifstream in = open_curve_file(file);
    std::vector<Centreline> fibers;
    std::optional<CsvColumns> columns;
    std::set<std::string> finished_names;
    FiberReader fiber;
    std::string raw;
    for (std::size_t line = 1; std::getline(in, raw); ++line) {
        const std::string_view text = trim(raw);
        if (text.empty() || text.front() == '#') continue;
        if (!columns) {
            columns = parse_csv_header(text, file, line);
            continue;
        }
        const auto fields = split_csv(text);
        if (fields.size() != columns->count) {
            throw GeometryError(at(file, line) + ": expected " + std::to_string(columns->count) +
                                " comma-separated values as in the header, found " +
                                std::to_string(fields.size()));
        }
        const std::string name(fields[columns->fiber]);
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
        const auto number = [&](std::size_t column, const char* what) {
            return parse_number(fields[column], file, line, what);
        };
        const Vec3 x(number(columns->x, "coordinate"), number(columns->y, "coordinate"),
                     number(columns->z, "coordinate"));
        std::optional<Vec3> v;
        if (columns->vx) {
            v = Vec3(number(*columns->vx, "velocity"), number(*columns->vy, "velocity"),
                     number(*columns->vz, "velocity"));
        }
        fiber.add(x, v);
    }
    check_read(in, file);
    fiber.finish(file, fibers);
    if (!columns) {
        throw GeometryError(file.string() +
                            ": empty file; expected a header naming the columns fiber,x,y,z");
    }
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

}  // namespace fiberdem::geometry
