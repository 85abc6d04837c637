// The rules of a run's output folder (app/output/run_folder): what --out may name, what
// --overwrite replaces, the lock, and where a finished or failed run ends up.

#include "app/output/run_folder.hpp"

#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>
#include <string>

#include "tests/app/temp_dir.hpp"

namespace fs = std::filesystem;
using fiberdem::app::commit_completed;
using fiberdem::app::FolderLock;
using fiberdem::app::is_run_output_name;
using fiberdem::app::open_partial;
using fiberdem::app::OutFolderError;
using fiberdem::app::place_diverged;
using fiberdem::app::plan_out_folder;
using fiberdem::test::TempDir;

namespace {

std::string read(const fs::path& p) {
    std::ifstream in(p);
    return std::string(std::istreambuf_iterator<char>(in), {});
}

/// A complete earlier run in `dir`: run.json, energy.csv and one particles file.
void earlier_run(const TempDir& t, const std::string& dir, const std::string& tag = "old") {
    t.write(dir + "/run.json",
            R"({"version": "1", "status": "completed", "tag": ")" + tag + "\"}\n");
    t.write(dir + "/energy.csv", "step,time\n0,0\n");
    t.write(dir + "/particles_000000.vtu", "<VTKFile/>\n");
}

/// plan_out_folder's message for `out`, or "" when it accepts it.
std::string refusal(const fs::path& out, const fs::path& scene, bool overwrite) {
    try {
        plan_out_folder(out, scene, overwrite);
    } catch (const OutFolderError& e) {
        return e.what();
    }
    return "";
}

}  // namespace

TEST_CASE("run folder: the names a run writes, and nothing else", "[run_folder]") {
    for (const char* name : {"run.json", "energy.csv", "breaks.csv", "particles.pvd", "bonds.pvd",
                             "walls.pvd", "walls.vtu", "particles_000000.vtu", "bonds_1234567.vtu",
                             "walls_000010.vtu", "run.json.tmp", "checkpoint.bin"})
        CHECK(is_run_output_name(name));
    for (const char* name : {"thesis.tex", "particles_.vtu", "particles_00a0.vtu", "notes.txt",
                             "scene.toml", "bonds_000000.vtu.bak", "breaks.csv.bak"})
        CHECK_FALSE(is_run_output_name(name));
}

TEST_CASE("run folder: a new or empty folder is taken; trailing slashes name the same folder",
          "[run_folder]") {
    TempDir t;
    const fs::path scene = t.write("scenes/scene.toml", "");
    const auto plan = plan_out_folder(t.path / "runs/r1/", scene, false);
    CHECK(plan.target == fs::weakly_canonical(t.path / "runs/r1"));
    CHECK(plan.partial == fs::weakly_canonical(t.path) / "runs/r1.partial");
    CHECK_FALSE(plan.replaces_run);
    fs::create_directories(t.path / "empty");
    CHECK(refusal(t.path / "empty", scene, false).empty());
}

TEST_CASE(
    "run folder: a folder that is not empty is refused without --overwrite, and with it "
    "unless it is a run",
    "[run_folder]") {
    TempDir t;
    const fs::path scene = t.write("scenes/scene.toml", "");
    earlier_run(t, "runs/r1");
    CHECK_THAT(refusal(t.path / "runs/r1/", scene, false),
               Catch::Contains("exists and is not empty") && Catch::Contains("--overwrite"));
    CHECK(plan_out_folder(t.path / "runs/r1/", scene, true).replaces_run);

    t.write("mine/thesis.tex", "\\documentclass{article}\n");
    CHECK_THAT(refusal(t.path / "mine", scene, false), Catch::Contains("not empty"));
    CHECK_THAT(refusal(t.path / "mine", scene, true),
               Catch::Contains("does not hold a fiberdem run") && Catch::Contains("thesis.tex"));
    // A run folder with a file of the user's in it, and the folder of all runs.
    earlier_run(t, "runs/r2");
    t.write("runs/r2/notes.txt", "mine\n");
    CHECK_THAT(refusal(t.path / "runs/r2", scene, true), Catch::Contains("notes.txt"));
    CHECK_THAT(refusal(t.path / "runs", scene, true), Catch::Contains("does not hold"));
    // Without run.json it is not a run, even with only output names.
    t.write("runs/r3/energy.csv", "step\n");
    CHECK_THAT(refusal(t.path / "runs/r3", scene, true), Catch::Contains("run.json"));
}

TEST_CASE("run folder: a file, the current folder, its parents and the scene's folder are refused",
          "[run_folder]") {
    TempDir t;
    const fs::path scene = t.write("scenes/scene.toml", "");
    const fs::path file = t.write("mine/thesis.tex", "x");
    CHECK_THAT(refusal(file, scene, true), Catch::Contains("is a file, not a folder"));
    CHECK_THAT(refusal(file / "sub", scene, true), Catch::Contains("is a file, not a folder"));
    CHECK_THAT(refusal(t.path / "scenes", scene, true), Catch::Contains("contains the scene file"));
    CHECK_THAT(refusal(t.path, scene, true), Catch::Contains("contains the scene file"));
    const fs::path cwd = fs::current_path();
    fs::create_directories(t.path / "work/here");
    fs::current_path(t.path / "work/here");
    const std::string dot = refusal(".", scene, true), dotdot = refusal("..", scene, true);
    fs::current_path(cwd);
    CHECK_THAT(dot, Catch::Contains("current folder"));
    CHECK_THAT(dotdot, Catch::Contains("current folder"));
}

TEST_CASE("run folder: a locked .partial is refused; a killed run's asks for --overwrite",
          "[run_folder]") {
    TempDir t;
    const fs::path scene = t.write("scenes/scene.toml", "");
    const auto plan = plan_out_folder(t.path / "runs/r1", scene, false);
    {
        const FolderLock held = open_partial(plan);
        CHECK_THAT(refusal(t.path / "runs/r1", scene, true),
                   Catch::Contains("being written by another fiberdem run"));
        CHECK_THROWS_AS(open_partial(plan), OutFolderError);
        t.write("runs/r1.partial/run.json", R"({"version": "1", "status": "running"})");
    }
    // The lock went with its holder; what it wrote stays until --overwrite.
    CHECK_THAT(refusal(t.path / "runs/r1", scene, false), Catch::Contains("stopped before"));
    const auto again = plan_out_folder(t.path / "runs/r1", scene, true);
    CHECK(again.clears_partial);
    const FolderLock lock = open_partial(again);
    CHECK(fs::is_empty(again.partial));
}

TEST_CASE("run folder: a completed run replaces the earlier one; a diverged one goes beside it",
          "[run_folder]") {
    TempDir t;
    const fs::path scene = t.write("scenes/scene.toml", "");
    earlier_run(t, "runs/r1", "old");
    const auto plan = plan_out_folder(t.path / "runs/r1", scene, true);
    {
        const FolderLock lock = open_partial(plan);
        earlier_run(t, "runs/r1.partial", "diverged");
        const auto placed = place_diverged(plan);
        CHECK(placed.folder == plan.target.string() + ".diverged");
        CHECK_THAT(read(plan.target / "run.json"), Catch::Contains("\"old\""));
        CHECK_THAT(read(placed.folder / "run.json"), Catch::Contains("\"diverged\""));
    }
    const auto plan2 = plan_out_folder(t.path / "runs/r1", scene, true);
    const FolderLock lock = open_partial(plan2);
    earlier_run(t, "runs/r1.partial", "new");
    commit_completed(plan2);
    CHECK_THAT(read(plan2.target / "run.json"), Catch::Contains("\"new\""));
    CHECK_FALSE(fs::exists(plan2.partial));
    // Nothing else was made or left beside it but the diverged run.
    std::size_t beside = 0;
    for (const auto& e : fs::directory_iterator(t.path / "runs")) beside += e.exists();
    CHECK(beside == 2);
}
