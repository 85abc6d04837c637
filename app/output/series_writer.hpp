#pragma once
// The output directory of a run (DESIGN.md §6): numbered particle and bond files, the walls, and
// their three .pvd collections, plus the JSON run record. VTK stays inside the .cpp files.

#include <cstddef>
#include <filesystem>
#include <functional>
#include <nlohmann/json_fwd.hpp>
#include <string>

#include "app/output/pvd_collection.hpp"
#include "app/output/vtu_writer.hpp"
#include "app/output/wall_mesh.hpp"
#include "lib/state/bonds.hpp"
#include "lib/state/particles.hpp"

namespace fiberdem::app {

/// Writes `value` to `path` as JSON pretty-printed with 2-space indent and a final newline,
/// atomically (through "<path>.tmp" and a rename). Throws std::runtime_error naming the path if
/// the file cannot be written (nlohmann::json::type_error if a string is not valid UTF-8).
void write_json(const std::filesystem::path& path, const nlohmann::json& value);

/// Owns a run's output directory and its collections particles.pvd, bonds.pvd and walls.pvd.
/// After every call the collections list only files that are complete on disk.
class SeriesWriter {
  public:
    /// Creates `directory` (and parents) if needed. Existing files in it are overwritten as the
    /// run writes them. Throws std::filesystem::filesystem_error if it cannot be created.
    explicit SeriesWriter(std::filesystem::path directory);

    /// Writes walls.vtu and walls.pvd (one data set at time 0). Call at most once: throws
    /// std::logic_error on a second call; std::runtime_error naming the file if writing fails.
    void write_walls(const WallMesh& walls);

    /// Moving walls: writes walls_NNNNNN.vtu (the walls at `time` [s]) and rewrites walls.pvd
    /// with it appended. Not together with write_walls; throws as write_step for a time that
    /// is not later than the previous one.
    void write_walls_step(std::size_t index, double time, const WallMesh& walls);

    /// Writes particles_NNNNNN.vtu and bonds_NNNNNN.vtu (`index` zero-padded to 6 digits; more
    /// digits past 999999), then rewrites particles.pvd and bonds.pvd with this step at `time`
    /// [s] appended. Throws std::invalid_argument, before writing anything, if `time` is not
    /// finite or not greater than the previous step's; std::runtime_error naming the file if
    /// writing fails (see write_particles_vtu, write_bonds_vtu).
    void write_step(std::size_t index, double time, const Particles& particles,
                    const ForceTorque& ft, const Bonds& bonds, const BondObservables& observables);

    /// As above, with the bond observables made by `observe` once the particles file is written:
    /// the two files' temporary arrays then never exist at once (a run's peak memory is that of
    /// an output step).
    void write_step(std::size_t index, double time, const Particles& particles,
                    const ForceTorque& ft, const Bonds& bonds,
                    const std::function<BondObservables()>& observe);

    /// As above, the particles file from views (the output thread's copy, OutputThread) and the
    /// bonds file's points from spheres.position.
    void write_step(std::size_t index, double time, const SphereArrays& spheres, const Bonds& bonds,
                    const std::function<BondObservables()>& observe);

    /// A resumed run: continues the collections found in the directory with their first
    /// `outputs` steps (and walls.vtu), and removes the numbered files of later steps, which a
    /// run killed after its last checkpoint left. Returns how many particle steps the
    /// collection held of those (a complete run folder: `outputs`).
    std::size_t continue_series(std::size_t outputs);

    const std::filesystem::path& directory() const { return directory_; }

  private:
    /// The particles file, then write_bonds(path of the bonds file), then both collections.
    void write_step_files(std::size_t index, double time, const SphereArrays& spheres,
                          const std::function<void(const std::filesystem::path&)>& write_bonds);

    std::filesystem::path directory_;
    PvdCollection particles_;
    PvdCollection bonds_;
    PvdCollection walls_;
    bool walls_written_ = false;
};

}  // namespace fiberdem::app
