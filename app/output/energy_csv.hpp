#pragma once
// A CSV time series of global quantities (DESIGN.md §6): a header line of column names, then one
// line per row() with every value at full precision (%.17g), flushed as it is written so the file
// can be followed during a run and survives a crash up to the last complete row.

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

namespace fiberdem::app {

class EnergyCsv {
  public:
    /// Creates (truncates) `path` and writes the header line, e.g. `time,kinetic,elastic`.
    /// Throws std::invalid_argument if `columns` is empty or a name is empty or contains a comma,
    /// quote or line break; std::runtime_error naming the path if the file cannot be written.
    EnergyCsv(std::filesystem::path path, std::vector<std::string> columns);

    /// A resumed run: continues the file at `path`, whose header must name `columns`, with
    /// its rows up to step `last_step` (the first column); later rows, which a run killed after
    /// its last checkpoint wrote, are dropped (the file is rewritten atomically). Throws
    /// std::runtime_error naming the path when it is missing or its header differs.
    static EnergyCsv continued(std::filesystem::path path, std::vector<std::string> columns,
                               double last_step);

    /// Appends one line with `values`, one per column, and flushes it. Throws
    /// std::invalid_argument if the count differs from the columns', std::runtime_error naming
    /// the path if the write fails.
    void row(const std::vector<double>& values);

    const std::filesystem::path& path() const { return path_; }
    const std::vector<std::string>& columns() const { return columns_; }

  private:
    EnergyCsv() = default;
    std::filesystem::path path_;
    std::vector<std::string> columns_;
    std::ofstream out_;
};

}  // namespace fiberdem::app
