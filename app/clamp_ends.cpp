#include "app/clamp_ends.hpp"

namespace fiberdem::app {

ClampSet clamp_set(const Scene& scene, const Model& model) {
    ClampSet set;
    for (std::size_t s = 0; s < scene.fibers.size(); ++s) {
        const FiberSpec& spec = scene.fibers[s];
        for (const bool first : {true, false}) {
            const int k = first ? spec.fixed_first : spec.fixed_last;
            if (k <= 0) continue;
            ClampEnd end;
            end.source = static_cast<int>(s);
            end.first = first;
            end.name = "fibers_" + std::to_string(s) + (first ? "_first" : "_last");
            for (const FiberRecord& f : model.fibers) {
                if (f.source != static_cast<int>(s)) continue;
                ClampMotion m;
                m.velocity = first ? spec.fixed_first_velocity : spec.fixed_last_velocity;
                m.angular_velocity =
                    first ? spec.fixed_first_angular_velocity : spec.fixed_last_angular_velocity;
                const std::size_t n = std::min<std::size_t>(static_cast<std::size_t>(k), f.count);
                for (std::size_t j = 0; j < n; ++j)
                    m.spheres.push_back(
                        static_cast<std::int32_t>(first ? f.first + j : f.first + f.count - n + j));
                end.groups.push_back(set.groups.size());
                set.groups.push_back(std::move(m));
            }
            if (!end.groups.empty()) set.ends.push_back(std::move(end));
        }
    }
    return set;
}

std::vector<std::string> clamp_columns(const std::vector<ClampEnd>& ends) {
    std::vector<std::string> columns;
    for (const ClampEnd& e : ends)
        for (const char* what : {"force", "torque"})
            for (const char* axis : {"x", "y", "z"})
                columns.push_back(e.name + "_" + what + "_" + axis);
    return columns;
}

}  // namespace fiberdem::app
