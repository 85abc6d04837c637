#pragma once
// One gmsh session (gmsh::initialize .. gmsh::finalize) as an RAII guard, for reading one file.
// gmsh keeps global state and is not thread-safe: one session at a time per process.

#include <filesystem>
#include <string>

namespace fiberdem::geometry {

class GmshSession {
  public:
    /// Initialises gmsh without command-line arguments or configuration files, with
    /// General.Terminal = 0 (silent) and errors thrown (General.AbortOnError = 2).
    GmshSession();
    ~GmshSession();
    GmshSession(const GmshSession&) = delete;
    GmshSession& operator=(const GmshSession&) = delete;

    /// Opens `file` as a new model. Checks first what gmsh does not (gmsh::open on a missing
    /// file succeeds with an empty model): the file exists, is a regular file, is readable and
    /// is not empty. Throws GeometryError naming the file and, for a gmsh error, gmsh's message.
    void open(const std::filesystem::path& file);
};

/// Throws GeometryError unless `file` exists, is a regular file, can be opened and is not
/// empty; the message names the file and the problem.
void check_readable(const std::filesystem::path& file);

}  // namespace fiberdem::geometry
