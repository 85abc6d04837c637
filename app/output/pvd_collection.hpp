#pragma once
// A ParaView data collection (.pvd): the list of (simulation time, file) of one output series
// (DESIGN.md §6), rewritten whole and atomically each time it changes.

#include <filesystem>
#include <string>
#include <vector>

namespace fiberdem::app {

class PvdCollection {
  public:
    /// One data set of the collection: simulation time [s] and file path relative to the .pvd.
    struct Entry {
        double time;
        std::string file;
    };

    /// A collection that write() saves to `path` (nothing is written before write()).
    explicit PvdCollection(std::filesystem::path path);

    /// Appends a data set at simulation time `time` [s]; `relative_file` is relative to the
    /// directory of the .pvd. Throws std::invalid_argument if `time` is not finite or not greater
    /// than the previous entry's time (ParaView orders a series by time).
    void add(double time, std::string relative_file);

    /// Writes the .pvd (VTKFile type="Collection", one DataSet timestep="%.17g" file="..." per
    /// entry) through "<path>.tmp" and a rename. Throws std::runtime_error naming the path.
    void write() const;

    /// The entries of a .pvd that write() wrote (none when the file does not exist), for a
    /// resumed run. Throws std::runtime_error naming the path when a DataSet does not parse.
    static std::vector<Entry> read(const std::filesystem::path& path);
    /// Replaces the entries (a resumed run continues the collection it finds).
    void assign(std::vector<Entry> entries) { entries_ = std::move(entries); }

    const std::filesystem::path& path() const { return path_; }
    const std::vector<Entry>& entries() const { return entries_; }

  private:
    std::filesystem::path path_;
    std::vector<Entry> entries_;
};

}  // namespace fiberdem::app
