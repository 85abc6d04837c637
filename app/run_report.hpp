#pragma once
// What `fiberdem run` reports besides the series: the pipeline listing (stderr, --dry-run), the
// scene and limits echoed into run.json, and the performance block with --profile's breakdown
// (bench/README.md). The time loop itself is in run_loop.cpp.

#include <iosfwd>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "app/build_model.hpp"
#include "app/run.hpp"
#include "app/scene.hpp"
#include "lib/contact/sphere_contact_term.hpp"
#include "lib/simulation.hpp"
#include "lib/wall/mesh_wall.hpp"
#include "lib/wall/plane_wall.hpp"

namespace fiberdem::app {

/// x with `precision` significant digits.
std::string fmt(double x, int precision = 4);

// The contact and wall terms of a running simulation, for the CSV columns.
class ContactObservers {
  public:
    explicit ContactObservers(const Simulation& sim) {
        for (const auto& t : sim.terms()) {
            if (const auto* c = dynamic_cast<const SphereContactTerm*>(t.get())) spheres_ = c;
            if (const auto* c = dynamic_cast<const PlaneWallTerm*>(t.get())) planes_ = c;
            if (const auto* c = dynamic_cast<const MeshWallTerm*>(t.get())) meshes_ = c;
        }
    }
    std::size_t sphere_contacts() const { return spheres_ ? spheres_->contact_count() : 0; }
    const SphereContactTerm* sphere_term() const { return spheres_; }
    std::size_t wall_contacts() const {
        std::size_t n = 0;
        if (planes_)
            for (const std::size_t c : planes_->wall_contacts()) n += c;
        if (meshes_)
            for (std::size_t w = 0; w < meshes_->wall_count(); ++w)
                n += meshes_->contacts(w).size();
        return n;
    }
    /// Force of the spheres on each wall [N], in the order of [[walls]].
    std::vector<Vec3> wall_forces(const Scene& scene) const {
        std::vector<Vec3> f;
        std::size_t plane = 0, mesh = 0;
        for (const WallSpec& w : scene.walls) {
            if (w.type == WallSpec::Type::mesh)
                f.push_back(meshes_ ? meshes_->wall_forces()[mesh++] : Vec3::Zero());
            else
                f.push_back(planes_ ? planes_->wall_forces()[plane++] : Vec3::Zero());
        }
        return f;
    }

  private:
    const SphereContactTerm* spheres_ = nullptr;
    const PlaneWallTerm* planes_ = nullptr;
    const MeshWallTerm* meshes_ = nullptr;
};

/// Every time-step limit, for run.json.
nlohmann::json limits_json(const std::vector<TimeStepLimit>& limits);

/// The scene as resolved (every key with its unit), for run.json.
nlohmann::json scene_json(const Scene& s);

/// Model counts, bounding box, the assembled pipeline, every time-step limit and the chosen dt.
void print_pipeline(std::ostream& os, const Scene& scene, const Model& model, const Simulation& sim,
                    const std::vector<TimeStepLimit>& limits, double dt, long steps);

/// The performance block of run.json: throughput, work counts and, with --profile, the loop time
/// of each part of the step. rebuild_before_loop: neighbour-list time spent before the loop [s].
nlohmann::json performance_json(const Simulation& sim, const Model& model, const RunOptions& opt,
                                double loop_seconds, double output_seconds, double bond_updates,
                                double contact_updates, double wall_contact_updates,
                                const ContactObservers& contacts, double rebuild_before_loop);

/// --profile's table on stderr.
void print_profile(std::ostream& os, const nlohmann::json& perf);

}  // namespace fiberdem::app
