// What a run can represent and afford (app/run_limits): the time step and step count, the
// output interval in whole steps, and the memory estimate against the available memory.

#include "app/run_limits.hpp"

#include <catch2/catch.hpp>
#include <cmath>
#include <limits>

using namespace fiberdem;
using namespace fiberdem::app;

namespace {

Scene scene_of(double duration, std::optional<double> dt) {
    Scene s;
    s.file = "scene.toml";
    s.simulation.duration = duration;
    s.simulation.dt = dt;
    return s;
}

}  // namespace

TEST_CASE("run limits: dt must be finite and positive, the step count at most 2^53",
          "[run_limits]") {
    const double nan = std::numeric_limits<double>::quiet_NaN();
    CHECK_FALSE(check_time_step(scene_of(1.0, 1e-3), 1e-3, std::nullopt, std::nullopt));
    // duration / dt = 1e27 steps.
    const auto many = check_time_step(scene_of(1e-3, 1e-30), 1e-30, std::nullopt, std::nullopt);
    REQUIRE(many);
    CHECK_THAT(*many, Catch::Contains("simulation.duration = 0.001 s at dt = 1e-30 s is 1e+27 "
                                      "steps") &&
                          Catch::Contains("2^53"));
    // Exactly 2^53 steps is the largest run.
    CHECK_FALSE(check_time_step(scene_of(max_steps, 1.0), 1.0, std::nullopt, std::nullopt));
    CHECK(check_time_step(scene_of(2.0 * max_steps, 1.0), 1.0, std::nullopt, std::nullopt));
    // --steps: the duration does not count, dt still does.
    CHECK_FALSE(check_time_step(scene_of(1e300, 1e-30), 1e-30, std::nullopt, 10L));
    TimeStepLimit bond{"cohesion fiber bonds", "normal", nan, nan, 0.0};
    const auto auto_nan = check_time_step(scene_of(1.0, std::nullopt), nan, bond, 10L);
    REQUIRE(auto_nan);
    CHECK_THAT(*auto_nan, Catch::Contains("dt = \"auto\" gives dt = nan") &&
                              Catch::Contains("cohesion fiber bonds (normal)"));
    CHECK(check_time_step(scene_of(1.0, std::nullopt), 0.0, std::nullopt, std::nullopt));
}

TEST_CASE("run limits: the output interval is a whole number of steps, at least one",
          "[run_limits]") {
    constexpr long none = std::numeric_limits<long>::max();
    CHECK(output_every(0.01, 1e-3, 1000) == 10);
    CHECK(output_every(0.0104, 1e-3, 1000) == 10);  // rounded
    CHECK(output_every(0.0106, 1e-3, 1000) == 11);
    CHECK(output_every(1e-5, 1e-3, 1000) == 1);      // shorter than a step: every step
    CHECK(output_every(1e100, 1e-3, 1000) == none);  // beyond the end: first and last
    CHECK(output_every(1.0, 1e-3, 1000) == none);
    CHECK(output_every(0.0, 1e-3, 1000) == none);
}

TEST_CASE("run limits: the memory estimate refuses what the machine cannot hold", "[run_limits]") {
    const MemoryEstimate e = estimate_memory(1e9, 1e9);
    CHECK(e.bytes == 1e9 * bytes_per_sphere + 1e9 * bytes_per_bond);  // 500 + 100 B
    const auto refused = check_memory("fibers[0]", e, 8e9);
    REQUIRE(refused);
    CHECK_THAT(*refused, Catch::Contains("fibers[0]: about 1e+09 spheres and 1e+09 bonds") &&
                             Catch::Contains("600 GB") && Catch::Contains("8 GB available"));
    CHECK_FALSE(check_memory("fibers[0]", estimate_memory(1e3, 1e3), 8e9));
    CHECK_FALSE(check_memory("fibers[0]", e, std::nullopt));  // unknown: not refused
    const auto available = available_memory();
    REQUIRE(available);  // Linux
    CHECK(*available > 0.0);
}

TEST_CASE("run limits: masses, speeds and energies must be representable", "[run_limits]") {
    Scene scene = scene_of(1.0, std::nullopt);
    MaterialSpec m;
    m.name = "straw";
    m.density = 1000.0;
    scene.materials.push_back(m);
    scene.simulation.gravity = Vec3(0.0, 0.0, -9.81);
    Particles p;
    p.add(Vec3::Zero(), 0.5e-3, 1000.0, 0, 0);
    CHECK_FALSE(check_representable(scene, p, 1.0));
    // Gravity 1e300 m/s^2 for 1 s: 1e300 m/s, a kinetic energy beyond any double.
    scene.simulation.gravity = Vec3(0.0, 0.0, -1e300);
    const auto fast = check_representable(scene, p, 1.0);
    REQUIRE(fast);
    CHECK_THAT(*fast, Catch::Contains("simulation.gravity = 1e+300") &&
                          Catch::Contains("not representable"));
    // A mass below the normal doubles (density 1e-300 kg/m^3 x 5e-10 m^3).
    scene.simulation.gravity = Vec3(0.0, 0.0, -9.81);
    scene.materials[0].density = 1e-300;
    Particles light;
    light.add(Vec3::Zero(), 0.5e-3, 1e-300, 0, 0);
    const auto tiny = check_representable(scene, light, 1.0);
    REQUIRE(tiny);
    CHECK_THAT(*tiny, Catch::Contains("materials.straw.density = 1e-300"));
    // 1e290 kg at 0.01 m/s: the momentum squared overflows.
    Particles heavy;
    heavy.add(Vec3::Zero(), 0.5e-3, 1e300, 0, 0);
    CHECK(check_representable(scene, heavy, 1e-3));
}
