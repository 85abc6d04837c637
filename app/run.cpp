#include "app/run.hpp"

#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>

#include "app/build_model.hpp"
#include "app/output/energy_csv.hpp"
#include "app/output/output_thread.hpp"
#include "app/output/run_folder.hpp"
#include "app/output/series_writer.hpp"
#include "app/output/state_copy.hpp"
#include "app/output/wall_mesh.hpp"
#include "app/run_limits.hpp"
#include "app/run_report.hpp"
#include "lib/bond/bond_term.hpp"
#include "lib/contact/sphere_contact_term.hpp"
#include "lib/parallel.hpp"
#include "lib/simulation.hpp"

namespace fiberdem::app {

namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0) {
    return std::chrono::duration<double>(Clock::now() - t0).count();
}

// A square patch of each infinite plane, large enough to frame the scene, for ParaView.
WallMesh plane_patches(const std::vector<PlaneWall>& walls, const Box& box) {
    WallMesh mesh;
    const Vec3 centre = 0.5 * (box.lo + box.hi);
    const double half = std::max(0.75 * (box.hi - box.lo).norm(), 1e-6);
    for (std::size_t w = 0; w < walls.size(); ++w) {
        const Vec3& n = walls[w].normal;
        // A rectangle as itself (at t = 0), an infinite plane as a patch around the spheres.
        const bool rect = walls[w].bounded();
        const Vec3 c = rect ? walls[w].point : Vec3(centre - (centre - walls[w].point).dot(n) * n);
        const Vec3 u = rect ? walls[w].axis : n.unitOrthogonal();
        const Vec3 v = n.cross(u);
        const double half_u = rect ? walls[w].half_u : half, half_v = rect ? walls[w].half_v : half;
        const int base = static_cast<int>(mesh.vertices.size());
        for (const auto& [a, b] : {std::pair{-1, -1}, {1, -1}, {1, 1}, {-1, 1}})
            mesh.vertices.push_back(c + (a * half_u) * u + (b * half_v) * v);
        mesh.triangles.push_back({base, base + 1, base + 2});
        mesh.triangles.push_back({base, base + 2, base + 3});
        mesh.wall_id.push_back(static_cast<int>(w));
        mesh.wall_id.push_back(static_cast<int>(w));
        mesh.vertex_wall.insert(mesh.vertex_wall.end(), 4, static_cast<int>(w));
        mesh.motion.push_back(walls[w].motion);
    }
    return mesh;
}

// The mesh walls appended to the plane patches, numbered after the planes (wall_id).
WallMesh wall_surfaces(const Scene& scene, const Model& model) {
    WallMesh mesh = plane_patches(model.walls, bounding_box(model.particles));
    const std::vector<WallMotion> motions = mesh_wall_motions(scene, model);
    for (std::size_t w = 0; w < model.mesh_walls.size(); ++w) {
        const TriangleMesh& m = model.mesh_walls[w];
        const int base = static_cast<int>(mesh.vertices.size());
        mesh.vertices.insert(mesh.vertices.end(), m.vertices.begin(), m.vertices.end());
        mesh.vertex_wall.insert(mesh.vertex_wall.end(), m.vertices.size(),
                                static_cast<int>(model.walls.size() + w));
        mesh.motion.push_back(motions[w]);
        for (const auto& t : m.triangles) {
            mesh.triangles.push_back({base + t[0], base + t[1], base + t[2]});
            mesh.wall_id.push_back(static_cast<int>(model.walls.size() + w));
        }
    }
    return mesh;
}

class Progress {
  public:
    Progress(bool enabled, long total) : enabled_(enabled && isatty(2)), total_(total) {}
    void update(long step, double time) {
        if (!enabled_) return;
        const double elapsed = seconds_since(t0_);
        if (elapsed - last_ < 0.5 && step != total_) return;
        last_ = elapsed;
        const double frac = static_cast<double>(step) / static_cast<double>(total_);
        const double eta = frac > 0 ? elapsed * (1.0 - frac) / frac : 0.0;
        std::fprintf(stderr, "\rstep %ld/%ld  t = %.4g s  %5.1f%%  ETA %.0f s   ", step, total_,
                     time, 100.0 * frac, eta);
        if (step == total_) std::fprintf(stderr, "\n");
    }

  private:
    bool enabled_;
    long total_;
    Clock::time_point t0_ = Clock::now();
    double last_ = -1.0;
};

/// run_scene once the output folder is planned; `lock` is set once it writes into the folder.
RunStatus run_planned(const RunOptions& opt, const OutFolder& plan,
                      std::optional<FolderLock>& lock) {
    const auto t_setup = Clock::now();
    Scene scene;
    Model model;
    try {
        scene = load_scene(opt.scene);
        if (opt.duration) scene.simulation.duration = *opt.duration;
        model = build_model(scene);
    } catch (const SceneError& e) {
        std::cerr << "error: " << e.what() << "\n";
        return RunStatus::bad_input;
    }

    auto terms = assemble_terms(scene, model);
    std::vector<TimeStepLimit> limits;
    for (const auto& t : terms) {
        auto l = t->time_step_limits(model.particles);
        limits.insert(limits.end(), l.begin(), l.end());
    }
    const auto gov = governing_limit(limits);
    double dt = 0.0;
    if (scene.simulation.dt) {
        dt = *scene.simulation.dt;
        if (gov && dt > gov->dt)
            std::cerr << "warning: dt = " << fmt(dt) << " s is above the critical step "
                      << fmt(gov->dt) << " s of " << gov->term << " (" << gov->mode
                      << "); the run will likely diverge. dt = \"auto\" would use "
                      << fmt(scene.simulation.dt_safety * gov->dt) << " s\n";
    } else if (gov) {
        dt = scene.simulation.dt_safety * gov->dt;
    } else {
        // Nothing limits the step (free spheres under gravity): resolve the output interval.
        dt = scene.simulation.duration / 1000.0;
    }
    if (const auto error = check_time_step(scene, dt, gov, opt.steps)) {
        std::cerr << "error: " << *error << "\n";
        return RunStatus::bad_input;
    }
    // The first whole step at or after the duration, at least one.
    const long steps =
        opt.steps
            ? *opt.steps
            : std::max(1L, static_cast<long>(std::ceil(scene.simulation.duration / dt - 1e-9)));

    if (const auto error =
            check_representable(scene, model.particles, static_cast<double>(steps) * dt)) {
        std::cerr << "error: " << *error << "\n";
        return RunStatus::bad_input;
    }
    set_thread_count(opt.threads.value_or(available_cores()));
    Simulation sim(model.particles, std::move(terms), dt, energy_floor(scene, model));
    if (opt.dry_run) {
        print_pipeline(std::cout, scene, model, sim, limits, dt, steps);
        return RunStatus::completed;
    }
    print_pipeline(std::cerr, scene, model, sim, limits, dt, steps);

    // Output goes to OUT.partial, locked against a second run, and is renamed to OUT when the
    // run ends, so that a directory named OUT is always complete (app/output/run_folder.hpp).
    namespace fs = std::filesystem;
    try {
        lock.emplace(open_partial(plan));
    } catch (const OutFolderError& e) {
        std::cerr << "error: " << e.what() << "\n";
        return RunStatus::bad_input;
    } catch (const OutputError& e) {
        std::cerr << "error: " << e.what() << "\n";
        return RunStatus::failed;
    }
    const fs::path dir = plan.partial;
    SeriesWriter writer(dir);
    const WallMesh walls = wall_surfaces(scene, model);
    // Fixed walls: one walls.vtu at t = 0. Moving walls: a walls file at every output step.
    if (!walls.triangles.empty() && !walls.moving()) writer.write_walls(walls);

    const std::vector<std::string> columns = {"step",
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
    // Contacts and walls (DESIGN.md §6): counts, the walls' work, and each wall's force (the
    // spheres' force on it, in the order of [[walls]]).
    std::vector<std::string> all_columns = columns;
    for (const char* c : {"contacts", "wall_contacts", "wall_work"}) all_columns.push_back(c);
    for (std::size_t w = 0; w < scene.walls.size(); ++w)
        for (const char* axis : {"x", "y", "z"})
            all_columns.push_back("wall_" + std::to_string(w) + "_force_" + axis);
    const ContactObservers contact_terms(sim);
    EnergyCsv csv(dir / "energy.csv", all_columns);

    nlohmann::json info;
    info["version"] = FIBERDEM_VERSION;
    info["scene"] = scene_json(scene);
    info["dt_s"] = dt;
    info["dt_auto"] = !scene.simulation.dt.has_value();
    info["time_step_limits"] = limits_json(limits);
    if (gov) info["governing_limit"] = gov->term + " / " + gov->mode;
    for (const auto& t : sim.terms())
        info["pipeline"].push_back({{"term", t->name()}, {"what", t->describe()}});
    info["spheres"] = model.particles.size();
    info["bonds"] = model.bonds.size();
    info["fibers"] = model.fibers.size();
    info["notes"] = model.notes;
    info["memory_estimate_bytes"] = model.memory.bytes;
    info["steps_planned"] = steps;
    info["status"] = "running";
    write_json(dir / "run.json", info);

    std::size_t output_index = 0;
    double output_seconds = 0.0;
    // The files of a state are written on a thread of their own from a copy, while the loop
    // goes on; an error there comes back here at the next output (or at the end).
    // --sync-output writes them here, from the engine's arrays (no copy, the same bytes), and
    // so does a run whose copy would take more than output_copy_budget: the copy costs about
    // 230 bytes per sphere on top of the run's 300-370 (1e6 spheres: 533 against 366).
    constexpr std::size_t output_copy_budget = std::size_t{128} << 20;
    const bool sync_output =
        opt.sync_output ||
        StateCopy::bytes(model.particles.size(), model.bonds.size()) > output_copy_budget;
    OutputThread output_thread(!sync_output);
    auto output = [&]() {
        const auto t0 = Clock::now();
        const std::size_t index = output_index++;
        if (sync_output) {
            if (walls.moving()) writer.write_walls_step(index, sim.time(), walls.at(sim.time()));
            writer.write_step(index, sim.time(), sim.particles(), sim.forces(), model.bonds, [&]() {
                return observe_bonds(sim.particles(), model.bonds, model.bending);
            });
        } else {
            output_thread.wait();  // the previous state written: one copy at a time
            auto state =
                std::make_shared<const StateCopy>(sim.particles(), sim.forces(), model.bonds);
            std::optional<WallMesh> moved;
            if (walls.moving()) moved = walls.at(sim.time());
            output_thread.submit([&writer, &model, state, moved = std::move(moved), index,
                                  time = sim.time()]() {
                if (moved) writer.write_walls_step(index, time, *moved);
                writer.write_step(
                    index, time, state->spheres(model.particles), state->bonds,
                    [&]() { return observe_bonds(state->moving, state->bonds, model.bending); });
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
        row.push_back(static_cast<double>(contact_terms.sphere_contacts()));
        row.push_back(static_cast<double>(contact_terms.wall_contacts()));
        row.push_back(e.work);
        for (const Vec3& f : contact_terms.wall_forces(scene))
            row.insert(row.end(), {f.x(), f.y(), f.z()});
        csv.row(row);
        output_seconds += seconds_since(t0);
    };

    const double setup_seconds = seconds_since(t_setup);
    output();
    // Outputs every output_every steps: output times are exact multiples of dt.
    const long output_every = app::output_every(scene.simulation.output_interval, dt, steps);
    Progress progress(opt.progress, steps);
    if (opt.profile) sim.enable_profile();
    if (!opt.fixed_threads) sim.choose_team_size();
    // Work counters for the performance report: bond and contact evaluations over the run.
    double bond_updates = 0.0, contact_updates = 0.0, wall_contact_updates = 0.0;
    std::size_t intact = model.bonds.count_intact();
    const double output_seconds_before_loop = output_seconds;
    const double rebuild_before_loop =
        contact_terms.sphere_term() ? contact_terms.sphere_term()->rebuild_seconds() : 0.0;
    const auto t_loop = Clock::now();
    RunStatus status = RunStatus::completed;
    std::string failure;
    long last_output_step = 0;
    for (long s = 1; s <= steps; ++s) {
        bond_updates += static_cast<double>(intact);  // the bonds intact when the step begins
        // Nothing reads the spheres until the next step unless this step is an output's: the
        // next step's drift may then run in this one's thread team (Simulation::step).
        sim.step(s < steps && s % output_every != 0);
        intact = model.bonds.size() - model.bonds.broken;
        if (opt.profile) {
            contact_updates += static_cast<double>(contact_terms.sphere_contacts());
            wall_contact_updates += static_cast<double>(contact_terms.wall_contacts());
        }
        if (sim.divergence()) {
            std::ostringstream m;
            m << "step " << s << " (t = " << fmt(sim.time(), 6) << " s): " << *sim.divergence()
              << ". dt = " << fmt(dt) << " s";
            if (gov)
                m << "; the fastest term is " << gov->term << " (" << gov->mode
                  << ") with critical step " << fmt(gov->dt)
                  << " s; a dt that would work: " << fmt(scene.simulation.dt_safety * gov->dt)
                  << " s (or dt = \"auto\")";
            m << ". The output keeps the last good state.";
            failure = m.str();
            status = RunStatus::diverged;
            break;
        }
        if (s % output_every == 0) {
            output();
            last_output_step = s;
        }
        progress.update(s, sim.time());
    }
    if (status == RunStatus::completed && last_output_step != steps && steps > 0) output();
    {
        const auto t0 = Clock::now();
        output_thread.wait();
        output_seconds += seconds_since(t0);
    }
    const double loop_seconds = seconds_since(t_loop);

    info["status"] = status == RunStatus::completed ? "completed" : "diverged";
    if (!failure.empty()) info["error"] = failure;
    info["steps"] = sim.steps();
    info["time_s"] = sim.time();
    info["outputs"] = output_index;
    info["intact_bonds"] = model.bonds.count_intact();
    info["timings_s"] = {{"setup", setup_seconds},
                         {"loop", loop_seconds},
                         {"output", output_seconds},
                         {"sphere_steps_per_s",
                          loop_seconds > 0 ? static_cast<double>(model.particles.size()) *
                                                 static_cast<double>(sim.steps()) / loop_seconds
                                           : 0.0}};
    info["performance"] = performance_json(
        sim, model, opt, loop_seconds, output_seconds - output_seconds_before_loop, bond_updates,
        contact_updates, wall_contact_updates, contact_terms, rebuild_before_loop);
    write_json(dir / "run.json", info);
    if (opt.profile) print_profile(std::cerr, info["performance"]);

    if (status == RunStatus::diverged) {
        const RunPlacement placed = place_diverged(plan);
        std::cerr << "error: " << failure << "\n";
        if (!placed.message.empty()) std::cerr << "error: " << placed.message << "\n";
        return status;
    }
    const RunPlacement placed = commit_completed(plan);
    if (!placed.message.empty()) std::cerr << "note: " << placed.message << "\n";
    std::cerr << "done      " << sim.steps() << " steps in " << fmt(loop_seconds) << " s, "
              << output_index << " outputs in " << placed.folder.string() << "\n";
    return status;
}

}  // namespace

RunStatus run_scene(const RunOptions& opt) {
    // The output folder is checked before anything is read or written.
    OutFolder plan;
    if (!opt.dry_run) {
        try {
            plan = plan_out_folder(opt.out, opt.scene, opt.overwrite);
        } catch (const OutFolderError& e) {
            std::cerr << "error: " << e.what() << "\n";
            return RunStatus::bad_input;
        }
    }
    std::optional<FolderLock> lock;
    try {
        return run_planned(opt, plan, lock);
    } catch (const std::exception& e) {
        if (!lock) throw;
        // A write failed (a full disk, a folder removed under the run) or memory ran out: the
        // run stops; what it wrote stays in DIR.partial, an earlier run in DIR is untouched.
        try {
            std::ifstream in(plan.partial / "run.json");
            nlohmann::json info = nlohmann::json::parse(in);
            info["status"] = "failed";
            info["error"] = e.what();
            write_json(plan.partial / "run.json", info);
        } catch (const std::exception&) {
            // The record cannot be updated either; the message says what happened.
        }
        std::cerr << "error: " << e.what() << "\n"
                  << "error: the run stopped; " << place_failed(plan).message << "\n";
        return RunStatus::failed;
    }
}

}  // namespace fiberdem::app
