#include "app/run_setup.hpp"

#include <algorithm>
#include <cmath>
#include <iostream>

#include "app/run_limits.hpp"
#include "app/run_report.hpp"
#include "lib/parallel.hpp"

namespace fiberdem::app {
namespace {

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

/// dt: the scene's (with a warning above the critical step), or dt_safety x the governing
/// limit, or duration / 1000 when nothing limits the step (free spheres under gravity).
double choose_dt(const Scene& scene, const std::optional<TimeStepLimit>& gov) {
    if (scene.simulation.dt) {
        const double dt = *scene.simulation.dt;
        if (gov && dt > gov->dt)
            std::cerr << "warning: dt = " << fmt(dt) << " s is above the critical step "
                      << fmt(gov->dt) << " s of " << gov->term << " (" << gov->mode
                      << "); the run will likely diverge. dt = \"auto\" would use "
                      << fmt(scene.simulation.dt_safety * gov->dt) << " s\n";
        return dt;
    }
    if (gov) return scene.simulation.dt_safety * gov->dt;
    return scene.simulation.duration / 1000.0;
}

/// The step the run ends at; empty (with the message on stderr) when a resume asks for an end
/// before its checkpoint.
std::optional<long> choose_steps(const RunOptions& opt, const RunSetup& run) {
    // The first whole step at or after the duration, at least one.
    long steps = opt.steps ? *opt.steps
                           : std::max(1L, static_cast<long>(std::ceil(
                                              run.scene.simulation.duration / run.dt - 1e-9)));
    if (!run.resume) return steps;
    // A resume continues from its checkpoint's step: --steps more steps, to --duration, or to
    // the end the run had planned.
    if (opt.steps)
        steps = run.first_step + *opt.steps;
    else if (!opt.duration)
        steps = planned_steps(*run.resume);
    if (steps <= run.first_step) {
        std::cerr << "error: " << run.resume->dir.string() << ": its checkpoint is at step "
                  << run.first_step << " (t = " << fmt(run.resume->checkpoint.header.time, 6)
                  << " s), the end asked for is step " << steps
                  << ": give a later --duration or --steps N\n";
        return std::nullopt;
    }
    return steps;
}

}  // namespace

std::optional<RunStatus> prepare_run(const RunOptions& opt, RunSetup& run) {
    try {
        if (opt.resume) run.resume.emplace(open_run(*opt.resume));
        run.scene = load_scene(run.resume ? run.resume->scene_file : opt.scene);
        if (opt.duration) run.scene.simulation.duration = *opt.duration;
        run.model = build_model(run.scene);
    } catch (const SceneError& e) {
        std::cerr << "error: " << e.what() << "\n";
        return RunStatus::bad_input;
    } catch (const CheckpointError& e) {
        std::cerr << "error: " << e.what() << "\n";
        return RunStatus::bad_input;
    }
    const Scene& scene = run.scene;
    Model& model = run.model;

    auto terms = assemble_terms(scene, model);
    for (const auto& t : terms) {
        auto l = t->time_step_limits(model.particles);
        run.limits.insert(run.limits.end(), l.begin(), l.end());
    }
    run.gov = governing_limit(run.limits);
    run.dt = choose_dt(scene, run.gov);
    if (const auto error = check_time_step(scene, run.dt, run.gov, opt.steps)) {
        std::cerr << "error: " << *error << "\n";
        return RunStatus::bad_input;
    }
    run.first_step = run.resume ? static_cast<long>(run.resume->checkpoint.header.step) : 0;
    const auto steps = choose_steps(opt, run);
    if (!steps) return RunStatus::bad_input;
    run.steps = *steps;

    if (const auto error =
            check_representable(scene, model.particles, static_cast<double>(run.steps) * run.dt)) {
        std::cerr << "error: " << *error << "\n";
        return RunStatus::bad_input;
    }
    set_thread_count(opt.threads.value_or(available_cores()));
    run.run_header = CheckpointHeader{FIBERDEM_VERSION,
                                      scene_hash(scene, model, run.dt),
                                      model.particles.size(),
                                      model.bonds.size(),
                                      0,
                                      0.0,
                                      run.dt};
    // The wall surfaces at t = 0 (the spheres' box there frames the planes), before a resume
    // moves the spheres.
    run.walls = wall_surfaces(scene, model);
    ClampSet clamps = clamp_set(scene, model);
    run.clamp_ends = std::move(clamps.ends);
    Simulation& sim =
        run.sim.emplace(model.particles, std::move(terms), run.dt, energy_floor(scene, model),
                        Clamps(model.particles, std::move(clamps.groups)));
    if (run.resume) {
        try {
            check_checkpoint_matches(run.resume->checkpoint_path, run.resume->checkpoint.header,
                                     run.run_header);
            sim.import_state(run.resume->checkpoint.state);
        } catch (const CheckpointError& e) {  // names the file
            std::cerr << "error: " << e.what() << "\n";
            return RunStatus::bad_input;
        } catch (const StateError& e) {
            std::cerr << "error: " << run.resume->checkpoint_path.string() << ": " << e.what()
                      << "\n";
            return RunStatus::bad_input;
        }
    }
    return std::nullopt;
}

}  // namespace fiberdem::app
