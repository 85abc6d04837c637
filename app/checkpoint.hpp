#pragma once
// The checkpoint file of a run (DESIGN.md §9, docs/output.md): a run's state
// (StateArchive) behind a header that says what it is — magic, format version, fiberdem version, a
// hash of the scene and its geometry, the counts, the step — with checksums over the header and the
// payload, written atomically (temporary file, fsync, rename) so that the last complete checkpoint
// survives a crash or a kill at any moment.

#include <cstdint>
#include <filesystem>
#include <stdexcept>
#include <string>

#include "app/build_model.hpp"
#include "app/scene.hpp"
#include "lib/state/state_archive.hpp"

namespace fiberdem::app {

/// A checkpoint that cannot be used: its message names the file and what is wrong with it.
class CheckpointError : public std::runtime_error {
  public:
    using std::runtime_error::runtime_error;
};

/// What a checkpoint's header records.
struct CheckpointHeader {
    std::string version;           ///< fiberdem version that wrote it
    std::uint64_t scene_hash = 0;  ///< scene_hash of the run
    std::uint64_t spheres = 0, bonds = 0;
    std::uint64_t step = 0;
    double time = 0.0;  ///< [s]
    double dt = 0.0;    ///< [s]
};

struct Checkpoint {
    CheckpointHeader header;
    StateArchive state;
};

/// The format version this fiberdem writes and reads.
inline constexpr std::uint32_t checkpoint_format_version = 1;

/// The file name of a run's checkpoint in its output directory.
inline constexpr const char* checkpoint_file_name = "checkpoint.bin";

/// Writes `state` behind `header` to `path` atomically: "<path>.tmp", fsync, rename, fsync of
/// the directory. Throws std::runtime_error naming the file when a write fails (the previous
/// checkpoint is then left as it was).
void write_checkpoint(const std::filesystem::path& path, const CheckpointHeader& header,
                      const StateArchive& state);

/// Reads a checkpoint. Throws CheckpointError naming the file and the fault: missing,
/// truncated, not a checkpoint, another format version or byte order, a checksum that does not
/// match (corrupt), or a payload whose arrays do not parse.
Checkpoint read_checkpoint(const std::filesystem::path& path);

/// Refuses a checkpoint (CheckpointError naming `path`) that another fiberdem version wrote or
/// that belongs to another scene, geometry, dt or model than `expected` describes.
void check_checkpoint_matches(const std::filesystem::path& path, const CheckpointHeader& found,
                              const CheckpointHeader& expected);

/// FNV-1a (64 bit) of the scene's settings (all but its duration, which a resume may change,
/// and file names) and of the model built from it: sphere and bond arrays, walls, mesh
/// vertices, and dt. A changed scene file or geometry file changes it.
std::uint64_t scene_hash(const Scene& scene, const Model& model, double dt);

/// FNV-1a, 64 bit, continuing from `h`.
std::uint64_t fnv1a(const void* data, std::size_t bytes, std::uint64_t h = 0xcbf29ce484222325ULL);

}  // namespace fiberdem::app
