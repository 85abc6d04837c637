#pragma once
// Atomic replacement of output files (DESIGN.md §6): every file is written to "<name>.tmp" next to
// its final path and renamed over it only once complete, so a reader (ParaView, a post-processing
// script, a crashed run's survivor) never sees a half-written file under the final name.

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <filesystem>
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
/// and the system's reason (e.g. "No space left on device") if the file cannot be opened,
/// written or closed; the temporary is then removed and an earlier `path` is left as it was.
inline void write_text_file_atomically(const std::filesystem::path& path,
                                       std::string_view contents) {
    const std::filesystem::path tmp = tmp_path_for(path);
    const auto fail = [&](const char* what, int error) {
        std::error_code ignored;
        std::filesystem::remove(tmp, ignored);
        throw std::runtime_error(path.string() + ": cannot " + what + " " + tmp.string() + ": " +
                                 std::generic_category().message(error));
    };
    const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0666);
    if (fd < 0) fail("open", errno);
    for (std::size_t done = 0; done < contents.size();) {
        const ssize_t n = ::write(fd, contents.data() + done, contents.size() - done);
        if (n < 0 && errno == EINTR) continue;
        if (n <= 0) {
            const int error = n < 0 ? errno : EIO;
            ::close(fd);
            fail("write", error);
        }
        done += static_cast<std::size_t>(n);
    }
    if (::close(fd) != 0) fail("close", errno);
    commit_tmp_file(tmp, path);
}

}  // namespace fiberdem::app
