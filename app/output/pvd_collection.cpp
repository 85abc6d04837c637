#include "app/output/pvd_collection.hpp"

#include <cmath>
#include <cstdio>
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

}  // namespace fiberdem::app
