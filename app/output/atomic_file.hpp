#pragma once
// Atomic replacement of output files (DESIGN.md §6): every file is written to "<name>.tmp" next to
// its final path and renamed over it only once complete, so a reader (ParaView, a post-processing
// script, a crashed run's survivor) never sees a half-written file under the final name.

#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>
#include <string_view>
#include <system_error>

namespace fiberdem::app {

/// The temporary name a file is written under before it is renamed: "<path>.tmp".
inline std::filesystem::path tmp_path_for(const std::filesystem::path& path) {
    std::filesystem::path tmp = path;
    tmp += ".tmp";
    return tmp;
}

/// Renames the complete temporary file `tmp` over `path` (atomic on POSIX within one file system).
/// Throws std::runtime_error naming `path` if the rename fails; the temporary is then removed.
inline void commit_tmp_file(const std::filesystem::path& tmp, const std::filesystem::path& path) {
    std::error_code ec;
    std::filesystem::rename(tmp, path, ec);
    if (ec) {
        std::error_code ignored;
        std::filesystem::remove(tmp, ignored);
        throw std::runtime_error(path.string() + ": cannot rename " + tmp.string() +
                                 " into place: " + ec.message());
    }
}

/// Writes `contents` to `path` atomically (tmp + rename). Throws std::runtime_error naming `path`
/// if the file cannot be opened or written.
inline void write_text_file_atomically(const std::filesystem::path& path,
                                       std::string_view contents) {
    const std::filesystem::path tmp = tmp_path_for(path);
    {
        std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
        if (!out) throw std::runtime_error(path.string() + ": cannot open " + tmp.string());
        out.write(contents.data(), static_cast<std::streamsize>(contents.size()));
        out.close();
        if (!out) {
            std::error_code ignored;
            std::filesystem::remove(tmp, ignored);
            throw std::runtime_error(path.string() + ": cannot write " + tmp.string());
        }
    }
    commit_tmp_file(tmp, path);
}

}  // namespace fiberdem::app
