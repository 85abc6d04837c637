#include "app/checkpoint.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>
#include <vector>

#include "app/run_report.hpp"

namespace fiberdem::app {
namespace {

// The file: the header (fixed fields, then the version string), its checksum, then the payload
// (the named arrays), whose length and checksum the header holds.
constexpr char magic[8] = {'F', 'D', 'E', 'M', 'C', 'K', 'P', 'T'};
constexpr std::uint32_t byte_order_mark = 0x01020304;

/// Appends plain values to a byte buffer.
struct Writer {
    std::vector<unsigned char> bytes;
    void raw(const void* p, std::size_t n) {
        const auto* c = static_cast<const unsigned char*>(p);
        bytes.insert(bytes.end(), c, c + n);
    }
    template <class T>
    void value(const T& v) {
        raw(&v, sizeof v);
    }
    void string(const std::string& s) {
        value(static_cast<std::uint32_t>(s.size()));
        raw(s.data(), s.size());
    }
};

/// Reads plain values from a byte range; false once it would read past the end.
struct Reader {
    const unsigned char* at;
    const unsigned char* end;
    bool raw(void* p, std::size_t n) {
        if (static_cast<std::size_t>(end - at) < n) return false;
        std::memcpy(p, at, n);
        at += n;
        return true;
    }
    template <class T>
    bool value(T& v) {
        return raw(&v, sizeof v);
    }
    bool string(std::string& s, std::size_t max) {
        std::uint32_t n = 0;
        if (!value(n) || n > max || static_cast<std::size_t>(end - at) < n) return false;
        s.assign(reinterpret_cast<const char*>(at), n);
        at += n;
        return true;
    }
};

[[noreturn]] void fail(const std::filesystem::path& path, const std::string& what) {
    throw CheckpointError(path.string() + ": " + what);
}

std::string hex(std::uint64_t h) {
    char buffer[20];
    std::snprintf(buffer, sizeof buffer, "%016llx", static_cast<unsigned long long>(h));
    return buffer;
}

/// Writes all of `bytes` to the file descriptor; false on an error (errno set).
bool write_all(int fd, const unsigned char* bytes, std::size_t n) {
    while (n > 0) {
        const ssize_t w = ::write(fd, bytes, n);
        if (w < 0) {
            if (errno == EINTR) continue;
            return false;
        }
        bytes += w;
        n -= static_cast<std::size_t>(w);
    }
    return true;
}

/// The json without the keys a resume may change or that name files rather than contents.
void strip_for_hash(nlohmann::json& j) {
    if (j.is_object()) {
        j.erase("file");
        j.erase("duration_s");
        j.erase("checkpoint_interval_s");
        for (auto& [key, value] : j.items()) strip_for_hash(value);
    } else if (j.is_array()) {
        for (auto& value : j) strip_for_hash(value);
    }
}

template <class T>
std::uint64_t hash_array(const std::vector<T>& v, std::uint64_t h) {
    StateArchive a;  // its bytes: Eigen's coefficients, plain values as they are
    a.put("x", v);
    const auto& bytes = a.entries().begin()->second.bytes;
    return fnv1a(bytes.data(), bytes.size(), h);
}

}  // namespace

std::uint64_t fnv1a(const void* data, std::size_t bytes, std::uint64_t h) {
    const auto* c = static_cast<const unsigned char*>(data);
    for (std::size_t k = 0; k < bytes; ++k) {
        h ^= c[k];
        h *= 0x100000001b3ULL;
    }
    return h;
}

std::uint64_t scene_hash(const Scene& scene, const Model& model, double dt) {
    nlohmann::json j = scene_json(scene);
    strip_for_hash(j);
    j["viscous_damping"] = scene.simulation.viscous_damping;
    const std::string text = j.dump();
    std::uint64_t h = fnv1a(text.data(), text.size());
    const Particles& p = model.particles;
    h = hash_array(p.position, h);
    h = hash_array(p.velocity, h);
    h = hash_array(p.angular_velocity, h);
    h = hash_array(p.orientation, h);
    h = hash_array(p.radius, h);
    h = hash_array(p.mass, h);
    h = hash_array(p.fiber_id, h);
    h = hash_array(p.material, h);
    h = hash_array(p.fixed, h);
    h = hash_array(model.bonds.i, h);
    h = hash_array(model.bonds.j, h);
    h = hash_array(model.bonds.intact, h);
    for (const TriangleMesh& m : model.mesh_walls) {
        h = hash_array(m.vertices, h);
        h = hash_array(m.triangles, h);
    }
    return fnv1a(&dt, sizeof dt, h);
}

void write_checkpoint(const std::filesystem::path& path, const CheckpointHeader& header,
                      const StateArchive& state) {
    // The payload goes to the file piece by piece, from the archive's own arrays: a copy of it
    // in one buffer would double the checkpoint's share of the peak memory (the state again).
    // Its length and checksum, which the header holds, are computed over the same pieces first.
    std::vector<Writer> heads;  // per entry: its name, element size and byte count
    heads.reserve(state.entries().size());
    Writer count;
    count.value(static_cast<std::uint32_t>(state.entries().size()));
    std::uint64_t payload_bytes = count.bytes.size();
    std::uint64_t payload_hash = fnv1a(count.bytes.data(), count.bytes.size());
    for (const auto& [name, e] : state.entries()) {
        Writer& w = heads.emplace_back();
        w.string(name);
        w.value(e.element_size);
        w.value(static_cast<std::uint64_t>(e.size()));
        payload_hash = fnv1a(w.bytes.data(), w.bytes.size(), payload_hash);
        payload_hash = fnv1a(e.data(), e.size(), payload_hash);
        payload_bytes += w.bytes.size() + e.size();
    }
    Writer head;
    head.raw(magic, sizeof magic);
    head.value(checkpoint_format_version);
    head.value(byte_order_mark);
    head.value(header.scene_hash);
    head.value(header.spheres);
    head.value(header.bonds);
    head.value(header.step);
    head.value(header.time);
    head.value(header.dt);
    head.value(payload_bytes);
    head.value(payload_hash);
    head.string(header.version);
    head.value(fnv1a(head.bytes.data(), head.bytes.size()));

    std::filesystem::path tmp = path;
    tmp += ".tmp";
    const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
    if (fd < 0) throw std::runtime_error(tmp.string() + ": cannot create: " + std::strerror(errno));
    bool ok = write_all(fd, head.bytes.data(), head.bytes.size()) &&
              write_all(fd, count.bytes.data(), count.bytes.size());
    std::size_t k = 0;
    for (const auto& [name, e] : state.entries()) {
        ok = ok && write_all(fd, heads[k].bytes.data(), heads[k].bytes.size()) &&
             write_all(fd, e.data(), e.size());
        ++k;
    }
    ok = ok && ::fsync(fd) == 0;
    const int err = errno;
    if (::close(fd) != 0 || !ok) {
        ::unlink(tmp.c_str());
        throw std::runtime_error(
            tmp.string() + ": cannot write the checkpoint: " + std::strerror(ok ? errno : err));
    }
    if (::rename(tmp.c_str(), path.c_str()) != 0) {
        const int e = errno;
        ::unlink(tmp.c_str());
        throw std::runtime_error(path.string() + ": cannot rename " + tmp.string() +
                                 " into place: " + std::strerror(e));
    }
    // The rename is durable once the directory is on disk too.
    const std::filesystem::path dir = path.has_parent_path() ? path.parent_path() : ".";
    const int dfd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
    if (dfd >= 0) {
        ::fsync(dfd);
        ::close(dfd);
    }
}

Checkpoint read_checkpoint(const std::filesystem::path& path) {
    std::ifstream in(path, std::ios::binary);
    if (!in) fail(path, "cannot open the checkpoint (is this a run folder written with fiberdem?)");
    const std::vector<unsigned char> bytes((std::istreambuf_iterator<char>(in)),
                                           std::istreambuf_iterator<char>());
    Reader r{bytes.data(), bytes.data() + bytes.size()};
    char m[sizeof magic];
    if (!r.raw(m, sizeof m) || std::memcmp(m, magic, sizeof magic) != 0)
        fail(path, bytes.size() < sizeof magic
                       ? "truncated: " + std::to_string(bytes.size()) + " bytes, not a checkpoint"
                       : "not a fiberdem checkpoint (it does not begin with FDEMCKPT)");
    std::uint32_t version = 0, order = 0;
    if (!r.value(version)) fail(path, "truncated within its header");
    if (version != checkpoint_format_version)
        fail(path, "checkpoint format version " + std::to_string(version) + "; this fiberdem (" +
                       FIBERDEM_VERSION + ") reads version " +
                       std::to_string(checkpoint_format_version));
    if (!r.value(order)) fail(path, "truncated within its header");
    if (order != byte_order_mark) fail(path, "written on a machine of another byte order");
    Checkpoint c;
    CheckpointHeader& h = c.header;
    std::uint64_t payload_bytes = 0, payload_hash = 0, header_hash = 0;
    const bool head_ok = r.value(h.scene_hash) && r.value(h.spheres) && r.value(h.bonds) &&
                         r.value(h.step) && r.value(h.time) && r.value(h.dt) &&
                         r.value(payload_bytes) && r.value(payload_hash) &&
                         r.string(h.version, 256);
    const std::size_t head_size = static_cast<std::size_t>(r.at - bytes.data());
    if (!head_ok || !r.value(header_hash)) fail(path, "truncated within its header");
    if (fnv1a(bytes.data(), head_size) != header_hash)
        fail(path, "corrupt: the header's checksum does not match");
    const std::size_t expected = static_cast<std::size_t>(r.at - bytes.data()) + payload_bytes;
    if (bytes.size() != expected)
        fail(path, (bytes.size() < expected ? "truncated: " : "corrupt: ") +
                       std::to_string(bytes.size()) + " bytes, the header says " +
                       std::to_string(expected));
    if (fnv1a(r.at, payload_bytes) != payload_hash)
        fail(path, "corrupt: the state's checksum does not match (FNV-1a " +
                       hex(fnv1a(r.at, payload_bytes)) + ", the header says " + hex(payload_hash) +
                       ")");
    std::uint32_t count = 0;
    if (!r.value(count)) fail(path, "corrupt: no array count");
    for (std::uint32_t k = 0; k < count; ++k) {
        std::string name;
        StateArchive::Entry e;
        std::uint64_t n = 0;
        if (!r.string(name, 4096) || !r.value(e.element_size) || !r.value(n) ||
            e.element_size == 0 || n % e.element_size != 0 ||
            static_cast<std::uint64_t>(r.end - r.at) < n)
            fail(path, "corrupt: state array " + std::to_string(k) + " does not parse");
        e.bytes.assign(r.at, r.at + n);
        r.at += n;
        c.state.insert(name, std::move(e));
    }
    if (r.at != r.end) fail(path, "corrupt: bytes after the last state array");
    return c;
}

void check_checkpoint_matches(const std::filesystem::path& path, const CheckpointHeader& found,
                              const CheckpointHeader& expected) {
    if (found.version != expected.version)
        fail(path, "written by fiberdem " + found.version + ", this is fiberdem " +
                       expected.version + ": resume with the version that wrote it");
    if (found.scene_hash != expected.scene_hash)
        fail(path,
             "written for another scene: the scene file, a geometry file it reads or the "
             "time step changed since (scene hash " +
                 hex(expected.scene_hash) + ", the checkpoint's " + hex(found.scene_hash) + ")");
    if (found.spheres != expected.spheres || found.bonds != expected.bonds)
        fail(path, "holds " + std::to_string(found.spheres) + " spheres and " +
                       std::to_string(found.bonds) + " bonds, the scene builds " +
                       std::to_string(expected.spheres) + " and " + std::to_string(expected.bonds));
    if (found.dt != expected.dt) fail(path, "written with another dt");
}

}  // namespace fiberdem::app
