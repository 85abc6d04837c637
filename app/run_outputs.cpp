#include "app/run_outputs.hpp"

#include <chrono>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "app/output/state_copy.hpp"
#include "lib/bond/bond_term.hpp"

namespace fiberdem::app {
namespace {

using Clock = std::chrono::steady_clock;

/// The columns of energy.csv (DESIGN.md §6, docs/output.md): the energy balance and momenta,
/// then contacts and walls: counts, the walls' work, and each wall's force (the spheres' force
/// on it, in the order of [[walls]]); then, with clamped ends, the clamps' work and each end's
/// load.
std::vector<std::string> energy_columns(const RunSetup& run) {
    const Scene& scene = run.scene;
    std::vector<std::string> columns = {"step",
                                        "time",
                                        "kinetic",
                                        "elastic",
                                        "gravity",
                                        "dissipated",
                                        "broken_bond_energy",
                                        "total",
                                        "momentum_x",
                                        "momentum_y",
                                        "momentum_z",
                                        "angular_momentum_x",
                                        "angular_momentum_y",
                                        "angular_momentum_z",
                                        "intact_bonds"};
    for (const char* c : {"contacts", "wall_contacts", "wall_work"}) columns.push_back(c);
    for (std::size_t w = 0; w < scene.walls.size(); ++w)
        for (const char* axis : {"x", "y", "z"})
            columns.push_back("wall_" + std::to_string(w) + "_force_" + axis);
    // With strengths, the breaks by cause (BreakCause), counted since t = 0.
    if (bond_strengths(run.model))
        for (const char* c : {"broken_stretch", "broken_tension", "broken_shear"})
            columns.push_back(c);
    // With plastic bonds, the work of their flow since t = 0 (in total).
    if (plastic_bonds(run.model)) columns.push_back("plastic_work");
    if (run.clamp_ends.empty()) return columns;
    columns.push_back("clamp_work");
    for (std::string& c : clamp_columns(run.clamp_ends)) columns.push_back(std::move(c));
    return columns;
}

/// run.json at the start of a run (a resume's keeps its record and segments).
nlohmann::json start_info(const RunOptions& opt, const RunSetup& run, const Simulation& sim) {
    namespace fs = std::filesystem;
    nlohmann::json info;
    if (run.resume) info = run.resume->info;
    info["scene_file"] = fs::absolute(run.resume ? run.resume->scene_file : opt.scene).string();
    info["version"] = FIBERDEM_VERSION;
    info["scene"] = scene_json(run.scene);
    info["dt_s"] = run.dt;
    info["dt_auto"] = !run.scene.simulation.dt.has_value();
    info["time_step_limits"] = limits_json(run.limits);
    if (run.gov) info["governing_limit"] = run.gov->term + " / " + run.gov->mode;
    info["pipeline"] = nlohmann::json::array();
    for (const auto& t : sim.terms())
        info["pipeline"].push_back({{"term", t->name()}, {"what", t->describe()}});
    info["spheres"] = run.model.particles.size();
    info["bonds"] = run.model.bonds.size();
    info["fibers"] = run.model.fibers.size();
    info["notes"] = run.model.notes;
    info["memory_estimate_bytes"] = run.model.memory.bytes;
    info["steps_planned"] = run.steps;
    info["status"] = "running";
    return info;
}

// --sync-output writes a state's files from the engine's arrays (no copy, the same bytes), and
// so does a run whose copy would take more than this: the copy costs about 230 bytes per sphere
// on top of the run's 300-370 (1e6 spheres: 533 against 366).
constexpr std::size_t output_copy_budget = std::size_t{128} << 20;

/// The outputs a run starts with: a resume's up to its checkpoint (a kill after it leaves later
/// ones, dropped here so that the series has neither duplicates nor holes), else none.
std::size_t outputs_at_start(const RunSetup& run) {
    return run.resume ? run.resume->checkpoint.state.get_value<std::uint64_t>("run.outputs") : 0;
}

/// The series in `dir`; fixed walls get their one walls.vtu at t = 0 here (moving walls: a
/// walls file at every output step).
SeriesWriter open_series(const RunSetup& run, const std::filesystem::path& dir) {
    SeriesWriter writer(dir);
    if (!run.resume && !run.walls.triangles.empty() && !run.walls.moving())
        writer.write_walls(run.walls);
    return writer;
}

/// energy.csv: new, or a resume's continued after the series is cut back to its checkpoint.
EnergyCsv open_energy_csv(const RunSetup& run, SeriesWriter& writer,
                          const std::filesystem::path& dir) {
    const std::vector<std::string> columns = energy_columns(run);
    if (!run.resume) return EnergyCsv(dir / "energy.csv", columns);
    const std::size_t outputs = outputs_at_start(run);
    if (writer.continue_series(outputs) != outputs) {
        throw CheckpointError((dir / "particles.pvd").string() + ": lists fewer than the " +
                              std::to_string(outputs) + " outputs the checkpoint counts");
    }
    return EnergyCsv::continued(dir / "energy.csv", columns, static_cast<double>(run.first_step));
}

}  // namespace

RunOutputs::RunOutputs(const RunOptions& opt, const RunSetup& run, std::filesystem::path dir)
    : run_(run),
      dir_(std::move(dir)),
      writer_(open_series(run, dir_)),
      csv_(open_energy_csv(run, writer_, dir_)),
      strengths_(bond_strengths(run.model)),
      plastic_(plastic_bonds(run.model)),
      contacts_(*run.sim),
      info_(start_info(opt, run, *run.sim)),
      sync_output_(opt.sync_output ||
                   StateCopy::bytes(run.model.particles.size(), run.model.bonds.size()) >
                       output_copy_budget),
      output_index_(outputs_at_start(run)),
      output_thread_(!sync_output_) {
    // Every bond that breaks, as found: a resume's file cut back to its checkpoint.
    if (run.model.bonds.size() > 0)
        breaks_csv_ = run.resume ? BreaksCsv::continued(dir_ / "breaks.csv",
                                                        static_cast<double>(run.first_step))
                                 : BreaksCsv(dir_ / "breaks.csv");
    write_json(dir_ / "run.json", info_);
}

void RunOutputs::record_breaks(const Simulation& sim, Bonds& bonds) {
    if (!bonds.breaks.empty() && breaks_csv_)
        breaks_csv_->rows(sim.steps(), bonds.take_breaks(), bonds, sim.particles());
}

void RunOutputs::write_state(const Simulation& sim) {
    const auto t0 = Clock::now();
    const Model& model = run_.model;
    const WallMesh& walls = run_.walls;
    const std::size_t index = output_index_++;
    if (sync_output_) {
        if (walls.moving()) writer_.write_walls_step(index, sim.time(), walls.at(sim.time()));
        writer_.write_step(index, sim.time(), sim.particles(), sim.forces(), model.bonds, [&]() {
            return observe_bonds(sim.particles(), model.bonds, model.bending);
        });
    } else {
        output_thread_.wait();  // the previous state written: one copy at a time
        auto state = std::make_shared<const StateCopy>(sim.particles(), sim.forces(), model.bonds);
        std::optional<WallMesh> moved;
        if (walls.moving()) moved = walls.at(sim.time());
        output_thread_.submit([this, &model, state, moved = std::move(moved), index,
                               time = sim.time()]() {
            if (moved) writer_.write_walls_step(index, time, *moved);
            writer_.write_step(index, time, state->spheres(model.particles), state->bonds, [&]() {
                return observe_bonds(state->moving, state->bonds, model.bending);
            });
        });
    }
    const EnergyBalance& e = sim.energy();
    const Momentum mom = momentum(sim.particles());
    std::vector<double> row = {static_cast<double>(sim.steps()),
                               sim.time(),
                               e.kinetic,
                               e.elastic,
                               e.external,
                               e.dissipated,
                               e.broken_bonds,
                               e.total(),
                               mom.linear.x(),
                               mom.linear.y(),
                               mom.linear.z(),
                               mom.angular.x(),
                               mom.angular.y(),
                               mom.angular.z(),
                               static_cast<double>(model.bonds.count_intact())};
    row.push_back(static_cast<double>(contacts_.sphere_contacts()));
    row.push_back(static_cast<double>(contacts_.wall_contacts()));
    row.push_back(e.work - sim.clamp_work());
    for (const Vec3& f : contacts_.wall_forces(run_.scene))
        row.insert(row.end(), {f.x(), f.y(), f.z()});
    if (strengths_)
        for (const std::uint64_t n : model.bonds.broken_by) row.push_back(static_cast<double>(n));
    if (plastic_) row.push_back(e.plastic_work);
    if (!run_.clamp_ends.empty()) {
        row.push_back(sim.clamp_work());
        for (const ClampEnd& end : run_.clamp_ends) {
            Clamps::Reaction sum;
            for (const std::size_t g : end.groups) {
                const Clamps::Reaction r = sim.clamp_reaction(g);
                sum.force += r.force;
                sum.torque += r.torque;
            }
            row.insert(row.end(), {sum.force.x(), sum.force.y(), sum.force.z(), sum.torque.x(),
                                   sum.torque.y(), sum.torque.z()});
        }
    }
    csv_.row(row);
    output_seconds_ += std::chrono::duration<double>(Clock::now() - t0).count();
}

void RunOutputs::write_checkpoint(const Simulation& sim, long last_output_step) {
    // The outputs it counts are on disk first (the output thread may still be writing one).
    output_thread_.wait();
    StateArchive state = sim.export_state_view();  // written at once: no step between
    state.put_value<std::uint64_t>("run.outputs", output_index_);
    state.put_value<std::int64_t>("run.last_output_step", last_output_step);
    CheckpointHeader h = run_.run_header;
    h.step = sim.steps();
    h.time = sim.time();
    app::write_checkpoint(dir_ / checkpoint_file_name, h, state);
}

void RunOutputs::finish_writing() {
    const auto t0 = Clock::now();
    output_thread_.wait();
    output_seconds_ += std::chrono::duration<double>(Clock::now() - t0).count();
}

}  // namespace fiberdem::app
