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
#include "app/checkpoint.hpp"
#include "app/output/breaks_csv.hpp"
#include "app/output/energy_csv.hpp"
#include "app/output/output_thread.hpp"
#include "app/output/run_folder.hpp"
#include "app/output/series_writer.hpp"
#include "app/output/state_copy.hpp"
#include "app/output/wall_mesh.hpp"
#include "app/resume.hpp"
#include "app/run_limits.hpp"
#include "app/run_report.hpp"
#include "app/stop_signal.hpp"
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
    /// first: the step the loop starts from (a resume's checkpoint), for the rate.
    Progress(bool enabled, long total, long first = 0)
        : enabled_(enabled && isatty(2)), total_(total), first_(first) {}
    void update(long step, double time) {
        if (!enabled_) return;
        const double elapsed = seconds_since(t0_);
        if (elapsed - last_ < 0.5 && step != total_) return;
        last_ = elapsed;
        const double frac = static_cast<double>(step) / static_cast<double>(total_);
        const double done = static_cast<double>(step - first_);
        const double eta = done > 0 ? elapsed * static_cast<double>(total_ - step) / done : 0.0;
        std::fprintf(stderr, "\rstep %ld/%ld  t = %.4g s  %5.1f%%  ETA %.0f s   ", step, total_,
                     time, 100.0 * frac, eta);
        if (step == total_) std::fprintf(stderr, "\n");
    }

  private:
    bool enabled_;
    long total_;
    long first_;
    Clock::time_point t0_ = Clock::now();
    double last_ = -1.0;
};

/// run_scene once the output folder is planned; `lock` is set once it writes into the folder.
RunStatus run_planned(const RunOptions& opt, const OutFolder& plan,
                      std::optional<FolderLock>& lock) {
    const auto t_setup = Clock::now();
    Scene scene;
    Model model;
    std::optional<ResumePoint> resume;  // fiberdem resume: the run folder and its checkpoint
    try {
        if (opt.resume) resume.emplace(open_run(*opt.resume));
        scene = load_scene(resume ? resume->scene_file : opt.scene);
        if (opt.duration) scene.simulation.duration = *opt.duration;
        model = build_model(scene);
    } catch (const SceneError& e) {
        std::cerr << "error: " << e.what() << "\n";
        return RunStatus::bad_input;
    } catch (const CheckpointError& e) {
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
    long steps =
        opt.steps
            ? *opt.steps
            : std::max(1L, static_cast<long>(std::ceil(scene.simulation.duration / dt - 1e-9)));
    // A resume continues from its checkpoint's step: --steps more steps, to --duration, or to
    // the end the run had planned.
    const long first_step = resume ? static_cast<long>(resume->checkpoint.header.step) : 0;
    if (resume) {
        if (opt.steps)
            steps = first_step + *opt.steps;
        else if (!opt.duration)
            steps = planned_steps(*resume);
        if (steps <= first_step) {
            std::cerr << "error: " << resume->dir.string() << ": its checkpoint is at step "
                      << first_step << " (t = " << fmt(resume->checkpoint.header.time, 6)
                      << " s), the end asked for is step " << steps
                      << ": give a later --duration or --steps N\n";
            return RunStatus::bad_input;
        }
    }

    if (const auto error =
            check_representable(scene, model.particles, static_cast<double>(steps) * dt)) {
        std::cerr << "error: " << *error << "\n";
        return RunStatus::bad_input;
    }
    set_thread_count(opt.threads.value_or(available_cores()));
    const CheckpointHeader run_header{FIBERDEM_VERSION,
                                      scene_hash(scene, model, dt),
                                      model.particles.size(),
                                      model.bonds.size(),
                                      0,
                                      0.0,
                                      dt};
    // The wall surfaces at t = 0 (the spheres' box there frames the planes), before a resume
    // moves the spheres.
    const WallMesh walls = wall_surfaces(scene, model);
    Simulation sim(model.particles, std::move(terms), dt, energy_floor(scene, model));
    if (resume) {
        try {
            check_checkpoint_matches(resume->checkpoint_path, resume->checkpoint.header,
                                     run_header);
            sim.import_state(resume->checkpoint.state);
        } catch (const CheckpointError& e) {  // names the file
            std::cerr << "error: " << e.what() << "\n";
            return RunStatus::bad_input;
        } catch (const StateError& e) {
            std::cerr << "error: " << resume->checkpoint_path.string() << ": " << e.what() << "\n";
            return RunStatus::bad_input;
        }
    }
    if (opt.dry_run) {
        print_pipeline(std::cout, scene, model, sim, limits, dt, steps);
        return RunStatus::completed;
    }
    print_pipeline(std::cerr, scene, model, sim, limits, dt, steps);

    // Output goes to OUT.partial, locked against a second run, and is renamed to OUT when the
    // run ends, so that a directory named OUT is always complete (app/output/run_folder.hpp).
    namespace fs = std::filesystem;
    // A resume writes into the run's folder, continuing its series (docs/output.md), under
    // the same lock as a live run's (open_run).
    const fs::path final_dir = resume ? resumed_final_dir(resume->dir) : plan.target;
    try {
        if (!resume) lock.emplace(open_partial(plan));  // a resume's: open_run took it
    } catch (const OutFolderError& e) {
        std::cerr << "error: " << e.what() << "\n";
        return RunStatus::bad_input;
    } catch (const OutputError& e) {
        std::cerr << "error: " << e.what() << "\n";
        return RunStatus::failed;
    }
    const fs::path dir = resume ? resume->dir : plan.partial;
    SeriesWriter writer(dir);
    // Fixed walls: one walls.vtu at t = 0. Moving walls: a walls file at every output step.
    if (!resume && !walls.triangles.empty() && !walls.moving()) writer.write_walls(walls);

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
    // With strengths, the breaks by cause (BreakCause), counted since t = 0.
    const bool strengths = bond_strengths(model);
    if (strengths)
        for (const char* c : {"broken_stretch", "broken_tension", "broken_shear"})
            all_columns.push_back(c);
    // With plastic bonds, the work of their flow since t = 0 (in total).
    const bool plastic = plastic_bonds(model);
    if (plastic) all_columns.push_back("plastic_work");
    const ContactObservers contact_terms(sim);
    // A resume's outputs: those up to its checkpoint (a kill after it leaves later ones, dropped
    // here so that the series has neither duplicates nor holes).
    const std::size_t outputs_at_start =
        resume ? resume->checkpoint.state.get_value<std::uint64_t>("run.outputs") : 0;
    if (resume && writer.continue_series(outputs_at_start) != outputs_at_start) {
        std::cerr << "error: " << (dir / "particles.pvd").string() << ": lists fewer than the "
                  << outputs_at_start << " outputs the checkpoint counts\n";
        return RunStatus::bad_input;
    }
    EnergyCsv csv = resume ? EnergyCsv::continued(dir / "energy.csv", all_columns,
                                                  static_cast<double>(first_step))
                           : EnergyCsv(dir / "energy.csv", all_columns);
    // Every bond that breaks, as found (the first evaluation's at step 0).
    std::optional<BreaksCsv> breaks_csv;
    if (model.bonds.size() > 0)
        breaks_csv = resume
                         ? BreaksCsv::continued(dir / "breaks.csv", static_cast<double>(first_step))
                         : BreaksCsv(dir / "breaks.csv");
    const auto record_breaks = [&]() {
        if (!model.bonds.breaks.empty())
            breaks_csv->rows(sim.steps(), model.bonds.take_breaks(), model.bonds, sim.particles());
    };
    record_breaks();

    nlohmann::json info;
    if (resume) info = resume->info;
    info["scene_file"] = fs::absolute(resume ? resume->scene_file : opt.scene).string();
    info["version"] = FIBERDEM_VERSION;
    info["scene"] = scene_json(scene);
    info["dt_s"] = dt;
    info["dt_auto"] = !scene.simulation.dt.has_value();
    info["time_step_limits"] = limits_json(limits);
    if (gov) info["governing_limit"] = gov->term + " / " + gov->mode;
    info["pipeline"] = nlohmann::json::array();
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

    std::size_t output_index = outputs_at_start;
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
        if (strengths)
            for (const std::uint64_t n : model.bonds.broken_by)
                row.push_back(static_cast<double>(n));
        if (plastic) row.push_back(e.plastic_work);
        csv.row(row);
        output_seconds += seconds_since(t0);
    };

    const double setup_seconds = seconds_since(t_setup);
    if (!resume) output();
    // Outputs every output_every steps: output times are exact multiples of dt.
    const long output_every = app::output_every(scene.simulation.output_interval, dt, steps);
    Progress progress(opt.progress, steps, first_step);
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
    long last_output_step =
        resume ? static_cast<long>(
                     resume->checkpoint.state.get_value<std::int64_t>("run.last_output_step"))
               : 0;
    // Checkpoints every checkpoint_every steps (counted from step 0, so that a resumed run
    // keeps the schedule), at the end, and on SIGINT/SIGTERM (docs/output.md).
    const double ck_interval = scene.simulation.checkpoint_interval;
    const long checkpoint_every = ck_interval > 0 ? std::max(1L, std::lround(ck_interval / dt))
                                                  : std::numeric_limits<long>::max();
    const auto checkpoint = [&]() {
        // The outputs it counts are on disk first (the output thread may still be writing one).
        output_thread.wait();
        StateArchive state = sim.export_state();
        state.put_value<std::uint64_t>("run.outputs", output_index);
        state.put_value<std::int64_t>("run.last_output_step", last_output_step);
        CheckpointHeader h = run_header;
        h.step = sim.steps();
        h.time = sim.time();
        write_checkpoint(dir / checkpoint_file_name, h, state);
    };
    const StopSignals stop_signals;
    for (long s = first_step + 1; s <= steps; ++s) {
        bond_updates += static_cast<double>(intact);  // the bonds intact when the step begins
        // A stop asked by a signal: the loop ends after this step with a checkpoint.
        const bool stop = StopSignals::requested();
        const bool checkpoint_now = stop || s % checkpoint_every == 0;
        sim.step();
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
        record_breaks();
        if (s % output_every == 0) {
            output();
            last_output_step = s;
        }
        if (stop && s < steps) {
            status = RunStatus::interrupted;
            break;
        }
        if (checkpoint_now && s < steps) checkpoint();
        progress.update(s, sim.time());
    }
    // The last state is an output and a checkpoint (a stopped run's too); a diverged run keeps
    // its last good checkpoint.
    const long last_step = static_cast<long>(sim.steps());
    if (status != RunStatus::diverged && last_output_step != last_step && last_step > 0) {
        output();
        last_output_step = last_step;
    }
    {
        const auto t0 = Clock::now();
        output_thread.wait();
        output_seconds += seconds_since(t0);
    }
    if (status != RunStatus::diverged) checkpoint();
    const double loop_seconds = seconds_since(t_loop);

    const char* status_name = status == RunStatus::completed     ? "completed"
                              : status == RunStatus::interrupted ? "interrupted"
                                                                 : "diverged";
    info["status"] = status_name;
    if (!failure.empty())
        info["error"] = failure;
    else
        info.erase("error");
    info["steps"] = sim.steps();
    info["time_s"] = sim.time();
    info["outputs"] = output_index;
    info["intact_bonds"] = model.bonds.count_intact();
    info["timings_s"] = {
        {"setup", setup_seconds},
        {"loop", loop_seconds},
        {"output", output_seconds},
        {"sphere_steps_per_s",
         loop_seconds > 0 ? static_cast<double>(model.particles.size()) *
                                static_cast<double>(sim.steps() - first_step) / loop_seconds
                          : 0.0}};
    // Each run and resume of the folder is a segment of its series.
    info["segments"].push_back({{"start_step", first_step},
                                {"end_step", sim.steps()},
                                {"start_time_s", static_cast<double>(first_step) * dt},
                                {"end_time_s", sim.time()},
                                {"threads", opt.threads.value_or(available_cores())},
                                {"status", status_name},
                                {"timings_s", info["timings_s"]}});
    info["performance"] = performance_json(
        sim, model, opt, loop_seconds, output_seconds - output_seconds_before_loop, bond_updates,
        contact_updates, wall_contact_updates, contact_terms, rebuild_before_loop);
    write_json(dir / "run.json", info);
    if (opt.profile) print_profile(std::cerr, info["performance"]);

    if (status == RunStatus::interrupted) {
        // Not complete: the folder keeps its .partial name (a resume finishes it).
        std::cerr << "stopped   by signal " << StopSignals::signal() << " after step "
                  << sim.steps() << " (t = " << fmt(sim.time(), 6)
                  << " s); checkpoint written. Continue with: fiberdem resume " << dir.string()
                  << "\n";
        return status;
    }
    if (resume) {
        // A resumed .partial folder that is now complete takes its final name, unless a folder
        // of that name exists (which stays untouched).
        std::error_code ec;
        if (status == RunStatus::completed && dir != final_dir && !fs::exists(final_dir))
            fs::rename(dir, final_dir, ec);
        const fs::path result_dir = fs::exists(dir) ? dir : final_dir;
        if (status == RunStatus::diverged) {
            std::cerr << "error: " << failure << "\n";
            return status;
        }
        std::cerr << "done      " << sim.steps() << " steps in " << fmt(loop_seconds) << " s, "
                  << output_index << " outputs in " << result_dir.string() << "\n";
        return status;
    }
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
    // A resume writes into its run's folder (run_planned locks it); an error while writing
    // ends it with the message, the checkpoint it started from intact.
    if (opt.resume) {
        std::optional<FolderLock> lock;
        return run_planned(opt, OutFolder{}, lock);
    }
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
