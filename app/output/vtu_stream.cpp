#include "app/output/vtu_stream.hpp"

#include <zlib.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <cstring>
#include <stdexcept>
#include <system_error>
#include <vector>

#include "app/output/atomic_file.hpp"

namespace fiberdem::app {
namespace {

/// Uncompressed bytes per block: VTK's default, which its reader and meshio take any size of.
constexpr std::size_t block_bytes = 32768;
/// Text is handed to the file in pieces of about this size.
constexpr std::size_t flush_bytes = 1 << 20;

constexpr char base64_digits[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";

/// Base64 of a byte stream given in pieces: whole groups of three bytes as they come, the rest
/// kept for the next piece, and the padding at the end.
class Base64 {
  public:
    explicit Base64(std::string& out) : out_(out) {}
    void add(const unsigned char* data, std::size_t n) {
        while (held_ > 0 && held_ < 3 && n > 0) {
            hold_[held_++] = *data++;
            --n;
        }
        if (held_ == 3) {
            group(hold_.data());
            held_ = 0;
        }
        // Through a small buffer: growing the string to its size first would fill it twice.
        const std::size_t whole = n - n % 3;
        char chunk[4096];
        for (std::size_t k = 0; k < whole;) {
            char* o = chunk;
            for (; k < whole && o + 4 <= chunk + sizeof chunk; k += 3, o += 4) {
                const unsigned v =
                    (unsigned{data[k]} << 16) | (unsigned{data[k + 1]} << 8) | data[k + 2];
                o[0] = base64_digits[v >> 18];
                o[1] = base64_digits[(v >> 12) & 63];
                o[2] = base64_digits[(v >> 6) & 63];
                o[3] = base64_digits[v & 63];
            }
            out_.append(chunk, static_cast<std::size_t>(o - chunk));
        }
        for (std::size_t k = whole; k < n; ++k) hold_[held_++] = data[k];
    }
    void finish() {
        if (held_ == 0) return;
        const unsigned char b1 = held_ > 1 ? hold_[1] : 0;
        const unsigned v = (unsigned{hold_[0]} << 16) | (unsigned{b1} << 8);
        out_ += base64_digits[v >> 18];
        out_ += base64_digits[(v >> 12) & 63];
        out_ += held_ > 1 ? base64_digits[(v >> 6) & 63] : '=';
        out_ += '=';
        held_ = 0;
    }

  private:
    void group(const unsigned char* g) {
        const unsigned v = (unsigned{g[0]} << 16) | (unsigned{g[1]} << 8) | g[2];
        out_ += base64_digits[v >> 18];
        out_ += base64_digits[(v >> 12) & 63];
        out_ += base64_digits[(v >> 6) & 63];
        out_ += base64_digits[v & 63];
    }
    std::string& out_;
    std::array<unsigned char, 3> hold_{};
    std::size_t held_ = 0;
};

std::size_t base64_length(std::size_t bytes) { return (bytes + 2) / 3 * 4; }

/// The blocks of one array in zlib's format, compressed only where zlib halves them. Measured
/// on the pile's files (4,000 spheres): zlib level 1 shrinks the ids, cells and constant arrays
/// to 1-35 % of their bytes, but the doubles of a state only to 60-97 % (positions, velocities
/// and forces of the falling pile 70 %, of the landed pile 93-97 %), at 10-30 times the time of
/// storing them: that was most of an output step's time. So the first block's first 2 KiB are
/// compressed as a sample; when the sample shrinks to half or less, the array's blocks are
/// compressed at level 1, else stored (deflate's stored blocks in zlib's format, which every
/// reader inflates). The choice depends on the data only.
class BlockPacker {
  public:
    BlockPacker() {
        // The sample's stream: a small window and hash (2 KiB need no more), which are cheap
        // to set up.
        if (deflateInit2(&sample_, 1, Z_DEFLATED, 9, 1, Z_DEFAULT_STRATEGY) != Z_OK)
            throw std::runtime_error("zlib: cannot start a stream");
    }
    ~BlockPacker() { deflateEnd(&sample_); }
    BlockPacker(const BlockPacker&) = delete;
    BlockPacker& operator=(const BlockPacker&) = delete;

    /// Compressed bytes of `size` bytes of `data` in `out` (compressBound(size) of them).
    std::size_t pack(const unsigned char* data, std::size_t size, unsigned char* out) {
        if (!decided_) {
            compress_ = worth_compressing(data, size);
            decided_ = true;
        }
        if (compress_) {
            uLongf n = compressBound(static_cast<uLong>(size));
            if (compress2(out, &n, data, static_cast<uLong>(size), 1) != Z_OK)
                throw std::runtime_error("zlib failed on a block of " + std::to_string(size) +
                                         " bytes");
            return static_cast<std::size_t>(n);
        }
        return store(data, size, out);
    }

  private:
    bool worth_compressing(const unsigned char* data, std::size_t size) {
        constexpr std::size_t sample_size = 2048;
        const std::size_t sample = size < sample_size ? size : sample_size;
        if (sample == 0 || deflateReset(&sample_) != Z_OK) return false;
        std::array<unsigned char, sample_size + sample_size / 8 + 64> scratch;  // > deflateBound
        sample_.next_in = const_cast<unsigned char*>(data);
        sample_.avail_in = static_cast<uInt>(sample);
        sample_.next_out = scratch.data();
        sample_.avail_out = static_cast<uInt>(scratch.size());
        if (deflate(&sample_, Z_FINISH) != Z_STREAM_END) return false;
        return 2 * sample_.total_out <= sample;
    }

    /// zlib's format with deflate's stored blocks (as level 0 writes it, without its setup):
    /// the header, blocks of at most 65,535 bytes, each with its length and the length's
    /// complement, and the Adler-32 checksum of the data.
    static std::size_t store(const unsigned char* data, std::size_t size, unsigned char* out) {
        unsigned char* o = out;
        *o++ = 0x78;  // deflate, 32 KiB window
        *o++ = 0x01;  // no preset dictionary, fastest level; (0x78 << 8 | 0x01) % 31 == 0
        std::size_t at = 0;
        do {
            const std::size_t len = std::min<std::size_t>(size - at, 65535);
            *o++ = at + len == size ? 1 : 0;  // the last block's flag; type 00: stored
            *o++ = static_cast<unsigned char>(len & 0xff);
            *o++ = static_cast<unsigned char>(len >> 8);
            *o++ = static_cast<unsigned char>(~len & 0xff);
            *o++ = static_cast<unsigned char>((~len >> 8) & 0xff);
            std::memcpy(o, data + at, len);
            o += len;
            at += len;
        } while (at < size);
        const uLong check = adler32(adler32(0, nullptr, 0), data, static_cast<uInt>(size));
        for (int shift = 24; shift >= 0; shift -= 8)
            *o++ = static_cast<unsigned char>((check >> shift) & 0xff);
        return static_cast<std::size_t>(o - out);
    }

    z_stream sample_{};
    bool decided_ = false;  // by the first block's sample, for all blocks of the array
    bool compress_ = false;
};

std::size_t type_size(VtuStream::Type type) {
    switch (type) {
        case VtuStream::Type::int32:
            return 4;
        case VtuStream::Type::uint8:
            return 1;
        case VtuStream::Type::float64:
            return 8;
    }
    return 1;
}

const char* type_name(VtuStream::Type type) {
    switch (type) {
        case VtuStream::Type::int32:
            return "Int32";
        case VtuStream::Type::uint8:
            return "UInt8";
        case VtuStream::Type::float64:
            return "Float64";
    }
    return "";
}

}  // namespace

VtuStream::VtuStream(std::filesystem::path path, std::size_t points, std::size_t cells)
    : path_(std::move(path)), tmp_(tmp_path_for(path_)) {
    out_.open(tmp_, std::ios::binary | std::ios::trunc);
    if (!out_) throw std::runtime_error(path_.string() + ": cannot open " + tmp_.string());
    buffer_.reserve(flush_bytes + flush_bytes / 2);
    put("<?xml version=\"1.0\"?>\n"
        "<VTKFile type=\"UnstructuredGrid\" version=\"1.0\" byte_order=\"LittleEndian\" "
        "header_type=\"UInt64\" compressor=\"vtkZLibDataCompressor\">\n"
        "  <UnstructuredGrid>\n"
        "    <Piece NumberOfPoints=\"" +
        std::to_string(points) + "\" NumberOfCells=\"" + std::to_string(cells) + "\">\n");
}

VtuStream::~VtuStream() {
    if (committed_) return;
    out_.close();
    std::error_code ignored;
    std::filesystem::remove(tmp_, ignored);
}

void VtuStream::put(const std::string& text) {
    buffer_ += text;
    if (buffer_.size() >= flush_bytes) flush();
}

void VtuStream::flush() {
    out_.write(buffer_.data(), static_cast<std::streamsize>(buffer_.size()));
    buffer_.clear();
    check();
}

void VtuStream::check() {
    // errno is the failed write's (a full disk: "No space left on device").
    if (!out_)
        throw std::runtime_error(path_.string() + ": cannot write " + tmp_.string() + ": " +
                                 std::generic_category().message(errno));
}

void VtuStream::begin(const char* section) { put(std::string("      <") + section + ">\n"); }

void VtuStream::end(const char* section) { put(std::string("      </") + section + ">\n"); }

void VtuStream::array(const char* name, Type type, int components, std::size_t values,
                      const std::function<void(std::size_t, std::size_t, void*)>& fill) {
    std::string tag =
        std::string("        <DataArray type=\"") + type_name(type) + "\" Name=\"" + name + "\"";
    if (components != 1) tag += " NumberOfComponents=\"" + std::to_string(components) + "\"";
    put(tag + " format=\"binary\">\n          ");

    // The header (blocks, block size, size of a partial last block, each block's compressed
    // size) precedes the data, but the sizes are known only once the blocks are compressed:
    // its place is kept, of the length it will have, and written last.
    const std::size_t size = type_size(type);
    const std::size_t per_block = block_bytes / size;
    const std::size_t blocks = (values + per_block - 1) / per_block;
    std::vector<std::uint64_t> header(3 + blocks);
    header[0] = blocks;
    header[1] = per_block * size;
    header[2] = values % per_block * size;
    flush();
    const std::streampos header_at = out_.tellp();
    buffer_.append(base64_length(header.size() * sizeof(std::uint64_t)), 'A');

    std::vector<unsigned char> raw(per_block * size);
    std::vector<unsigned char> packed(compressBound(static_cast<uLong>(raw.size())) + 16);
    BlockPacker packer;
    Base64 text(buffer_);
    for (std::size_t b = 0; b < blocks; ++b) {
        const std::size_t first = b * per_block;
        const std::size_t count = std::min(per_block, values - first);
        fill(first, count, raw.data());
        const std::size_t n = packer.pack(raw.data(), count * size, packed.data());
        header[3 + b] = n;
        text.add(packed.data(), n);
        if (buffer_.size() >= flush_bytes) flush();
    }
    text.finish();
    flush();
    const std::streampos end_at = out_.tellp();
    out_.seekp(header_at);
    std::string head;
    Base64 head_text(head);
    head_text.add(reinterpret_cast<const unsigned char*>(header.data()),
                  header.size() * sizeof(std::uint64_t));
    head_text.finish();
    out_.write(head.data(), static_cast<std::streamsize>(head.size()));
    out_.seekp(end_at);
    check();
    put("\n        </DataArray>\n");
}

void VtuStream::array(const char* name, int components, std::span<const double> values) {
    array(name, Type::float64, components, values.size(),
          [&](std::size_t first, std::size_t count, void* out) {
              std::memcpy(out, values.data() + first, count * sizeof(double));
          });
}

void VtuStream::array(const char* name, std::span<const std::int32_t> values) {
    array(name, Type::int32, 1, values.size(),
          [&](std::size_t first, std::size_t count, void* out) {
              std::memcpy(out, values.data() + first, count * sizeof(std::int32_t));
          });
}

void VtuStream::array(const char* name, std::span<const std::uint8_t> values) {
    array(name, Type::uint8, 1, values.size(),
          [&](std::size_t first, std::size_t count, void* out) {
              std::memcpy(out, values.data() + first, count);
          });
}

void VtuStream::commit() {
    put("    </Piece>\n"
        "  </UnstructuredGrid>\n"
        "</VTKFile>\n");
    flush();
    out_.close();
    check();
    committed_ = true;
    commit_tmp_file(tmp_, path_);
}

}  // namespace fiberdem::app
