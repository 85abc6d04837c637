#include "app/output/run_folder.hpp"

#include <fcntl.h>
#include <stdio.h>  // renameat2
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <nlohmann/json.hpp>
#include <system_error>

namespace fiberdem::app {
namespace fs = std::filesystem;

namespace {

bool starts_with(std::string_view s, std::string_view prefix) {
    return s.substr(0, prefix.size()) == prefix;
}
bool ends_with(std::string_view s, std::string_view suffix) {
    return s.size() >= suffix.size() && s.substr(s.size() - suffix.size()) == suffix;
}

std::string quoted(const fs::path& p) {
    // Appended piece by piece: GCC 12 warns (-Wrestrict, falsely) on "'" + string + "'".
    std::string q(1, '\'');
    q += p.string();
    q += '\'';
    return q;
}

/// "DIR<suffix>" beside DIR.
fs::path beside(const fs::path& dir, const std::string& suffix) {
    fs::path p = dir;
    p += suffix;
    return p;
}

/// The entries of a folder, or an OutFolderError naming it.
std::vector<std::string> entries_of(const fs::path& dir) {
    std::vector<std::string> names;
    std::error_code ec;
    for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec))
        names.push_back(it->path().filename().string());
    if (ec) throw OutFolderError(quoted(dir) + ": cannot list the folder: " + ec.message());
    return names;
}

/// True when `inner` is `outer` or inside it (both absolute and normal).
bool within(const fs::path& inner, const fs::path& outer) {
    auto i = inner.begin();
    for (auto o = outer.begin(); o != outer.end(); ++o, ++i) {
        if (o->empty()) continue;  // a trailing separator
        if (i == inner.end() || *i != *o) return false;
    }
    return true;
}

/// True when run.json in `dir` is a fiberdem run record (a JSON object with version and status).
bool holds_run_record(const fs::path& dir) {
    std::ifstream in(dir / "run.json");
    if (!in) return false;
    const nlohmann::json j = nlohmann::json::parse(in, nullptr, false);
    return j.is_object() && j.contains("version") && j.contains("status");
}

/// Renames `from` to `to`; an OutputError naming both on failure.
void rename_checked(const fs::path& from, const fs::path& to) {
    std::error_code ec;
    fs::rename(from, to, ec);
    if (ec)
        throw OutputError("cannot rename " + quoted(from) + " to " + quoted(to) + ": " +
                          ec.message());
}

/// The first of "DIR<suffix>", "DIR<suffix>-2", ... that does not exist.
fs::path free_name(const fs::path& dir, const std::string& suffix) {
    for (int k = 1;; ++k) {
        const fs::path p = beside(dir, k == 1 ? suffix : suffix + "-" + std::to_string(k));
        std::error_code ec;
        if (!fs::exists(fs::symlink_status(p, ec))) return p;
    }
}

/// True when `dir` is a mount point (its device differs from its parent's).
bool is_mount_point(const fs::path& dir) {
    struct stat self {
    }, parent{};
    if (::stat(dir.c_str(), &self) != 0 || ::stat(dir.parent_path().c_str(), &parent) != 0)
        return false;
    return self.st_dev != parent.st_dev;
}

}  // namespace

bool is_run_output_name(std::string_view name) {
    if (name == "run.json" || name == "energy.csv" || name == "breaks.csv") return true;
    if (name == "walls.vtu") return true;
    if (name == "particles.pvd" || name == "bonds.pvd" || name == "walls.pvd") return true;
    if (ends_with(name, ".tmp")) return true;  // a write cut off by a crash
    if (starts_with(name, "checkpoint")) return true;
    for (const std::string_view stem : {"particles_", "bonds_", "walls_"}) {
        if (!starts_with(name, stem) || !ends_with(name, ".vtu")) continue;
        const std::string_view digits = name.substr(stem.size(), name.size() - stem.size() - 4);
        if (!digits.empty() && digits.find_first_not_of("0123456789") == std::string_view::npos)
            return true;
    }
    return false;
}

std::vector<std::string> foreign_entries(const fs::path& dir, std::size_t max) {
    std::vector<std::string> foreign;
    for (const std::string& name : entries_of(dir)) {
        std::error_code ec;
        const bool file = fs::is_regular_file(fs::symlink_status(dir / name, ec));
        if (!file || !is_run_output_name(name)) foreign.push_back(name);
        if (foreign.size() >= max) break;
    }
    return foreign;
}

OutFolder plan_out_folder(const fs::path& out, const fs::path& scene_file, bool overwrite) {
    if (out.empty()) throw OutFolderError("--out: an empty path is not a folder");
    std::error_code ec;
    // "runs/r1/", ".", "..", links: the folder they name.
    fs::path target = fs::weakly_canonical(fs::absolute(out), ec);
    if (ec) throw OutFolderError("--out " + quoted(out) + ": " + ec.message());
    if (target.filename().empty()) target = target.parent_path();
    OutFolder plan;
    plan.target = target;
    plan.partial = beside(target, ".partial");
    const std::string named = "--out " + quoted(out) +
                              (out.lexically_normal() == target ? "" : " (" + quoted(target) + ")");
    if (target == target.root_path()) throw OutFolderError(named + ": the root folder");

    const fs::path cwd = fs::current_path(ec);
    if (!ec && within(cwd, target))
        throw OutFolderError(named +
                             " is the current folder or contains it: give a new folder "
                             "for the run, e.g. --out runs/r1");
    const fs::path scene = fs::weakly_canonical(fs::absolute(scene_file), ec);
    if (!ec && within(scene, target))
        throw OutFolderError(named + " contains the scene file " + quoted(scene_file) +
                             ": give a new folder for the run, e.g. --out runs/r1");

    // The nearest folder that exists must be a folder (not a file the path runs through).
    for (fs::path up = target.parent_path(); !up.empty(); up = up.parent_path()) {
        const fs::file_status s = fs::status(up, ec);
        if (!fs::exists(s)) {
            if (up == up.root_path()) break;
            continue;
        }
        if (!fs::is_directory(s))
            throw OutFolderError(named + ": " + quoted(up) + " is a file, not a folder");
        break;
    }
    const fs::file_status status = fs::status(target, ec);
    if (fs::exists(status)) {
        if (!fs::is_directory(status))
            throw OutFolderError(named + " is a file, not a folder: give a folder for the run");
        const std::vector<std::string> names = entries_of(target);
        if (!names.empty()) {
            const std::vector<std::string> foreign = foreign_entries(target);
            const bool run = foreign.empty() && holds_run_record(target);
            if (!overwrite) {
                throw OutFolderError(
                    named + " exists and is not empty (" + std::to_string(names.size()) +
                    " entries" + (run ? ", an earlier run" : "") + "): give a new folder" +
                    (run ? ", or --overwrite to replace the earlier run once this one completes"
                         : ""));
            }
            if (!run) {
                std::string what = foreign.empty() ? "no fiberdem run.json" : "";
                for (std::size_t k = 0; k < foreign.size(); ++k)
                    what += (k ? ", " : "") + foreign[k];
                throw OutFolderError(named + " does not hold a fiberdem run (it has " + what +
                                     "): --overwrite replaces only a folder of an earlier run; "
                                     "give a new folder");
            }
            plan.replaces_run = true;
        } else if (is_mount_point(target)) {
            throw OutFolderError(named +
                                 " is a mount point: a run's folder is renamed into place, give "
                                 "a folder inside it");
        }
    }

    const fs::file_status partial = fs::symlink_status(plan.partial, ec);
    if (fs::exists(partial)) {
        if (!fs::is_directory(partial))
            throw OutFolderError(quoted(plan.partial) +
                                 " is in the way (a run writes there first): move it");
        if (!FolderLock::try_lock(plan.partial))
            throw OutFolderError(quoted(plan.partial) +
                                 " is being written by another fiberdem run (it holds the lock): "
                                 "wait for it to end, or give another --out");
        if (!entries_of(plan.partial).empty()) {
            const std::vector<std::string> foreign = foreign_entries(plan.partial);
            if (!foreign.empty())
                throw OutFolderError(quoted(plan.partial) + " holds files a run does not write (" +
                                     foreign.front() + "): move them");
            if (!overwrite)
                throw OutFolderError(quoted(plan.partial) +
                                     " holds the output of a run that was stopped before it "
                                     "ended: keep what you need from it, then rerun with "
                                     "--overwrite (which removes it)");
            plan.clears_partial = true;
        }
    }
    return plan;
}

std::optional<FolderLock> FolderLock::try_lock(const fs::path& dir) {
    const int fd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
    if (fd < 0) throw OutputError(quoted(dir) + ": cannot open: " + std::strerror(errno));
    if (::flock(fd, LOCK_EX | LOCK_NB) != 0) {
        const int e = errno;
        ::close(fd);
        if (e == EWOULDBLOCK) return std::nullopt;
        throw OutputError(quoted(dir) + ": cannot lock: " + std::strerror(e));
    }
    return FolderLock(fd);
}

FolderLock::~FolderLock() {
    if (fd_ >= 0) ::close(fd_);
}

FolderLock open_partial(const OutFolder& plan) {
    std::error_code ec;
    fs::create_directories(plan.target.parent_path(), ec);
    if (ec)
        throw OutputError("cannot create the folder " + quoted(plan.target.parent_path()) + ": " +
                          ec.message());
    fs::create_directory(plan.partial, ec);
    if (ec) throw OutputError("cannot create " + quoted(plan.partial) + ": " + ec.message());
    std::optional<FolderLock> lock = FolderLock::try_lock(plan.partial);
    if (!lock)
        throw OutFolderError(quoted(plan.partial) +
                             " is being written by another fiberdem run (it holds the lock): "
                             "wait for it to end, or give another --out");
    // Under the lock: what is in the folder now is a killed run's, or another run's that ended.
    const std::vector<std::string> names = entries_of(plan.partial);
    if (!names.empty()) {
        if (!plan.clears_partial || !foreign_entries(plan.partial).empty())
            throw OutFolderError(quoted(plan.partial) +
                                 " was filled by another run meanwhile: give another --out");
        for (const std::string& name : names) {
            fs::remove(plan.partial / name, ec);
            if (ec)
                throw OutputError("cannot remove " + quoted(plan.partial / name) + ": " +
                                  ec.message());
        }
    }
    return std::move(*lock);
}

RunPlacement commit_completed(const OutFolder& plan) {
    std::error_code ec;
    const fs::file_status status = fs::status(plan.target, ec);
    if (!fs::exists(status)) {
        rename_checked(plan.partial, plan.target);
        return {plan.target, ""};
    }
    if (fs::is_directory(status) && fs::is_empty(plan.target, ec) && !ec) {
        rename_checked(plan.partial, plan.target);  // over an empty folder (POSIX rename)
        return {plan.target, ""};
    }
    // The folder changed during the run: replace it only as planned, and only if still a run.
    if (!plan.replaces_run || !foreign_entries(plan.target).empty() ||
        !holds_run_record(plan.target))
        throw OutputError(quoted(plan.target) +
                          " was filled during the run and is not replaced; this run's output is "
                          "in " +
                          quoted(plan.partial));
    // Swap the two folders atomically, so DIR always holds a complete run; where the file system
    // cannot, move the earlier run aside first.
    fs::path earlier = plan.partial;
    if (::renameat2(AT_FDCWD, plan.partial.c_str(), AT_FDCWD, plan.target.c_str(),
                    RENAME_EXCHANGE) != 0) {
        earlier = free_name(plan.target, ".replaced");
        rename_checked(plan.target, earlier);
        try {
            rename_checked(plan.partial, plan.target);
        } catch (const OutputError& e) {
            fs::rename(earlier, plan.target, ec);
            throw OutputError(std::string(e.what()) + "; this run's output is in " +
                              quoted(plan.partial) + ", the earlier run in " +
                              quoted(ec ? earlier : plan.target));
        }
    }
    fs::remove_all(earlier, ec);
    if (ec)
        return {plan.target, "the earlier run could not be removed from " + quoted(earlier) + ": " +
                                 ec.message()};
    return {plan.target, "replaced the earlier run in " + quoted(plan.target)};
}

RunPlacement place_diverged(const OutFolder& plan) {
    std::error_code ec;
    const fs::file_status status = fs::status(plan.target, ec);
    const bool free =
        !fs::exists(status) || (fs::is_directory(status) && fs::is_empty(plan.target, ec) && !ec);
    const fs::path to = free ? plan.target : free_name(plan.target, ".diverged");
    fs::rename(plan.partial, to, ec);
    if (ec)
        return {plan.partial, "its output stays in " + quoted(plan.partial) +
                                  " (cannot rename it to " + quoted(to) + ": " + ec.message() +
                                  ")"};
    if (free) return {to, ""};
    return {to, "the earlier run in " + quoted(plan.target) + " is kept; this run's output is in " +
                    quoted(to)};
}

RunPlacement place_failed(const OutFolder& plan) {
    std::error_code ec;
    const bool earlier = fs::exists(plan.target, ec);
    return {plan.partial,
            "what this run wrote stays in " + quoted(plan.partial) +
                " (incomplete; --overwrite removes it at the next run)" +
                (earlier ? "; the earlier run in " + quoted(plan.target) + " is untouched" : "")};
}

}  // namespace fiberdem::app
