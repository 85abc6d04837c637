#pragma once
// The folder a run writes (`--out DIR`, README "Output"): what may be written into and replaced,
// the lock that keeps a second run out, and where a run's output ends up. A run writes into
// "DIR.partial" and renames it to DIR only once complete; DIR is replaced only when it holds an
// earlier fiberdem run and the user asked for it (--overwrite). Nothing else is ever removed.

#include <filesystem>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace fiberdem::app {

/// --out names a folder that cannot be used as asked (exit 2; nothing was touched).
struct OutFolderError : std::runtime_error {
    using std::runtime_error::runtime_error;
};

/// A file system call on the run's folders failed (exit 4). The message names the path.
struct OutputError : std::runtime_error {
    using std::runtime_error::runtime_error;
};

/// The checked plan of a run's output folders.
struct OutFolder {
    std::filesystem::path target;   ///< DIR: absolute, normalised, symbolic links resolved
    std::filesystem::path partial;  ///< "DIR.partial", beside it, where the run writes
    bool replaces_run = false;      ///< DIR holds an earlier fiberdem run that the run replaces
    bool clears_partial = false;    ///< DIR.partial holds a killed run's output (--overwrite)
};

/// True for the names of the files a fiberdem run writes into its folder (run.json, energy.csv,
/// breaks.csv, the .pvd collections, numbered .vtu files, walls.vtu, the checkpoints, and a
/// "*.tmp" left by a write that was cut off). A folder whose entries all have such names is a
/// run folder.
bool is_run_output_name(std::string_view name);

/// The entries of `dir` that a run does not write, up to `max` names (for messages).
std::vector<std::string> foreign_entries(const std::filesystem::path& dir, std::size_t max = 3);

/// Checks `out` for a run of `scene_file` without changing anything. DIR (trailing slashes,
/// ".", ".." and links resolved) must be absent, an empty folder, or with `overwrite` a folder
/// holding an earlier run (its run.json and only files a run writes). It must not be a file, the
/// current folder or one containing it, a folder containing the scene file, or a mount point.
/// DIR.partial must be absent or empty, or (with `overwrite`) a killed run's output; a live
/// run's (locked) is refused. Throws OutFolderError naming the folder, what is in the way and
/// what to do.
OutFolder plan_out_folder(const std::filesystem::path& out, const std::filesystem::path& scene_file,
                          bool overwrite);

/// An exclusive lock (flock) on a folder, held until destruction; the kernel drops it when the
/// process dies, so a killed run never blocks a later one.
class FolderLock {
  public:
    /// Locks `dir` (which must exist) or returns nothing when another process holds it.
    /// Throws OutputError if the folder cannot be opened.
    static std::optional<FolderLock> try_lock(const std::filesystem::path& dir);
    FolderLock(FolderLock&& other) noexcept : fd_(other.fd_) { other.fd_ = -1; }
    FolderLock& operator=(FolderLock&&) = delete;
    FolderLock(const FolderLock&) = delete;
    ~FolderLock();

  private:
    explicit FolderLock(int fd) : fd_(fd) {}
    int fd_ = -1;
};

/// Creates DIR's parents and DIR.partial, locks DIR.partial, and empties it when the plan says
/// it holds a killed run. Throws OutFolderError when another run holds the lock (or the folders
/// changed since the plan in a way it would refuse), OutputError when a call fails.
FolderLock open_partial(const OutFolder& plan);

/// Where a finished run's output went, for the closing message.
struct RunPlacement {
    std::filesystem::path folder;  ///< the folder that holds this run's output
    std::string message;           ///< empty, or what happened to the earlier run
};

/// Moves the output of a run that completed into DIR: DIR.partial replaces DIR (an earlier run
/// in it is removed only once the new one is in place). Throws OutputError naming the folders;
/// the new run is then still in DIR.partial and the earlier one in DIR.
RunPlacement commit_completed(const OutFolder& plan);

/// Moves the output of a run that diverged (complete up to its last good state): into DIR when
/// DIR was absent or empty; beside an earlier run otherwise ("DIR.diverged", or
/// "DIR.diverged-2", ... when that is taken), which stays as it was. Never throws: on a failed
/// rename the output stays in DIR.partial, which the message then names.
RunPlacement place_diverged(const OutFolder& plan);

/// The message for a run that could not write its output (exit 4): what it wrote stays in
/// DIR.partial (it is incomplete), an earlier run in DIR is untouched.
RunPlacement place_failed(const OutFolder& plan);

}  // namespace fiberdem::app
