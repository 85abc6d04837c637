#pragma once
// The clamped ends of a scene's fibers (fixed_first, fixed_last and their motions) as the
// engine's clamp groups (lib/integrate/clamps.hpp), and their columns in energy.csv.

#include <string>
#include <vector>

#include "app/build_model.hpp"
#include "app/scene.hpp"
#include "lib/integrate/clamps.hpp"

namespace fiberdem::app {

/// One end of one source's fibers: every fiber's clamped spheres at that end.
struct ClampEnd {
    int source = 0;                   ///< index into Scene::fibers
    bool first = true;                ///< the first spheres, or the last
    std::string name;                 ///< "fibers_0_first": the prefix of its energy.csv columns
    std::vector<std::size_t> groups;  ///< its groups in clamp_groups (one per fiber)
};

/// The clamp groups of `model` (one per fiber and clamped end) and the ends they make up, in
/// source order, first ends before last ones.
struct ClampSet {
    std::vector<ClampMotion> groups;
    std::vector<ClampEnd> ends;
};
ClampSet clamp_set(const Scene& scene, const Model& model);

/// energy.csv's columns of the ends: per end its load's force and torque (x, y, z).
std::vector<std::string> clamp_columns(const std::vector<ClampEnd>& ends);

}  // namespace fiberdem::app
