#include "app/output/vtu_writer.hpp"

#include <vtkCallbackCommand.h>
#include <vtkCellArray.h>
#include <vtkCellData.h>
#include <vtkCellType.h>
#include <vtkCommand.h>
#include <vtkDataArray.h>
#include <vtkDoubleArray.h>
#include <vtkErrorCode.h>
#include <vtkExecutive.h>
#include <vtkIntArray.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkSmartPointer.h>
#include <vtkUnsignedCharArray.h>
#include <vtkUnstructuredGrid.h>
#include <vtkXMLUnstructuredGridWriter.h>
#include <vtkZLibDataCompressor.h>

#include <climits>
#include <cstddef>
#include <cstring>
#include <limits>
#include <span>
#include <stdexcept>
#include <string>
#include <system_error>
#include <type_traits>
#include <vector>

#include "app/output/atomic_file.hpp"
#include "app/output/vtu_stream.hpp"

namespace fiberdem::app {
namespace {

/// Throws unless an input array has one entry per item; the message names the file and array.
void check_length(const std::filesystem::path& path, const char* what, std::size_t size,
                  std::size_t expected, const char* per) {
    if (size != expected) {
        throw std::runtime_error(path.string() + ": " + what + " has " + std::to_string(size) +
                                 " entries, expected " + std::to_string(expected) + " (one per " +
                                 per + ")");
    }
}

/// Throws if a count does not fit the 32-bit int arrays and VTK ids written.
void check_fits_int(const std::filesystem::path& path, const char* what, std::size_t n) {
    if (n > static_cast<std::size_t>(INT_MAX)) {
        throw std::runtime_error(path.string() + ": too many " + what + " (" + std::to_string(n) +
                                 ") for 32-bit ids");
    }
}

/// A view of the engine's own array (a Vec3 is three packed doubles), not a copy: a series step
/// of 50,000 spheres then needs no second copy of positions, velocities, forces and torques.
/// The writer is done with it before the engine changes the values again.
vtkSmartPointer<vtkDoubleArray> vector_array(const char* name, std::span<const Vec3> values) {
    static_assert(sizeof(Vec3) == 3 * sizeof(double));
    auto a = vtkSmartPointer<vtkDoubleArray>::New();
    a->SetName(name);
    a->SetNumberOfComponents(3);
    if (values.empty()) return a;
    // save = 1: VTK never frees or writes the memory it is given here.
    a->SetArray(const_cast<double*>(values.front().data()),
                static_cast<vtkIdType>(3 * values.size()), 1);
    return a;
}

/// A view, as vector_array (int is 32 bits here: static_assert below).
vtkSmartPointer<vtkIntArray> int_array(const char* name, std::span<const int> values) {
    static_assert(sizeof(int) == sizeof(std::int32_t));
    auto a = vtkSmartPointer<vtkIntArray>::New();
    a->SetName(name);
    a->SetNumberOfComponents(1);
    if (!values.empty())
        a->SetArray(const_cast<int*>(values.data()), static_cast<vtkIdType>(values.size()), 1);
    return a;
}

vtkSmartPointer<vtkPoints> points_of(std::span<const Vec3> x) {
    auto points = vtkSmartPointer<vtkPoints>::New();
    points->SetDataTypeToDouble();  // Float64, so positions round-trip exactly
    if (!x.empty()) points->SetData(vector_array("Points", x));
    return points;
}

/// The meaning of a writer's error code: below vtkErrorCode::FirstVTKErrorCode it is the
/// system's errno. (vtkErrorCode::GetStringFromErrorCode would need VTK::CommonMisc, which
/// fiberdem_app does not link.)
std::string error_code_name(unsigned long code) {
    if (code > 0 && code < vtkErrorCode::FirstVTKErrorCode) {
        return std::generic_category().message(static_cast<int>(code));
    }
    switch (code) {
        case vtkErrorCode::NoError:
            return "no error code";
        case vtkErrorCode::FileNotFoundError:
            return "file not found";
        case vtkErrorCode::CannotOpenFileError:
            return "cannot open file";
        case vtkErrorCode::NoFileNameError:
            return "no file name";
        case vtkErrorCode::OutOfDiskSpaceError:
            return "out of disk space";
        default:
            return "VTK error code " + std::to_string(code);
    }
}

/// Collects the errors VTK reports on the object it observes, each reduced to its last line
/// without the "ClassName (0x...): " prefix (VTK's first line is its own source file and line).
void append_vtk_error(vtkObject*, unsigned long, void* client_data, void* call_data) {
    auto* errors = static_cast<std::string*>(client_data);
    if (call_data == nullptr) return;
    std::string message = static_cast<const char*>(call_data);
    while (!message.empty() && (message.back() == '\n' || message.back() == ' ')) {
        message.pop_back();
    }
    if (const std::size_t eol = message.rfind('\n'); eol != std::string::npos) {
        message.erase(0, eol + 1);
    }
    if (const std::size_t colon = message.find("): "); colon != std::string::npos) {
        message.erase(0, colon + 3);
    }
    if (!errors->empty()) *errors += "; ";
    *errors += message;
}

/// A grid without cells gets one polygon of no points, with -1 in each integer cell array and
/// NaN in each real one: meshio 5.0 reads no file with NumberOfCells="0" (its VTU reader indexes
/// the first cell type) nor a VTK_EMPTY_CELL (it has no node count for "empty"), and reads a
/// polygon of any size. VTK and ParaView draw nothing for it and skip NaN in ranges. Returns
/// whether the grid holds an empty array (the connectivity, or a set of no points), which is
/// then written uncompressed: meshio 5.0 cannot read a compressed array of no blocks either.
bool add_placeholder_cell(vtkUnstructuredGrid* grid) {
    if (grid->GetNumberOfCells() > 0) return grid->GetNumberOfPoints() == 0;
    vtkNew<vtkCellArray> cells;
    cells->InsertNextCell(0, static_cast<const vtkIdType*>(nullptr));
    grid->SetCells(VTK_POLYGON, cells);
    vtkCellData* data = grid->GetCellData();
    for (int k = 0; k < data->GetNumberOfArrays(); ++k) {
        vtkDataArray* a = data->GetArray(k);
        if (a == nullptr) continue;
        const bool real = a->GetDataType() == VTK_DOUBLE || a->GetDataType() == VTK_FLOAT;
        a->SetNumberOfTuples(1);
        for (int c = 0; c < a->GetNumberOfComponents(); ++c) {
            a->SetComponent(0, c, real ? std::numeric_limits<double>::quiet_NaN() : -1.0);
        }
    }
    return true;
}

/// Writes `grid` to `path` as inline binary, zlib-compressed VTK XML, through "<path>.tmp" and a
/// rename. Throws std::runtime_error naming `path`, with VTK's own messages or the system's.
void write_grid(const std::filesystem::path& path, vtkUnstructuredGrid* grid) {
    // VTK's errors go to an observer rather than the console, so they reach the exception.
    std::string vtk_errors;
    vtkNew<vtkCallbackCommand> on_error;
    on_error->SetCallback(append_vtk_error);
    on_error->SetClientData(&vtk_errors);

    vtkNew<vtkXMLUnstructuredGridWriter> writer;
    writer->AddObserver(vtkCommand::ErrorEvent, on_error);
    // VTK writes into memory and fiberdem writes the file with checked calls: VTK 9.2's own file
    // path aborts the process when the disk fills (a double free in DeletePositionArrays).
    writer->WriteToOutputStringOn();
    writer->SetInputData(grid);
    // The pipeline's own report of the failure ("returned failure for request" and a dump of
    // the request) repeats the writer's error; it is dropped rather than printed.
    vtkNew<vtkCallbackCommand> ignore_error;
    writer->GetExecutive()->AddObserver(vtkCommand::ErrorEvent, ignore_error);
    // Inline binary (base64, compressed), not appended: VTK 9.2's XML reader (ParaView 5.11 on
    // Debian 12) cannot read appended data with the expat of current Debian 12 point releases
    // (2.5.0-1+deb12u2 and later, which parse ahead of the appended section), and meshio 5.0
    // misreads raw appended files. Inline binary reads everywhere.
    writer->SetDataModeToBinary();
    if (add_placeholder_cell(grid))
        writer->SetCompressorTypeToNone();
    else
        writer->SetCompressorTypeToZLib();
    // Level 1: most of the size gain of zlib (doubles compress little) at a fraction of level 5's
    // time.
    if (auto* zlib = vtkZLibDataCompressor::SafeDownCast(writer->GetCompressor()))
        zlib->SetCompressionLevel(1);
    writer->SetHeaderTypeToUInt64();
    const int ok = writer->Write();
    if (ok != 1 || writer->GetErrorCode() != vtkErrorCode::NoError) {
        std::string reason = error_code_name(writer->GetErrorCode());
        if (!vtk_errors.empty()) reason += ": " + vtk_errors;
        throw std::runtime_error(path.string() + ": cannot write VTU file (" + reason + ")");
    }
    write_text_file_atomically(path, writer->GetOutputString());
}

}  // namespace

SphereArrays sphere_arrays(const Particles& particles, const ForceTorque& ft) {
    return {particles.position, particles.velocity,    particles.angular_velocity, ft.force,
            ft.torque,          particles.orientation, particles.radius,           particles.mass,
            particles.fiber_id, particles.fixed};
}

void write_particles_vtu(const std::filesystem::path& path, const Particles& particles,
                         const ForceTorque& ft) {
    write_particles_vtu(path, sphere_arrays(particles, ft));
}

void write_particles_vtu(const std::filesystem::path& path, const SphereArrays& s) {
    // Every array must have one entry per sphere.
    const std::size_t n = s.position.size();
    check_fits_int(path, "spheres", n);
    check_length(path, "particles.velocity", s.velocity.size(), n, "sphere");
    check_length(path, "particles.angular_velocity", s.angular_velocity.size(), n, "sphere");
    check_length(path, "particles.orientation", s.orientation.size(), n, "sphere");
    check_length(path, "particles.radius", s.radius.size(), n, "sphere");
    check_length(path, "particles.mass", s.mass.size(), n, "sphere");
    check_length(path, "particles.fiber_id", s.fiber_id.size(), n, "sphere");
    check_length(path, "particles.fixed", s.fixed.size(), n, "sphere");
    check_length(path, "force", s.force.size(), n, "sphere");
    check_length(path, "torque", s.torque.size(), n, "sphere");

    // Written as a stream from the arrays themselves (app/output/vtu_stream.hpp): no copy.
    static_assert(sizeof(Vec3) == 3 * sizeof(double));
    const auto doubles = [](std::span<const Vec3> v) {
        return std::span<const double>(v.empty() ? nullptr : v.front().data(), 3 * v.size());
    };
    const auto iota = [](std::int32_t start) {
        return [start](std::size_t first, std::size_t count, void* out) {
            auto* o = static_cast<std::int32_t*>(out);
            for (std::size_t k = 0; k < count; ++k)
                o[k] = start + static_cast<std::int32_t>(first + k);
        };
    };
    VtuStream file(path, n, n);
    file.begin("PointData");
    file.array("id", VtuStream::Type::int32, 1, n, iota(0));
    file.array("fiber_id", s.fiber_id);
    file.array("radius", 1, s.radius);
    file.array("mass", 1, s.mass);
    file.array("fixed", s.fixed);
    file.array("velocity", 3, doubles(s.velocity));
    file.array("angular_velocity", 3, doubles(s.angular_velocity));
    file.array("force", 3, doubles(s.force));
    file.array("torque", 3, doubles(s.torque));
    // w, x, y, z (Eigen stores x, y, z, w).
    file.array("orientation", VtuStream::Type::float64, 4, 4 * n,
               [&](std::size_t first, std::size_t count, void* out) {
                   auto* o = static_cast<double*>(out);
                   for (std::size_t k = first; k < first + count; ++k) {
                       const Quat& q = s.orientation[k / 4];
                       const std::size_t c = k % 4;
                       *o++ = c == 0 ? q.w() : c == 1 ? q.x() : c == 2 ? q.y() : q.z();
                   }
               });
    file.end("PointData");
    file.begin("CellData");
    file.end("CellData");
    file.begin("Points");
    file.array("Points", 3, doubles(s.position));  // Float64: positions round-trip exactly
    file.end("Points");
    // One vertex cell per sphere, on its own point.
    file.begin("Cells");
    file.array("connectivity", VtuStream::Type::int32, 1, n, iota(0));
    file.array("offsets", VtuStream::Type::int32, 1, n, iota(1));
    file.array(
        "types", VtuStream::Type::uint8, 1, n,
        [](std::size_t, std::size_t count, void* out) { std::memset(out, VTK_VERTEX, count); });
    file.end("Cells");
    file.commit();
}

void write_bonds_vtu(const std::filesystem::path& path, const Particles& particles,
                     const Bonds& bonds, const BondObservables& observables) {
    write_bonds_vtu(path, std::span<const Vec3>(particles.position), bonds, observables);
}

void write_bonds_vtu(const std::filesystem::path& path, std::span<const Vec3> position,
                     const Bonds& bonds, const BondObservables& observables) {
    // The bond arrays agree with each other, the observables with their list of bonds.
    const std::size_t n = position.size();
    const std::size_t n_bonds = bonds.size();
    const std::size_t n_listed = observables.bond.size();
    check_fits_int(path, "spheres", n);
    check_length(path, "bonds.j", bonds.j.size(), n_bonds, "bond");
    check_length(path, "bonds.intact", bonds.intact.size(), n_bonds, "bond");
    check_length(path, "observables.normal_force", observables.normal_force.size(), n_listed,
                 "listed bond");
    check_length(path, "observables.shear_force", observables.shear_force.size(), n_listed,
                 "listed bond");
    check_length(path, "observables.bending_moment", observables.bending_moment.size(), n_listed,
                 "listed bond");
    check_length(path, "observables.twist_moment", observables.twist_moment.size(), n_listed,
                 "listed bond");
    check_length(path, "observables.strain", observables.strain.size(), n_listed, "listed bond");
    check_length(path, "observables.energy", observables.energy.size(), n_listed, "listed bond");

    // One line per listed bond, between the two sphere centres (point id = sphere id).
    for (std::size_t k = 0; k < n_listed; ++k) {
        const std::int32_t b = observables.bond[k];
        // The message only when it is needed: a string per bond would cost more than the rest.
        const auto which = [&] {
            return "observables.bond[" + std::to_string(k) + "] = " + std::to_string(b);
        };
        if (b < 0 || static_cast<std::size_t>(b) >= n_bonds) {
            throw std::runtime_error(path.string() + ": " + which() + " is not a bond index (" +
                                     std::to_string(n_bonds) + " bonds)");
        }
        if (!bonds.intact[b]) {
            throw std::runtime_error(path.string() + ": " + which() + " is a broken bond");
        }
        const std::int32_t i = bonds.i[b];
        const std::int32_t j = bonds.j[b];
        if (i < 0 || j < 0 || static_cast<std::size_t>(i) >= n ||
            static_cast<std::size_t>(j) >= n) {
            throw std::runtime_error(path.string() + ": " + which() + " joins spheres " +
                                     std::to_string(i) + " and " + std::to_string(j) + " of " +
                                     std::to_string(n));
        }
    }

    if (n_listed == 0) {
        // No intact bond: VTK's writer with its placeholder cell (add_placeholder_cell), which
        // meshio 5.0 reads; the stream writes files with cells only.
        vtkNew<vtkUnstructuredGrid> grid;
        grid->SetPoints(points_of(position));
        grid->GetCellData()->AddArray(int_array("bond_id", std::span<const int>()));
        for (const char* name : {"normal_force", "shear_force", "bending_moment", "twist_moment",
                                 "strain", "energy"}) {
            vtkNew<vtkDoubleArray> a;
            a->SetName(name);
            grid->GetCellData()->AddArray(a);
        }
        write_grid(path, grid);
        return;
    }

    VtuStream file(path, n, n_listed);
    file.begin("PointData");
    file.end("PointData");
    file.begin("CellData");
    file.array("bond_id", observables.bond);
    file.array("normal_force", 1, observables.normal_force);
    file.array("shear_force", 1, observables.shear_force);
    file.array("bending_moment", 1, observables.bending_moment);
    file.array("twist_moment", 1, observables.twist_moment);
    file.array("strain", 1, observables.strain);
    file.array("energy", 1, observables.energy);
    file.end("CellData");
    file.begin("Points");
    file.array("Points", 3,
               std::span<const double>(position.empty() ? nullptr : position.front().data(),
                                       3 * position.size()));
    file.end("Points");
    file.begin("Cells");
    file.array("connectivity", VtuStream::Type::int32, 1, 2 * n_listed,
               [&](std::size_t first, std::size_t count, void* out) {
                   auto* o = static_cast<std::int32_t*>(out);
                   for (std::size_t k = first; k < first + count; ++k) {
                       const std::int32_t b = observables.bond[k / 2];
                       *o++ = k % 2 == 0 ? bonds.i[b] : bonds.j[b];
                   }
               });
    file.array("offsets", VtuStream::Type::int32, 1, n_listed,
               [](std::size_t first, std::size_t count, void* out) {
                   auto* o = static_cast<std::int32_t*>(out);
                   for (std::size_t k = 0; k < count; ++k)
                       o[k] = static_cast<std::int32_t>(2 * (first + k + 1));
               });
    file.array(
        "types", VtuStream::Type::uint8, 1, n_listed,
        [](std::size_t, std::size_t count, void* out) { std::memset(out, VTK_LINE, count); });
    file.end("Cells");
    file.commit();
}

void write_walls_vtu(const std::filesystem::path& path, const WallMesh& walls) {
    const std::size_t n_vertices = walls.vertices.size();
    const std::size_t n_triangles = walls.triangles.size();
    check_fits_int(path, "wall vertices", n_vertices);
    check_length(path, "walls.wall_id", walls.wall_id.size(), n_triangles, "triangle");

    vtkNew<vtkUnstructuredGrid> grid;
    grid->SetPoints(points_of(walls.vertices));

    vtkNew<vtkCellArray> cells;
    cells->AllocateExact(static_cast<vtkIdType>(n_triangles),
                         static_cast<vtkIdType>(3 * n_triangles));
    for (std::size_t k = 0; k < n_triangles; ++k) {
        const std::array<int, 3>& t = walls.triangles[k];
        vtkIdType corners[3];
        for (int c = 0; c < 3; ++c) {
            if (t[c] < 0 || static_cast<std::size_t>(t[c]) >= n_vertices) {
                throw std::runtime_error(path.string() + ": walls.triangles[" + std::to_string(k) +
                                         "] has vertex " + std::to_string(t[c]) +
                                         ", valid is [0, " + std::to_string(n_vertices) + ")");
            }
            corners[c] = t[c];
        }
        cells->InsertNextCell(3, corners);
    }
    grid->SetCells(VTK_TRIANGLE, cells);
    grid->GetCellData()->AddArray(int_array("wall_id", walls.wall_id));

    write_grid(path, grid);
}

}  // namespace fiberdem::app
