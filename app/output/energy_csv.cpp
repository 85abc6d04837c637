#include "app/output/energy_csv.hpp"

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <stdexcept>
#include <utility>

#include "app/output/atomic_file.hpp"
#include "app/output/csv_cut.hpp"

namespace fiberdem::app {

EnergyCsv::EnergyCsv(std::filesystem::path path, std::vector<std::string> columns)
    : path_(std::move(path)), columns_(std::move(columns)) {
    // Names go into the header unquoted, so they must not need quoting.
    if (columns_.empty()) throw std::invalid_argument(path_.string() + ": no columns");
    for (const std::string& name : columns_) {
        if (name.empty() || name.find_first_of(",\"\r\n") != std::string::npos) {
            throw std::invalid_argument(path_.string() + ": column name \"" + name +
                                        "\" must be non-empty without comma, quote or newline");
        }
    }

    out_.open(path_, std::ios::out | std::ios::trunc);
    if (!out_)
        throw std::runtime_error(path_.string() +
                                 ": cannot open for writing: " + std::strerror(errno));
    for (std::size_t c = 0; c < columns_.size(); ++c) {
        if (c > 0) out_ << ',';
        out_ << columns_[c];
    }
    out_ << '\n' << std::flush;
    if (!out_)
        throw std::runtime_error(path_.string() +
                                 ": cannot write the header: " + std::strerror(errno));
}

EnergyCsv EnergyCsv::continued(std::filesystem::path path, std::vector<std::string> columns,
                               double last_step) {
    EnergyCsv csv;
    csv.path_ = std::move(path);
    csv.columns_ = std::move(columns);
    std::string header;
    for (std::size_t c = 0; c < csv.columns_.size(); ++c)
        header += (c > 0 ? "," : "") + csv.columns_[c];
    cut_csv_after(csv.path_, header, last_step, "energy.csv");
    csv.out_.open(csv.path_, std::ios::out | std::ios::app);
    if (!csv.out_) throw std::runtime_error(csv.path_.string() + ": cannot open for writing");
    return csv;
}

void EnergyCsv::row(const std::vector<double>& values) {
    if (values.size() != columns_.size()) {
        throw std::invalid_argument(path_.string() + ": row has " + std::to_string(values.size()) +
                                    " values, expected " + std::to_string(columns_.size()) +
                                    " (one per column)");
    }
    // The whole line is formatted first and written at once, so a flushed file ends in whole rows.
    std::string line;
    char buffer[32];
    for (std::size_t c = 0; c < values.size(); ++c) {
        if (c > 0) line += ',';
        std::snprintf(buffer, sizeof buffer, "%.17g", values[c]);
        line += buffer;
    }
    line += '\n';
    out_.write(line.data(), static_cast<std::streamsize>(line.size()));
    out_.flush();
    if (!out_)
        throw std::runtime_error(path_.string() + ": cannot write a row: " + std::strerror(errno));
}

}  // namespace fiberdem::app
