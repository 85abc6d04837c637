#pragma once
// A VTK XML unstructured-grid file written as a stream (DESIGN.md §6): binary data inline,
// base64, in zlib blocks with a UInt64 header, as VTK's own writer lays it out, so that
// ParaView (VTK 9.2) and meshio 5.0 read it. It writes each array block by block from the
// caller's values, with no copy of the grid, and compresses only the blocks in which zlib finds
// something (vtu_stream.cpp): an output step of the pile took most of its time in VTK's
// compression, array ranges and base64 stream (issue 18). The file is written to "<path>.tmp"
// and renamed over `path` by commit(), so a .vtu that exists is complete.

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <functional>
#include <span>
#include <string>

namespace fiberdem::app {

class VtuStream {
  public:
    /// Opens "<path>.tmp" and writes the header of a grid of `points` points and `cells` cells.
    /// Throws std::runtime_error naming `path` if it cannot be opened.
    VtuStream(std::filesystem::path path, std::size_t points, std::size_t cells);
    /// Removes the temporary file unless commit() has run.
    ~VtuStream();
    VtuStream(const VtuStream&) = delete;
    VtuStream& operator=(const VtuStream&) = delete;

    /// <PointData>, <CellData>, <Points> or <Cells> ("PointData" ...), and its end. Arrays go
    /// between them in that order.
    void begin(const char* section);
    void end(const char* section);

    /// The VTK type names of the values an array may hold.
    enum class Type { int32, uint8, float64 };

    /// An array of `values` values (tuples x components) of `type`, made block by block:
    /// fill(first, count, out) writes values [first, first + count) to out (as many bytes as
    /// count values of the type).
    void array(const char* name, Type type, int components, std::size_t values,
               const std::function<void(std::size_t, std::size_t, void*)>& fill);
    /// An array from values in memory, as they are.
    void array(const char* name, int components, std::span<const double> values);
    void array(const char* name, std::span<const std::int32_t> values);
    void array(const char* name, std::span<const std::uint8_t> values);

    /// Ends the file and renames it over `path`. Throws std::runtime_error naming `path` if the
    /// file cannot be written.
    void commit();

  private:
    void put(const std::string& text);
    void flush();
    void check();

    std::filesystem::path path_;
    std::filesystem::path tmp_;
    std::ofstream out_;
    std::string buffer_;  // text not yet written
    bool committed_ = false;
};

}  // namespace fiberdem::app
