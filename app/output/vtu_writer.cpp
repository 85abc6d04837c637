#include "app/output/vtu_writer.hpp"

#include <vtkCallbackCommand.h>
#include <vtkCellArray.h>
#include <vtkCellData.h>
#include <vtkCellType.h>
#include <vtkCommand.h>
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
#include <stdexcept>
#include <string>
#include <system_error>
#include <type_traits>
#include <vector>

#include "app/output/atomic_file.hpp"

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

/// A view of `values`, not a copy (see vector_array).
vtkSmartPointer<vtkDoubleArray> scalar_array(const char* name, const std::vector<double>& values) {
    auto a = vtkSmartPointer<vtkDoubleArray>::New();
    a->SetName(name);
    a->SetNumberOfComponents(1);
    if (!values.empty())
        a->SetArray(const_cast<double*>(values.data()), static_cast<vtkIdType>(values.size()), 1);
    return a;
}

/// A view of the engine's own array (a Vec3 is three packed doubles), not a copy: a series step
/// of 50,000 spheres then needs no second copy of positions, velocities, forces and torques.
/// The writer is done with it before the engine changes the values again.
vtkSmartPointer<vtkDoubleArray> vector_array(const char* name, const std::vector<Vec3>& values) {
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

/// Quaternions as 4 components in the order w, x, y, z (Eigen stores x, y, z, w).
vtkSmartPointer<vtkDoubleArray> quaternion_array(const char* name,
                                                 const std::vector<Quat>& values) {
    auto a = vtkSmartPointer<vtkDoubleArray>::New();
    a->SetName(name);
    a->SetNumberOfComponents(4);
    a->SetNumberOfTuples(static_cast<vtkIdType>(values.size()));
    for (std::size_t k = 0; k < values.size(); ++k) {
        const Quat& q = values[k];
        const double wxyz[4] = {q.w(), q.x(), q.y(), q.z()};
        a->SetTypedTuple(static_cast<vtkIdType>(k), wxyz);
    }
    return a;
}

template <class T>
vtkSmartPointer<vtkIntArray> int_array(const char* name, const std::vector<T>& values) {
    auto a = vtkSmartPointer<vtkIntArray>::New();
    a->SetName(name);
    a->SetNumberOfComponents(1);
    if constexpr (std::is_same_v<T, int>) {
        if (!values.empty())  // a view, as scalar_array
            a->SetArray(const_cast<int*>(values.data()), static_cast<vtkIdType>(values.size()), 1);
        return a;
    }
    a->SetNumberOfTuples(static_cast<vtkIdType>(values.size()));
    for (std::size_t k = 0; k < values.size(); ++k) {
        a->SetValue(static_cast<vtkIdType>(k), static_cast<int>(values[k]));
    }
    return a;
}

/// 0, 1, ..., n-1 as an int array.
vtkSmartPointer<vtkIntArray> index_array(const char* name, std::size_t n) {
    auto a = vtkSmartPointer<vtkIntArray>::New();
    a->SetName(name);
    a->SetNumberOfComponents(1);
    a->SetNumberOfTuples(static_cast<vtkIdType>(n));
    for (std::size_t k = 0; k < n; ++k) a->SetValue(static_cast<vtkIdType>(k), static_cast<int>(k));
    return a;
}

vtkSmartPointer<vtkPoints> points_of(const std::vector<Vec3>& x) {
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
    writer->SetCompressorTypeToZLib();
    // Level 1: most of the size gain of zlib (doubles compress little) at a fraction of level 5's
    // time, which at one output per few steps is a visible share of a run.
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

void write_particles_vtu(const std::filesystem::path& path, const Particles& particles,
                         const ForceTorque& ft) {
    // Every array must have one entry per sphere.
    const std::size_t n = particles.size();
    check_fits_int(path, "spheres", n);
    check_length(path, "particles.velocity", particles.velocity.size(), n, "sphere");
    check_length(path, "particles.angular_velocity", particles.angular_velocity.size(), n,
                 "sphere");
    check_length(path, "particles.orientation", particles.orientation.size(), n, "sphere");
    check_length(path, "particles.radius", particles.radius.size(), n, "sphere");
    check_length(path, "particles.mass", particles.mass.size(), n, "sphere");
    check_length(path, "particles.fiber_id", particles.fiber_id.size(), n, "sphere");
    check_length(path, "particles.fixed", particles.fixed.size(), n, "sphere");
    check_length(path, "force", ft.force.size(), n, "sphere");
    check_length(path, "torque", ft.torque.size(), n, "sphere");

    vtkNew<vtkUnstructuredGrid> grid;
    grid->SetPoints(points_of(particles.position));

    // One vertex cell per sphere, on its own point.
    vtkNew<vtkCellArray> cells;
    cells->Use32BitStorage();  // ids fit (check_fits_int): half the memory of 64-bit cells
    cells->AllocateExact(static_cast<vtkIdType>(n), static_cast<vtkIdType>(n));
    for (std::size_t k = 0; k < n; ++k) {
        const vtkIdType id = static_cast<vtkIdType>(k);
        cells->InsertNextCell(1, &id);
    }
    grid->SetCells(VTK_VERTEX, cells);

    vtkPointData* data = grid->GetPointData();
    data->AddArray(index_array("id", n));
    data->AddArray(int_array("fiber_id", particles.fiber_id));
    data->AddArray(scalar_array("radius", particles.radius));
    data->AddArray(scalar_array("mass", particles.mass));
    vtkNew<vtkUnsignedCharArray> fixed;
    fixed->SetName("fixed");
    fixed->SetNumberOfComponents(1);
    fixed->SetNumberOfTuples(static_cast<vtkIdType>(n));
    for (std::size_t k = 0; k < n; ++k) {
        fixed->SetValue(static_cast<vtkIdType>(k), particles.fixed[k]);
    }
    data->AddArray(fixed);
    data->AddArray(vector_array("velocity", particles.velocity));
    data->AddArray(vector_array("angular_velocity", particles.angular_velocity));
    data->AddArray(vector_array("force", ft.force));
    data->AddArray(vector_array("torque", ft.torque));
    data->AddArray(quaternion_array("orientation", particles.orientation));

    write_grid(path, grid);
}

void write_bonds_vtu(const std::filesystem::path& path, const Particles& particles,
                     const Bonds& bonds, const BondObservables& observables) {
    // The bond arrays agree with each other, the observables with their list of bonds.
    const std::size_t n = particles.size();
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

    vtkNew<vtkUnstructuredGrid> grid;
    grid->SetPoints(points_of(particles.position));

    // One line per listed bond, between the two sphere centres (point id = sphere id).
    vtkNew<vtkCellArray> cells;
    cells->Use32BitStorage();
    cells->AllocateExact(static_cast<vtkIdType>(n_listed), static_cast<vtkIdType>(2 * n_listed));
    for (std::size_t k = 0; k < n_listed; ++k) {
        const std::int32_t b = observables.bond[k];
        const std::string which =
            "observables.bond[" + std::to_string(k) + "] = " + std::to_string(b);
        if (b < 0 || static_cast<std::size_t>(b) >= n_bonds) {
            throw std::runtime_error(path.string() + ": " + which + " is not a bond index (" +
                                     std::to_string(n_bonds) + " bonds)");
        }
        if (!bonds.intact[b]) {
            throw std::runtime_error(path.string() + ": " + which + " is a broken bond");
        }
        const std::int32_t i = bonds.i[b];
        const std::int32_t j = bonds.j[b];
        if (i < 0 || j < 0 || static_cast<std::size_t>(i) >= n ||
            static_cast<std::size_t>(j) >= n) {
            throw std::runtime_error(path.string() + ": " + which + " joins spheres " +
                                     std::to_string(i) + " and " + std::to_string(j) + " of " +
                                     std::to_string(n));
        }
        const vtkIdType ends[2] = {i, j};
        cells->InsertNextCell(2, ends);
    }
    grid->SetCells(VTK_LINE, cells);

    vtkCellData* data = grid->GetCellData();
    data->AddArray(int_array("bond_id", observables.bond));
    data->AddArray(scalar_array("normal_force", observables.normal_force));
    data->AddArray(scalar_array("shear_force", observables.shear_force));
    data->AddArray(scalar_array("bending_moment", observables.bending_moment));
    data->AddArray(scalar_array("twist_moment", observables.twist_moment));
    data->AddArray(scalar_array("strain", observables.strain));
    data->AddArray(scalar_array("energy", observables.energy));

    write_grid(path, grid);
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
