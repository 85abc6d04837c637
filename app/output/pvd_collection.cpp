#include "app/output/pvd_collection.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <utility>

#include "app/output/atomic_file.hpp"

namespace fiberdem::app {
namespace {

/// The value with the five XML special characters escaped, for use inside a quoted attribute.
std::string xml_attribute(const std::string& value) {
    std::string out;
    out.reserve(value.size());
    for (const char c : value) {
        switch (c) {
            case '&':
                out += "&amp;";
                break;
            case '<':
                out += "&lt;";
                break;
            case '>':
                out += "&gt;";
                break;
            case '"':
                out += "&quot;";
                break;
            case '\'':
                out += "&apos;";
                break;
            default:
                out += c;
        }
    }
    return out;
}

/// Text of a double that reads back to the same value: 17 significant digits.
std::string full_precision(double x) {
    char buffer[32];
    std::snprintf(buffer, sizeof buffer, "%.17g", x);
    return buffer;
}

}  // namespace

PvdCollection::PvdCollection(std::filesystem::path path) : path_(std::move(path)) {}

void PvdCollection::add(double time, std::string relative_file) {
    if (!std::isfinite(time)) {
        throw std::invalid_argument(path_.string() + ": time " + full_precision(time) + " of " +
                                    relative_file + " is not finite");
    }
    if (!entries_.empty() && !(time > entries_.back().time)) {
        throw std::invalid_argument(path_.string() + ": time " + full_precision(time) + " of " +
                                    relative_file + " must be greater than the previous time " +
                                    full_precision(entries_.back().time));
    }
    entries_.push_back({time, std::move(relative_file)});
}

void PvdCollection::write() const {
    std::string xml =
        "<?xml version=\"1.0\"?>\n"
        "<VTKFile type=\"Collection\" version=\"0.1\" byte_order=\"LittleEndian\">\n"
        "  <Collection>\n";
    for (const Entry& e : entries_) {
        xml += "    <DataSet timestep=\"" + full_precision(e.time) +
               "\" group=\"\" part=\"0\" file=\"" + xml_attribute(e.file) + "\"/>\n";
    }
    xml +=
        "  </Collection>\n"
        "</VTKFile>\n";
    write_text_file_atomically(path_, xml);
}

std::vector<PvdCollection::Entry> PvdCollection::read(const std::filesystem::path& path) {
    std::vector<Entry> entries;
    std::ifstream in(path);
    if (!in) return entries;
    std::string line;
    // write() puts one DataSet per line, with attribute values that need no unescaping for the
    // files fiberdem names.
    const auto attribute = [&](const std::string& name) -> std::string {
        const std::string key = " " + name + "=\"";
        const std::size_t at = line.find(key);
        const std::size_t end = at == std::string::npos ? at : line.find('"', at + key.size());
        if (end == std::string::npos)
            throw std::runtime_error(path.string() + ": a DataSet without " + name + ": " + line);
        return line.substr(at + key.size(), end - at - key.size());
    };
    while (std::getline(in, line)) {
        if (line.find("<DataSet") == std::string::npos) continue;
        const std::string time = attribute("timestep");
        char* end = nullptr;
        const double t = std::strtod(time.c_str(), &end);
        if (end == time.c_str() || *end != '\0')
            throw std::runtime_error(path.string() + ": timestep \"" + time + "\" is no number");
        entries.push_back({t, attribute("file")});
    }
    return entries;
}

}  // namespace fiberdem::app
