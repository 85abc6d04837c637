#pragma once
// What the output writers' tests share (vtu_writer_test.cpp, series_writer_test.cpp): scenes with
// values that have no short decimal form, and readers that check every number of a written file
// against them (VTK's XML reader; plain text for .pvd and .csv).

#include <vtkCell.h>
#include <vtkCellArray.h>
#include <vtkCellData.h>
#include <vtkCellType.h>
#include <vtkDataArray.h>
#include <vtkDoubleArray.h>
#include <vtkErrorCode.h>
#include <vtkIdList.h>
#include <vtkIntArray.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkSmartPointer.h>
#include <vtkUnsignedCharArray.h>
#include <vtkUnstructuredGrid.h>
#include <vtkXMLUnstructuredGridReader.h>

#include <array>
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "app/output/energy_csv.hpp"
#include "app/output/pvd_collection.hpp"
#include "app/output/series_writer.hpp"
#include "app/output/vtu_writer.hpp"
#include "app/output/wall_mesh.hpp"

namespace fiberdem::test {

namespace fs = std::filesystem;

/// A fresh, empty directory for one test case, under the build tree so it can be inspected
/// (tests/python/check_vtu_series.py runs on the "series" one).
inline fs::path fresh_dir(const std::string& name) {
#ifdef FIBERDEM_APP_OUTPUT_TEST_DIR
    const fs::path root = FIBERDEM_APP_OUTPUT_TEST_DIR;
#else
    const fs::path root = fs::temp_directory_path() / "fiberdem_app_output_test_files";
#endif
    const fs::path dir = root / name;
    fs::remove_all(dir);
    fs::create_directories(dir);
    return dir;
}

inline std::string read_text(const fs::path& path) {
    std::ifstream in(path, std::ios::binary);
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
}

/// No "*.tmp" file is left in `dir`: every file was renamed into place.
inline bool no_tmp_files(const fs::path& dir) {
    for (const auto& entry : fs::directory_iterator(dir)) {
        if (entry.path().extension() == ".tmp") return false;
    }
    return true;
}

/// Five spheres on two fibers plus a lone one, with distinct values in every field, chosen so
/// that none has a short decimal form (1/3, pi, 1e-300, ...), which makes a lossy write visible.
struct FiveSpheres {
    Particles particles;
    ForceTorque ft;

    FiveSpheres() {
        const std::array<std::int32_t, 5> fiber = {0, 0, 0, 1, 2};
        const std::array<std::uint8_t, 5> fixed = {1, 0, 0, 0, 1};
        for (int k = 0; k < 5; ++k) {
            const double t = static_cast<double>(k);
            const std::size_t i = particles.add(Vec3(1.0 / 3.0 + 0.1 * t, -0.2 * t, pi * 1e-3 * t),
                                                1e-4 * (1.0 + 0.1 * t), 2500.0 + t, fiber[k], k);
            particles.velocity[i] = Vec3(t + 0.5, -1.0 / (t + 1.0), 1e-300 * (t + 1.0));
            particles.angular_velocity[i] = Vec3(std::sqrt(2.0) * t, -7.0 / 3.0, 1e10 + t);
            particles.orientation[i] =
                Quat(Eigen::AngleAxisd(0.3 * t + 0.1, Vec3(1.0, t, 2.0).normalized()));
            particles.fixed[i] = fixed[k];
        }
        ft.reset(particles.size());
        for (std::size_t i = 0; i < particles.size(); ++i) {
            const double t = static_cast<double>(i);
            ft.force[i] = Vec3(-1e-6 * (t + 1.0) / 3.0, 0.7 * t, -9.81 * particles.mass[i]);
            ft.torque[i] = Vec3(1e-12 / (t + 7.0), -t, std::exp(t));
        }
    }
};

/// Four bonds, the second broken; the observables list the three intact ones out of order.
struct FourBonds {
    Bonds bonds;
    BondObservables observables;

    FourBonds() {
        bonds.i = {0, 1, 3, 2};
        bonds.j = {1, 2, 4, 3};
        bonds.intact = {1, 0, 1, 1};
        bonds.shape_of.assign(4, 0);
        bonds.s_0.assign(4, 1e-3);
        bonds.shapes.resize(1);
        bonds.kind.assign(4, 0);
        bonds.kinds.resize(1);
        observables.bond = {3, 0, 2};
        for (int k = 0; k < 3; ++k) {
            const double t = static_cast<double>(k);
            observables.normal_force.push_back(-1.0 / 3.0 + t);
            observables.shear_force.push_back(1e-9 * (t + pi));
            observables.bending_moment.push_back(1e-13 / (t + 3.0));
            observables.twist_moment.push_back(-2e-14 * (t + std::sqrt(5.0)));
            observables.strain.push_back(-1e-7 * (t + 1.0) / 7.0);
            observables.energy.push_back(1e-20 * std::exp(t));
        }
    }
};

inline app::WallMesh two_walls() {
    app::WallMesh walls;
    walls.vertices = {Vec3(-1.0 / 3.0, 0.0, 0.0), Vec3(1.0, 0.0, 0.1), Vec3(0.0, pi, 0.0),
                      Vec3(1e-3, 2e-3, -1.0 / 7.0)};
    walls.triangles = {{0, 1, 2}, {1, 3, 2}};
    walls.wall_id = {0, 5};
    return walls;
}

inline vtkSmartPointer<vtkUnstructuredGrid> read_vtu(const fs::path& path) {
    vtkNew<vtkXMLUnstructuredGridReader> reader;
    reader->SetFileName(path.string().c_str());
    reader->Update();
    REQUIRE(reader->GetErrorCode() == vtkErrorCode::NoError);
    vtkSmartPointer<vtkUnstructuredGrid> grid = reader->GetOutput();
    REQUIRE(grid != nullptr);
    return grid;
}

/// Points are Float64 and equal to `x`.
inline void check_points(vtkUnstructuredGrid* grid, const std::vector<Vec3>& x) {
    REQUIRE(grid->GetNumberOfPoints() == static_cast<vtkIdType>(x.size()));
    REQUIRE(grid->GetPoints()->GetDataType() == VTK_DOUBLE);
    for (std::size_t k = 0; k < x.size(); ++k) {
        double p[3];
        grid->GetPoint(static_cast<vtkIdType>(k), p);
        CHECK(p[0] == x[k].x());
        CHECK(p[1] == x[k].y());
        CHECK(p[2] == x[k].z());
    }
}

/// `array` exists, has VTK type `type`, `n` tuples of `components`, and value(k, c) everywhere.
inline void check_array(vtkDataArray* array, const char* name, int type, vtkIdType n,
                        int components, const std::function<double(std::size_t, int)>& value) {
    INFO("array " << name);
    REQUIRE(array != nullptr);
    CHECK(array->GetDataType() == type);
    REQUIRE(array->GetNumberOfComponents() == components);
    REQUIRE(array->GetNumberOfTuples() == n);
    for (vtkIdType k = 0; k < n; ++k) {
        for (int c = 0; c < components; ++c) {
            INFO("tuple " << k << ", component " << c);
            CHECK(array->GetComponent(k, c) == value(static_cast<std::size_t>(k), c));
        }
    }
}

inline std::function<double(std::size_t, int)> of(const std::vector<double>& v) {
    return [&v](std::size_t k, int) { return v[k]; };
}
inline std::function<double(std::size_t, int)> of(const std::vector<Vec3>& v) {
    return [&v](std::size_t k, int c) { return v[k][c]; };
}

/// The particles file holds the spheres and every point array exactly.
inline void check_particles_file(const fs::path& path, const Particles& p, const ForceTorque& ft) {
    INFO(path.string());
    const auto grid = read_vtu(path);
    const vtkIdType n = static_cast<vtkIdType>(p.size());
    check_points(grid, p.position);
    REQUIRE(grid->GetNumberOfCells() == n);
    for (vtkIdType c = 0; c < n; ++c) {
        CHECK(grid->GetCellType(c) == VTK_VERTEX);
        vtkNew<vtkIdList> ids;
        grid->GetCellPoints(c, ids);
        REQUIRE(ids->GetNumberOfIds() == 1);
        CHECK(ids->GetId(0) == c);
    }
    vtkPointData* d = grid->GetPointData();
    CHECK(d->GetNumberOfArrays() == 10);
    check_array(d->GetArray("id"), "id", VTK_INT, n, 1,
                [](std::size_t k, int) { return static_cast<double>(k); });
    check_array(d->GetArray("fiber_id"), "fiber_id", VTK_INT, n, 1,
                [&](std::size_t k, int) { return p.fiber_id[k]; });
    check_array(d->GetArray("radius"), "radius", VTK_DOUBLE, n, 1, of(p.radius));
    check_array(d->GetArray("mass"), "mass", VTK_DOUBLE, n, 1, of(p.mass));
    check_array(d->GetArray("fixed"), "fixed", VTK_UNSIGNED_CHAR, n, 1,
                [&](std::size_t k, int) { return p.fixed[k]; });
    check_array(d->GetArray("velocity"), "velocity", VTK_DOUBLE, n, 3, of(p.velocity));
    check_array(d->GetArray("angular_velocity"), "angular_velocity", VTK_DOUBLE, n, 3,
                of(p.angular_velocity));
    check_array(d->GetArray("force"), "force", VTK_DOUBLE, n, 3, of(ft.force));
    check_array(d->GetArray("torque"), "torque", VTK_DOUBLE, n, 3, of(ft.torque));
    check_array(d->GetArray("orientation"), "orientation", VTK_DOUBLE, n, 4,
                [&](std::size_t k, int c) {
                    const Quat& q = p.orientation[k];
                    const double wxyz[4] = {q.w(), q.x(), q.y(), q.z()};
                    return wxyz[c];
                });
}

/// A file without cells holds one polygon of no points, -1 in the integer cell arrays and NaN in
/// the real ones, uncompressed: so meshio 5.0 reads it (docs/output.md).
inline void check_no_bonds_file(const fs::path& path, vtkUnstructuredGrid* grid) {
    REQUIRE(grid->GetNumberOfCells() == 1);
    CHECK(grid->GetCellType(0) == VTK_POLYGON);
    CHECK(grid->GetCell(0)->GetNumberOfPoints() == 0);
    vtkCellData* d = grid->GetCellData();
    CHECK(d->GetNumberOfArrays() == 7);
    for (int k = 0; k < d->GetNumberOfArrays(); ++k) {
        vtkDataArray* a = d->GetArray(k);
        INFO(a->GetName());
        REQUIRE(a->GetNumberOfTuples() == 1);
        if (std::string(a->GetName()) == "bond_id") {
            CHECK(a->GetDataType() == VTK_INT);
            CHECK(a->GetComponent(0, 0) == -1.0);
        } else {
            CHECK(a->GetDataType() == VTK_DOUBLE);
            CHECK(std::isnan(a->GetComponent(0, 0)));
        }
    }
    CHECK(read_text(path).find("compressor=") == std::string::npos);
}

/// The bonds file has all sphere centres as points and one line per listed bond, in order.
inline void check_bonds_file(const fs::path& path, const Particles& p, const Bonds& b,
                             const BondObservables& o) {
    INFO(path.string());
    const auto grid = read_vtu(path);
    const vtkIdType n = static_cast<vtkIdType>(o.bond.size());
    check_points(grid, p.position);
    if (n == 0) {
        check_no_bonds_file(path, grid);
        return;
    }
    REQUIRE(grid->GetNumberOfCells() == n);
    for (vtkIdType c = 0; c < n; ++c) {
        CHECK(grid->GetCellType(c) == VTK_LINE);
        vtkNew<vtkIdList> ids;
        grid->GetCellPoints(c, ids);
        REQUIRE(ids->GetNumberOfIds() == 2);
        CHECK(ids->GetId(0) == b.i[o.bond[c]]);
        CHECK(ids->GetId(1) == b.j[o.bond[c]]);
    }
    vtkCellData* d = grid->GetCellData();
    CHECK(d->GetNumberOfArrays() == 7);
    check_array(d->GetArray("bond_id"), "bond_id", VTK_INT, n, 1,
                [&](std::size_t k, int) { return o.bond[k]; });
    check_array(d->GetArray("normal_force"), "normal_force", VTK_DOUBLE, n, 1, of(o.normal_force));
    check_array(d->GetArray("shear_force"), "shear_force", VTK_DOUBLE, n, 1, of(o.shear_force));
    check_array(d->GetArray("bending_moment"), "bending_moment", VTK_DOUBLE, n, 1,
                of(o.bending_moment));
    check_array(d->GetArray("twist_moment"), "twist_moment", VTK_DOUBLE, n, 1, of(o.twist_moment));
    check_array(d->GetArray("strain"), "strain", VTK_DOUBLE, n, 1, of(o.strain));
    check_array(d->GetArray("energy"), "energy", VTK_DOUBLE, n, 1, of(o.energy));
}

/// The value of attribute `name` in the XML element text `element` (no escapes expected).
inline std::string attribute(const std::string& element, const std::string& name) {
    const std::string key = " " + name + "=\"";
    const std::size_t start = element.find(key);
    REQUIRE(start != std::string::npos);
    const std::size_t begin = start + key.size();
    const std::size_t end = element.find('"', begin);
    REQUIRE(end != std::string::npos);
    return element.substr(begin, end - begin);
}

struct PvdEntry {
    std::string timestep;  ///< as printed
    double time;
    std::string file;
};

/// The DataSet entries of a .pvd file, by plain string search.
inline std::vector<PvdEntry> parse_pvd(const fs::path& path) {
    const std::string xml = read_text(path);
    REQUIRE(xml.find("<VTKFile type=\"Collection\"") != std::string::npos);
    REQUIRE(xml.find("</VTKFile>") != std::string::npos);
    std::vector<PvdEntry> entries;
    for (std::size_t at = xml.find("<DataSet"); at != std::string::npos;
         at = xml.find("<DataSet", at + 1)) {
        const std::size_t close = xml.find("/>", at);
        REQUIRE(close != std::string::npos);
        const std::string element = xml.substr(at, close - at);
        const std::string timestep = attribute(element, "timestep");
        entries.push_back(
            {timestep, std::strtod(timestep.c_str(), nullptr), attribute(element, "file")});
    }
    return entries;
}

/// `line` split at commas.
inline std::vector<std::string> split_csv(const std::string& line) {
    std::vector<std::string> fields;
    std::stringstream ss(line);
    std::string field;
    while (std::getline(ss, field, ',')) fields.push_back(field);
    return fields;
}

}  // namespace fiberdem::test
