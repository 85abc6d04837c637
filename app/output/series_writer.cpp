#include "app/output/series_writer.hpp"

#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <optional>
#include <stdexcept>
#include <utility>
#include <vector>

#include "app/output/atomic_file.hpp"
#include "app/output/vtu_writer.hpp"

namespace fiberdem::app {
namespace {

/// "<stem>_NNNNNN.vtu" with the step index zero-padded to 6 digits.
std::string numbered_file(const char* stem, std::size_t index) {
    char buffer[64];
    std::snprintf(buffer, sizeof buffer, "%s_%06zu.vtu", stem, index);
    return buffer;
}

/// Throws std::invalid_argument, naming the directory and the step, unless `time` is finite and
/// later than the last entry of `collection`.
void check_later(const std::filesystem::path& directory, const PvdCollection& collection,
                 const char* what, std::size_t index, double time) {
    if (std::isfinite(time) &&
        (collection.entries().empty() || time > collection.entries().back().time))
        return;
    char buffer[64];
    std::snprintf(buffer, sizeof buffer, "%.17g", time);
    throw std::invalid_argument(directory.string() + ": " + what + std::to_string(index) +
                                " at time " + buffer +
                                " must be finite and later than the previous step");
}

}  // namespace

void write_json(const std::filesystem::path& path, const nlohmann::json& value) {
    write_text_file_atomically(path, value.dump(2) + "\n");
}

SeriesWriter::SeriesWriter(std::filesystem::path directory)
    : directory_(std::move(directory)),
      particles_(directory_ / "particles.pvd"),
      bonds_(directory_ / "bonds.pvd"),
      walls_(directory_ / "walls.pvd") {
    std::filesystem::create_directories(directory_);
}

void SeriesWriter::write_walls(const WallMesh& walls) {
    if (walls_written_) {
        throw std::logic_error(walls_.path().string() + ": walls are written once per run");
    }
    if (!walls_.entries().empty()) {
        throw std::logic_error(walls_.path().string() +
                               ": a walls series (moving walls) and walls.vtu in one run");
    }
    const std::string file = "walls.vtu";
    write_walls_vtu(directory_ / file, walls);
    walls_.add(0.0, file);
    walls_.write();
    walls_written_ = true;
}

void SeriesWriter::write_walls_step(std::size_t index, double time, const WallMesh& walls) {
    if (walls_written_) {
        throw std::logic_error(walls_.path().string() +
                               ": fixed walls (walls.vtu) and a walls series in one run");
    }
    check_later(directory_, walls_, "walls step ", index, time);
    const std::string file = numbered_file("walls", index);
    write_walls_vtu(directory_ / file, walls);
    walls_.add(time, file);
    walls_.write();
}

void SeriesWriter::write_step(std::size_t index, double time, const Particles& particles,
                              const ForceTorque& ft, const Bonds& bonds,
                              const BondObservables& observables) {
    write_step_files(index, time, sphere_arrays(particles, ft),
                     [&](const std::filesystem::path& path) {
                         write_bonds_vtu(path, particles, bonds, observables);
                     });
}

void SeriesWriter::write_step(std::size_t index, double time, const Particles& particles,
                              const ForceTorque& ft, const Bonds& bonds,
                              const std::function<BondObservables()>& observe) {
    write_step(index, time, sphere_arrays(particles, ft), bonds, observe);
}

void SeriesWriter::write_step(std::size_t index, double time, const SphereArrays& spheres,
                              const Bonds& bonds, const std::function<BondObservables()>& observe) {
    write_step_files(index, time, spheres, [&](const std::filesystem::path& path) {
        write_bonds_vtu(path, spheres.position, bonds, observe());
    });
}

void SeriesWriter::write_step_files(
    std::size_t index, double time, const SphereArrays& spheres,
    const std::function<void(const std::filesystem::path&)>& write_bonds) {
    // Check the time first, so a rejected step leaves no file behind.
    check_later(directory_, particles_, "step ", index, time);

    // Data files first, then the collections that point to them.
    const std::string particles_file = numbered_file("particles", index);
    const std::string bonds_file = numbered_file("bonds", index);
    write_particles_vtu(directory_ / particles_file, spheres);
    write_bonds(directory_ / bonds_file);
    particles_.add(time, particles_file);
    bonds_.add(time, bonds_file);
    particles_.write();
    bonds_.write();
}

namespace {

/// The step index of "<stem>_NNNNNN.vtu", or nothing for another name.
std::optional<std::size_t> numbered_index(const std::string& name) {
    const std::size_t us = name.rfind('_');
    if (us == std::string::npos || name.size() < us + 6 ||
        name.compare(name.size() - 4, 4, ".vtu") != 0)
        return std::nullopt;
    const std::string stem = name.substr(0, us), digits = name.substr(us + 1, name.size() - us - 5);
    if ((stem != "particles" && stem != "bonds" && stem != "walls") || digits.empty() ||
        digits.find_first_not_of("0123456789") != std::string::npos)
        return std::nullopt;
    return static_cast<std::size_t>(std::stoull(digits));
}

}  // namespace

std::size_t SeriesWriter::continue_series(std::size_t outputs) {
    const auto keep = [&](PvdCollection& c) {
        std::vector<PvdCollection::Entry> kept;
        for (PvdCollection::Entry& e : PvdCollection::read(c.path())) {
            const auto index = numbered_index(e.file);
            if (e.file == "walls.vtu" || (index && *index < outputs)) kept.push_back(e);
        }
        const std::size_t n = kept.size();
        c.assign(std::move(kept));
        if (n > 0) c.write();
        return n;
    };
    const std::size_t particle_steps = keep(particles_);
    keep(bonds_);
    keep(walls_);
    walls_written_ = !walls_.entries().empty() && walls_.entries().front().file == "walls.vtu";
    std::vector<std::filesystem::path> later;  // removed after the scan, not during it
    for (const auto& f : std::filesystem::directory_iterator(directory_)) {
        const auto index = numbered_index(f.path().filename().string());
        if (index && *index >= outputs) later.push_back(f.path());
    }
    for (const auto& f : later) std::filesystem::remove(f);
    return particle_steps;
}

}  // namespace fiberdem::app
