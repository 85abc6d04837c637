#include "geometry/gmsh_session.hpp"

#include <gmsh.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <system_error>

#include "geometry/centreline.hpp"

namespace fiberdem::geometry {

void check_readable(const std::filesystem::path& file) {
    const std::string name = file.string();
    std::error_code ec;
    const auto status = std::filesystem::status(file, ec);
    if (!std::filesystem::exists(status)) throw GeometryError(name + ": file not found");
    if (!std::filesystem::is_regular_file(status)) {
        throw GeometryError(name + ": not a regular file");
    }
    std::ifstream in(file, std::ios::binary);
    if (!in) throw GeometryError(name + ": cannot open the file: " + std::strerror(errno));
    if (in.peek() == std::ifstream::traits_type::eof()) {
        throw GeometryError(name + ": the file is empty");
    }
}

GmshSession::GmshSession() {
    gmsh::initialize(0, nullptr, false);
    gmsh::option::setNumber("General.Terminal", 0);
    gmsh::option::setNumber("General.AbortOnError", 2);
}

GmshSession::~GmshSession() {
    try {
        gmsh::finalize();
    } catch (...) {  // a destructor must not throw; gmsh reports nothing useful here
    }
}

void GmshSession::open(const std::filesystem::path& file) {
    check_readable(file);
    // An error thrown from inside gmsh's .geo parser skips its clean-up and leaves the parser
    // broken for every later file of the process ("line 0: syntax error"), so errors are not
    // thrown while parsing: they are logged and read back here.
    std::string error;
    gmsh::option::setNumber("General.AbortOnError", 0);
    try {
        gmsh::open(file.string());
        gmsh::logger::getLastError(error);
    } catch (const std::string& message) {
        error = message;
    } catch (const std::exception& e) {
        error = e.what();
    }
    gmsh::option::setNumber("General.AbortOnError", 2);
    if (!error.empty()) {
        throw GeometryError(file.string() + ": gmsh cannot read the file: " + error);
    }
}

}  // namespace fiberdem::geometry
