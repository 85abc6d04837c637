#include "app/run_report.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <ostream>
#include <sstream>

#include "app/run_limits.hpp"
#include "lib/bond/bond_term.hpp"
#include "lib/parallel.hpp"

namespace fiberdem::app {

std::string fmt(double x, int precision) {
    std::ostringstream s;
    s.precision(precision);
    s << x;
    return s.str();
}

nlohmann::json limits_json(const std::vector<TimeStepLimit>& limits) {
    nlohmann::json a = nlohmann::json::array();
    for (const auto& l : limits)
        a.push_back({{"term", l.term},
                     {"mode", l.mode},
                     {"dt_critical_s", l.dt},
                     {"omega_rad_per_s", l.omega},
                     {"zeta", l.zeta}});
    return a;
}

nlohmann::json scene_json(const Scene& s) {
    nlohmann::json j;
    j["file"] = s.file.string();
    j["simulation"] = {
        {"duration_s", s.simulation.duration},
        {"dt", s.simulation.dt ? nlohmann::json(*s.simulation.dt) : "auto"},
        {"dt_safety", s.simulation.dt_safety},
        {"output_interval_s", s.simulation.output_interval},
        {"checkpoint_interval_s", s.simulation.checkpoint_interval},
        {"gravity_m_per_s2",
         {s.simulation.gravity.x(), s.simulation.gravity.y(), s.simulation.gravity.z()}},
        {"bending", s.simulation.bending}};
    for (const auto& m : s.materials)
        j["materials"][m.name] = {{"density", m.density},
                                  {"fiberStiffnessYM", m.fiber.Y},
                                  {"fiberPoissonsRatio", m.fiber.nu},
                                  {"fiberNormalDampingRatio", m.fiber.D_n},
                                  {"fiberTangentialDampingRatio", m.fiber.D_t},
                                  {"youngsModulus", m.contact.E},
                                  {"poissonsRatio", m.contact.nu},
                                  {"coefficientRestitution", m.contact.e},
                                  {"coefficientFriction", m.contact.mu}};
    // Only the keys given: a scene without them reports (and hashes) as before.
    for (const auto& m : s.materials) {
        if (std::isfinite(m.fiber.sigma_t))
            j["materials"][m.name]["fiberTensileStrength"] = m.fiber.sigma_t;
        if (std::isfinite(m.fiber.tau_s))
            j["materials"][m.name]["fiberShearStrength"] = m.fiber.tau_s;
        if (std::isfinite(m.fiber.sigma_y))
            j["materials"][m.name]["fiberYieldStress"] = m.fiber.sigma_y;
        if (m.contact.k_c > 0.0) j["materials"][m.name]["cohesionEnergyDensity"] = m.contact.k_c;
    }
    for (const auto& f : s.fibers) {
        j["fibers"].push_back(
            {{"file", f.file.string()},
             {"material", s.materials[f.material].name},
             {"radius", f.radius},
             {"spacing", f.touching ? nlohmann::json("touching") : nlohmann::json(f.spacing)},
             {"maxDistanceBond", f.max_distance_bond},
             {"maxDistanceBondFactor", f.max_distance_bond_factor},
             {"keep_original_shape", f.keep_original_shape},
             {"fit", f.fit == geometry::Fit::spacing ? "spacing" : "length"},
             {"fixed_first", f.fixed_first},
             {"fixed_last", f.fixed_last},
             {"scale", f.placement.scale}});
        // gmsh groups with their resolved properties, and the copies.
        for (const auto& g : f.groups)
            j["fibers"].back()["groups"].push_back(
                {{"name", g.name},
                 {"material", s.materials[std::size_t(g.material)].name},
                 {"radius", g.radius},
                 {"spacing", g.spacing},
                 {"maxDistanceBond", g.max_distance_bond},
                 {"keep_original_shape", g.keep_original_shape},
                 {"fit", g.fit == geometry::Fit::spacing ? "spacing" : "length"}});
        if (f.copies.kind == CopiesSpec::Kind::lattice)
            j["fibers"].back()["copies"] = {{"lattice", f.copies.lattice}};
        if (f.copies.kind == CopiesSpec::Kind::random)
            j["fibers"].back()["copies"] = {{"random", f.copies.count}, {"seed", f.copies.seed}};
    }
    for (const auto& sp : s.spheres) {
        j["spheres"].push_back(
            {{"file", sp.file.string()}, {"material", s.materials[std::size_t(sp.material)].name}});
        if (sp.radius) j["spheres"].back()["radius"] = *sp.radius;
        if (sp.copies.kind == CopiesSpec::Kind::lattice)
            j["spheres"].back()["copies"] = {{"lattice", sp.copies.lattice}};
        if (sp.copies.kind == CopiesSpec::Kind::random)
            j["spheres"].back()["copies"] = {{"random", sp.copies.count}, {"seed", sp.copies.seed}};
    }
    for (const auto& w : s.walls) {
        if (w.type == WallSpec::Type::mesh) {
            j["walls"].push_back({{"type", "mesh"},
                                  {"file", w.file.string()},
                                  {"groups", w.groups},
                                  {"flip_normals", w.flip_normals},
                                  {"material", s.materials[w.material].name}});
        } else if (w.type == WallSpec::Type::rectangle) {
            j["walls"].push_back({{"type", "rectangle"},
                                  {"centre", {w.point.x(), w.point.y(), w.point.z()}},
                                  {"normal", {w.normal.x(), w.normal.y(), w.normal.z()}},
                                  {"axis", {w.axis.x(), w.axis.y(), w.axis.z()}},
                                  {"half_size", {w.half_u, w.half_v}},
                                  {"material", s.materials[w.material].name}});
        } else {
            j["walls"].push_back({{"type", "plane"},
                                  {"point", {w.point.x(), w.point.y(), w.point.z()}},
                                  {"normal", {w.normal.x(), w.normal.y(), w.normal.z()}},
                                  {"material", s.materials[w.material].name}});
        }
        if (w.velocity != Vec3::Zero() || w.angular_velocity != Vec3::Zero()) {
            auto& last = j["walls"].back();
            last["velocity"] = {w.velocity.x(), w.velocity.y(), w.velocity.z()};
            last["angular_velocity"] = {w.angular_velocity.x(), w.angular_velocity.y(),
                                        w.angular_velocity.z()};
            if (w.rotation_centre)
                last["rotation_centre"] = {w.rotation_centre->x(), w.rotation_centre->y(),
                                           w.rotation_centre->z()};
        }
    }
    if (s.contacts.skin) j["contacts"]["skin"] = *s.contacts.skin;
    j["contacts"]["sphere_sphere"] = s.contacts.sphere_sphere == ContactsSpec::Mode::automatic
                                         ? "auto"
                                     : s.contacts.sphere_sphere == ContactsSpec::Mode::on ? "on"
                                                                                          : "off";
    return j;
}

void print_pipeline(std::ostream& os, const Scene& scene, const Model& model, const Simulation& sim,
                    const std::vector<TimeStepLimit>& limits, double dt, long steps) {
    const Box box = bounding_box(model.particles);
    os << "scene     " << scene.file.string() << "\n";
    os << "model     " << model.fibers.size() << " fibers, " << model.particles.size()
       << " spheres, " << model.bonds.size() << " bonds, "
       << model.walls.size() + model.mesh_walls.size() << " walls\n";
    // Per fiber source: what each [[fibers]] table gave.
    std::vector<std::size_t> fibers(scene.fibers.size()), spheres(scene.fibers.size()),
        bonds(scene.fibers.size());
    for (const FiberRecord& f : model.fibers) {
        ++fibers[std::size_t(f.source)];
        spheres[std::size_t(f.source)] += f.count;
    }
    for (std::size_t b = 0; b < model.bonds.size(); ++b) {
        const auto fiber = model.particles.fiber_id[std::size_t(model.bonds.i[b])];
        ++bonds[std::size_t(model.fibers[std::size_t(fiber)].source)];
    }
    for (std::size_t k = 0; k < scene.fibers.size(); ++k)
        os << "  " << scene.fibers[k].key << " (" << scene.fibers[k].file.filename().string()
           << "): " << fibers[k] << " fibers, " << spheres[k] << " spheres, " << bonds[k]
           << " bonds\n";
    for (const LooseRecord& r : model.loose)
        os << "  " << scene.spheres[std::size_t(r.source)].key << " ("
           << scene.spheres[std::size_t(r.source)].file.filename().string() << "): " << r.count
           << " loose spheres\n";
    for (std::size_t w = 0; w < model.mesh_walls.size(); ++w)
        os << "  mesh wall " << w << ": " << model.mesh_walls[w].triangles.size() << " triangles, "
           << model.mesh_walls[w].vertices.size() << " vertices\n";
    os << "bounds    [" << box.lo.transpose() << "] .. [" << box.hi.transpose() << "] m\n";
    const std::optional<double> available = available_memory();
    os << "memory    about " << format_bytes(model.memory.bytes) << " estimated for "
       << model.particles.size() << " spheres and " << model.bonds.size() << " bonds ("
       << bytes_per_sphere << " B per sphere, " << bytes_per_bond << " B per bond); "
       << (available ? format_bytes(*available) : std::string("unknown")) << " available\n";
    for (const auto& note : model.notes) os << "note      " << note << "\n";
    os << "pipeline\n";
    for (const auto& term : sim.terms())
        os << "  - " << term->name() << ": " << term->describe() << "\n";
    os << "  - velocity Verlet, exact rotation of the orientation\n";
    os << "time step limits\n";
    const auto gov = governing_limit(limits);
    for (const auto& l : limits)
        os << "  " << l.term << " / " << l.mode << ": dt_c = " << fmt(l.dt) << " s (omega "
           << fmt(l.omega) << " rad/s, zeta " << fmt(l.zeta) << ")"
           << (gov && l.dt == gov->dt ? "  <- governs" : "") << "\n";
    os << "dt        " << fmt(dt, 6) << " s"
       << (scene.simulation.dt ? " (given)"
                               : " (auto: " + fmt(scene.simulation.dt_safety) + " x critical)")
       << ", " << steps << " steps\n";
}

// The performance block of run.json (bench/README.md): throughput, work counts and, with
// --profile, the loop time of each part of the step.
nlohmann::json performance_json(const Simulation& sim, const Model& model, const RunOptions& opt,
                                double loop_seconds, double output_seconds, double bond_updates,
                                double contact_updates, double wall_contact_updates,
                                const ContactObservers& contacts, double rebuild_before_loop) {
    const double sphere_steps =
        static_cast<double>(model.particles.size()) * static_cast<double>(sim.steps());
    nlohmann::json j = {
        {"threads", opt.threads.value_or(available_cores())},
        {"loop_s", loop_seconds},
        {"steps", sim.steps()},
        {"spheres", model.particles.size()},
        {"bonds", model.bonds.count_intact()},
        {"sphere_steps_per_s", loop_seconds > 0 ? sphere_steps / loop_seconds : 0.0},
        {"bond_updates", bond_updates},
        // Bond evaluations outside the lanes (the last bonds % lane width, lib/bond/bond_term.cpp)
        {"bond_scalar_evaluations", model.bonds.scalar_evaluations},
        {"bond_lane_width", bond_lane_width()},
        {"contacts_end", contacts.sphere_contacts()},
        {"wall_contacts_end", contacts.wall_contacts()},
        {"neighbor_builds",
         contacts.sphere_term() ? contacts.sphere_term()->neighbor_list().builds() : 0},
        {"neighbor_pairs_end",
         contacts.sphere_term() ? contacts.sphere_term()->neighbor_list().pair_count() : 0}};
    if (const auto& choice = sim.team_size_choice()) {
        // The team size chosen by measurement (TeamSizeChoice): how often it changed, and the
        // steps that ran on one thread.
        j["team_size_switches"] = choice->switches();
        j["steps_on_one_thread"] = choice->steps_on_one();
    }
    if (!opt.profile) return j;
    j["contact_updates"] = contact_updates;
    j["wall_contact_updates"] = wall_contact_updates;
    const Simulation::Profile& prof = sim.profile();
    double bonds = 0.0, spheres = 0.0, walls = 0.0, neighbours = 0.0, other = 0.0;
    for (std::size_t k = 0; k < sim.terms().size(); ++k) {
        const ForceTerm* t = sim.terms()[k].get();
        const double x = prof.term_seconds[k];
        if (dynamic_cast<const SphereContactTerm*>(t) != nullptr) {
            // The list built with the initial forces is setup, not loop time.
            const double rebuild = contacts.sphere_term()->rebuild_seconds() - rebuild_before_loop;
            neighbours += rebuild;
            spheres += x - rebuild;
        } else if (t->name() == "cohesion fiber bonds") {
            bonds += x;
        } else if (dynamic_cast<const PlaneWallTerm*>(t) != nullptr ||
                   dynamic_cast<const MeshWallTerm*>(t) != nullptr) {
            walls += x;
        } else {
            other += x;  // gravity, viscous damping
        }
    }
    const double accounted =
        bonds + spheres + walls + neighbours + other + prof.integration_seconds + output_seconds;
    other += std::max(0.0, loop_seconds - accounted);  // energy check, loop, progress
    j["profile_s"] = {{"bonds", bonds},
                      {"contacts", spheres},
                      {"walls", walls},
                      {"neighbour search", neighbours},
                      {"integration", prof.integration_seconds},
                      {"output", output_seconds},
                      {"other", other}};
    // Only a team of several threads waits; a run of one thread has no entry.
    if (prof.thread_wait_seconds.size() > 1) j["thread_wait_s"] = prof.thread_wait_seconds;
    if (const std::vector<std::size_t> cut = sim.thread_spheres(); !cut.empty()) {
        j["team_cut"] = cut;
        j["team_cut_moves"] = prof.cut_moves;
    }
    if (bond_updates > 0) j["ns_per_bond_update"] = 1e9 * bonds / bond_updates;
    if (contact_updates > 0) j["ns_per_contact"] = 1e9 * spheres / contact_updates;
    if (wall_contact_updates > 0) j["ns_per_wall_contact"] = 1e9 * walls / wall_contact_updates;
    return j;
}

void print_profile(std::ostream& os, const nlohmann::json& perf) {
    const double loop = perf["loop_s"].get<double>();
    os << "profile   " << fmt(loop) << " s loop on " << perf["threads"].get<int>() << " thread(s), "
       << fmt(perf["sphere_steps_per_s"].get<double>()) << " sphere-steps/s\n";
    for (const auto& [part, seconds] : perf["profile_s"].items()) {
        const double x = seconds.get<double>();
        char line[160];
        std::snprintf(line, sizeof line, "  %-17s %9.4f s  %5.1f %%", part.c_str(), x,
                      loop > 0 ? 100.0 * x / loop : 0.0);
        os << line;
        if (part == "bonds" && perf.contains("ns_per_bond_update"))
            os << "  " << fmt(perf["ns_per_bond_update"].get<double>()) << " ns per bond update, "
               << perf["bond_scalar_evaluations"].get<std::uint64_t>() << " outside the lanes";
        if (part == "contacts" && perf.contains("ns_per_contact"))
            os << "  " << fmt(perf["ns_per_contact"].get<double>()) << " ns per contact";
        os << "\n";
    }
    if (perf.contains("thread_wait_s")) {
        // The team's imbalance: how long each thread waited for the others at the barriers of
        // the force team (bonds, contacts, before and after the kick).
        os << "  threads waited   ";
        const auto& waits = perf["thread_wait_s"];
        for (std::size_t t = 0; t < waits.size(); ++t) {
            const double x = waits[t].get<double>();
            char part[96];
            std::snprintf(part, sizeof part, "%s thread %zu %.4f s (%.1f %%)", t > 0 ? "," : "", t,
                          x, loop > 0 ? 100.0 * x / loop : 0.0);
            os << part;
        }
        os << "\n";
    }
    if (perf.contains("team_cut")) {
        // Where the threads' spheres begin and end, as the run's balancing left it.
        os << "  threads' spheres";
        const auto& cut = perf["team_cut"];
        for (std::size_t t = 0; t + 1 < cut.size(); ++t) {
            const auto first = cut[t].get<std::size_t>(), end = cut[t + 1].get<std::size_t>();
            os << (t > 0 ? "," : "") << " thread " << t << " " << first << "-"
               << (end > first ? end - 1 : first);
        }
        const auto moves = perf["team_cut_moves"].get<std::size_t>();
        os << " (the balancing moved the cut " << moves << (moves == 1 ? " time" : " times")
           << ")\n";
    }
}

}  // namespace fiberdem::app
