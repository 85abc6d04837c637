// Round trips of the output writers (STYLE.md §7.8): write with app/output, read back with VTK's
// own XML reader (or as text for .pvd and .csv) and compare every number with what was written.
// Doubles are stored as Float64 and printed with %.17g, so every comparison is exact.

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

namespace fs = std::filesystem;
using namespace fiberdem;
using namespace fiberdem::app;

namespace {

/// A fresh, empty directory for one test case, under the build tree so it can be inspected
/// (tests/python/check_vtu_series.py runs on the "series" one).
fs::path fresh_dir(const std::string& name) {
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

std::string read_text(const fs::path& path) {
    std::ifstream in(path, std::ios::binary);
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
}

/// No "*.tmp" file is left in `dir`: every file was renamed into place.
bool no_tmp_files(const fs::path& dir) {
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

WallMesh two_walls() {
    WallMesh walls;
    walls.vertices = {Vec3(-1.0 / 3.0, 0.0, 0.0), Vec3(1.0, 0.0, 0.1), Vec3(0.0, pi, 0.0),
                      Vec3(1e-3, 2e-3, -1.0 / 7.0)};
    walls.triangles = {{0, 1, 2}, {1, 3, 2}};
    walls.wall_id = {0, 5};
    return walls;
}

vtkSmartPointer<vtkUnstructuredGrid> read_vtu(const fs::path& path) {
    vtkNew<vtkXMLUnstructuredGridReader> reader;
    reader->SetFileName(path.string().c_str());
    reader->Update();
    REQUIRE(reader->GetErrorCode() == vtkErrorCode::NoError);
    vtkSmartPointer<vtkUnstructuredGrid> grid = reader->GetOutput();
    REQUIRE(grid != nullptr);
    return grid;
}

/// Points are Float64 and equal to `x`.
void check_points(vtkUnstructuredGrid* grid, const std::vector<Vec3>& x) {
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
void check_array(vtkDataArray* array, const char* name, int type, vtkIdType n, int components,
                 const std::function<double(std::size_t, int)>& value) {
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

std::function<double(std::size_t, int)> of(const std::vector<double>& v) {
    return [&v](std::size_t k, int) { return v[k]; };
}
std::function<double(std::size_t, int)> of(const std::vector<Vec3>& v) {
    return [&v](std::size_t k, int c) { return v[k][c]; };
}

/// The particles file holds the spheres and every point array exactly.
void check_particles_file(const fs::path& path, const Particles& p, const ForceTorque& ft) {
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
void check_no_bonds_file(const fs::path& path, vtkUnstructuredGrid* grid) {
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
void check_bonds_file(const fs::path& path, const Particles& p, const Bonds& b,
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
std::string attribute(const std::string& element, const std::string& name) {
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
std::vector<PvdEntry> parse_pvd(const fs::path& path) {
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
std::vector<std::string> split_csv(const std::string& line) {
    std::vector<std::string> fields;
    std::stringstream ss(line);
    std::string field;
    while (std::getline(ss, field, ',')) fields.push_back(field);
    return fields;
}

}  // namespace

TEST_CASE("vtu writer: particles file has one vertex per sphere and every point array as written") {
    const fs::path dir = fresh_dir("particles");
    const FiveSpheres s;
    write_particles_vtu(dir / "particles.vtu", s.particles, s.ft);
    check_particles_file(dir / "particles.vtu", s.particles, s.ft);
    CHECK(no_tmp_files(dir));
}

TEST_CASE("vtu writer: bonds file has one line per listed intact bond between sphere centres") {
    const fs::path dir = fresh_dir("bonds");
    const FiveSpheres s;
    const FourBonds b;
    write_bonds_vtu(dir / "bonds.vtu", s.particles, b.bonds, b.observables);
    check_bonds_file(dir / "bonds.vtu", s.particles, b.bonds, b.observables);
    CHECK(no_tmp_files(dir));
}

TEST_CASE("vtu writer: a bonds file with no intact bond keeps the points and one empty polygon") {
    const fs::path dir = fresh_dir("no_bonds");
    const FiveSpheres s;
    FourBonds b;
    b.bonds.intact = {0, 0, 0, 0};
    b.observables = BondObservables{};
    write_bonds_vtu(dir / "bonds.vtu", s.particles, b.bonds, b.observables);
    check_bonds_file(dir / "bonds.vtu", s.particles, b.bonds, b.observables);
}

TEST_CASE("vtu writer: walls file has the triangles and their wall ids") {
    const fs::path dir = fresh_dir("walls");
    const WallMesh walls = two_walls();
    write_walls_vtu(dir / "walls.vtu", walls);

    const auto grid = read_vtu(dir / "walls.vtu");
    check_points(grid, walls.vertices);
    REQUIRE(grid->GetNumberOfCells() == 2);
    for (vtkIdType c = 0; c < 2; ++c) {
        CHECK(grid->GetCellType(c) == VTK_TRIANGLE);
        vtkNew<vtkIdList> ids;
        grid->GetCellPoints(c, ids);
        REQUIRE(ids->GetNumberOfIds() == 3);
        for (int k = 0; k < 3; ++k) CHECK(ids->GetId(k) == walls.triangles[c][k]);
    }
    check_array(grid->GetCellData()->GetArray("wall_id"), "wall_id", VTK_INT, 2, 1,
                [&](std::size_t k, int) { return walls.wall_id[k]; });
}

TEST_CASE("vtu writer: files are inline binary, base64 and zlib-compressed, 64-bit headers") {
    const fs::path dir = fresh_dir("format");
    const FiveSpheres s;
    write_particles_vtu(dir / "particles.vtu", s.particles, s.ft);
    const std::string text = read_text(dir / "particles.vtu");
    CHECK(text.find("compressor=\"vtkZLibDataCompressor\"") != std::string::npos);
    CHECK(text.find("header_type=\"UInt64\"") != std::string::npos);
    CHECK(text.find("format=\"binary\"") != std::string::npos);
    CHECK(text.find("AppendedData") == std::string::npos);
    CHECK(text.find("format=\"appended\"") == std::string::npos);
    CHECK(text.find("format=\"ascii\"") == std::string::npos);
}

TEST_CASE("vtu writer: many blocks, stored and compressed, read back exactly") {
    // 20,000 spheres: every array spans several 32 KiB blocks, the last one partial. Doubles
    // that zlib cannot shrink (an LCG's bits) are stored, constant radii and masses and the
    // ids compressed: each must read back bit for bit.
    const fs::path dir = fresh_dir("blocks");
    Particles p;
    std::uint64_t state = 12345;
    const auto noise = [&] {
        state = state * 6364136223846793005ULL + 1442695040888963407ULL;
        return static_cast<double>(state >> 11) * 0x1.0p-53 - 0.5;
    };
    const std::size_t n = 20000;
    for (std::size_t k = 0; k < n; ++k) {
        const std::size_t i = p.add(Vec3(noise(), noise(), noise()), 5e-4, 1000.0,
                                    static_cast<std::int32_t>(k / 20), 0);
        p.velocity[i] = Vec3(noise(), noise(), noise());
        p.angular_velocity[i] = Vec3(noise(), 0.0, noise());
        p.orientation[i] = Quat(noise(), noise(), noise(), noise()).normalized();
        p.fixed[i] = k % 7 == 0;
    }
    ForceTorque ft;
    ft.reset(n);
    for (std::size_t k = 0; k < n; ++k) {
        ft.force[k] = Vec3(noise(), noise(), noise());
        ft.torque[k] = Vec3(noise(), noise(), 0.0);
    }
    write_particles_vtu(dir / "particles.vtu", p, ft);
    check_particles_file(dir / "particles.vtu", p, ft);
    // The noise (17 doubles per sphere) cannot shrink: the file holds at least its base64. The
    // file as written raw would hold 4/3 of 186 bytes per sphere (21 doubles, 4 ints, 2 bytes);
    // the constant and integer arrays (radius, mass, ids, fibers, cells: 34 bytes) shrink to
    // under half, the two zero components (16 bytes) at worst are stored.
    const double noise_bytes = 4.0 / 3.0 * 17 * 8 * n;
    const double file_bytes = static_cast<double>(fs::file_size(dir / "particles.vtu"));
    CHECK(file_bytes > noise_bytes);
    CHECK(file_bytes < 4.0 / 3.0 * (17 * 8 + 16 + 17) * n);

    Bonds bonds;
    BondObservables o;
    for (std::size_t k = 0; k + 1 < n; ++k) {
        bonds.i.push_back(static_cast<std::int32_t>(k));
        bonds.j.push_back(static_cast<std::int32_t>(k + 1));
        bonds.intact.push_back(k % 5 != 3);
        if (!bonds.intact.back()) continue;
        o.bond.push_back(static_cast<std::int32_t>(k));
        for (auto* v : {&o.normal_force, &o.shear_force, &o.bending_moment, &o.twist_moment,
                        &o.strain, &o.energy})
            v->push_back(noise());
    }
    bonds.shape_of.assign(bonds.i.size(), 0);
    bonds.s_0.assign(bonds.i.size(), 1e-3);
    bonds.shapes.resize(1);
    bonds.kind.assign(bonds.i.size(), 0);
    bonds.kinds.resize(1);
    write_bonds_vtu(dir / "bonds.vtu", p, bonds, o);
    check_bonds_file(dir / "bonds.vtu", p, bonds, o);
}

TEST_CASE("vtu writer: a file that cannot be written throws an error naming its path") {
    const fs::path dir = fresh_dir("unwritable");
    const fs::path path = dir / "missing_subdir" / "particles.vtu";
    const FiveSpheres s;
    try {
        write_particles_vtu(path, s.particles, s.ft);
        FAIL("no exception");
    } catch (const std::runtime_error& e) {
        CHECK_THAT(e.what(), Catch::Contains(path.string()));
    }
    CHECK(!fs::exists(path));
    CHECK(!fs::exists(dir / "missing_subdir"));
}

TEST_CASE("vtu writer: inconsistent input throws an error naming the path and the array") {
    const fs::path dir = fresh_dir("inconsistent");
    const fs::path path = dir / "out.vtu";
    const FiveSpheres s;

    SECTION("a particle array of the wrong length") {
        Particles p = s.particles;
        p.radius.pop_back();
        CHECK_THROWS_WITH(write_particles_vtu(path, p, s.ft),
                          Catch::Contains(path.string()) && Catch::Contains("particles.radius") &&
                              Catch::Contains("has 4 entries, expected 5"));
    }
    SECTION("a force array of the wrong length") {
        ForceTorque ft = s.ft;
        ft.torque.push_back(Vec3::Zero());
        CHECK_THROWS_WITH(write_particles_vtu(path, s.particles, ft),
                          Catch::Contains(path.string()) && Catch::Contains("torque"));
    }
    SECTION("an observable array of the wrong length") {
        FourBonds b;
        b.observables.strain.pop_back();
        CHECK_THROWS_WITH(write_bonds_vtu(path, s.particles, b.bonds, b.observables),
                          Catch::Contains(path.string()) && Catch::Contains("observables.strain"));
    }
    SECTION("a broken bond listed") {
        FourBonds b;
        b.observables.bond[1] = 1;
        CHECK_THROWS_WITH(write_bonds_vtu(path, s.particles, b.bonds, b.observables),
                          Catch::Contains(path.string()) &&
                              Catch::Contains("observables.bond[1] = 1 is a broken bond"));
    }
    SECTION("a bond index out of range") {
        FourBonds b;
        b.observables.bond[2] = 4;
        CHECK_THROWS_WITH(write_bonds_vtu(path, s.particles, b.bonds, b.observables),
                          Catch::Contains("observables.bond[2] = 4 is not a bond index"));
    }
    SECTION("a wall vertex out of range") {
        WallMesh walls = two_walls();
        walls.triangles[1][2] = 4;
        CHECK_THROWS_WITH(
            write_walls_vtu(path, walls),
            Catch::Contains(path.string()) && Catch::Contains("walls.triangles[1] has vertex 4"));
    }
    CHECK(!fs::exists(path));
    CHECK(no_tmp_files(dir));
}

TEST_CASE("pvd collection: lists every file with its time to 17 significant digits") {
    const fs::path dir = fresh_dir("pvd");
    const std::vector<double> times = {0.0, 1e-7 / 3.0, pi * 1e-6,
                                       0.1, 2.0 / 3.0,  12345.678901234567};
    PvdCollection pvd(dir / "series.pvd");
    for (std::size_t k = 0; k < times.size(); ++k) {
        const std::string file = "f_" + std::to_string(k) + ".vtu";
        std::ofstream(dir / file) << "x";
        pvd.add(times[k], file);
    }
    pvd.write();
    CHECK(no_tmp_files(dir));

    const std::vector<PvdEntry> entries = parse_pvd(dir / "series.pvd");
    REQUIRE(entries.size() == times.size());
    for (std::size_t k = 0; k < times.size(); ++k) {
        INFO("entry " << k << ": timestep=\"" << entries[k].timestep << "\"");
        CHECK(entries[k].time == times[k]);
        CHECK(entries[k].file == "f_" + std::to_string(k) + ".vtu");
        CHECK(fs::exists(dir / entries[k].file));
    }
    // %.17g prints 17 significant digits where the shortest round-trip form would be shorter.
    CHECK(entries[3].timestep == "0.10000000000000001");
}

TEST_CASE("pvd collection: a time that is not finite or does not increase is rejected") {
    const fs::path dir = fresh_dir("pvd_reject");
    PvdCollection pvd(dir / "series.pvd");
    pvd.add(1.0, "a.vtu");
    CHECK_THROWS_AS(pvd.add(1.0, "b.vtu"), std::invalid_argument);
    CHECK_THROWS_AS(pvd.add(0.5, "b.vtu"), std::invalid_argument);
    CHECK_THROWS_AS(pvd.add(std::nan(""), "b.vtu"), std::invalid_argument);
    CHECK(pvd.entries().size() == 1);
}

TEST_CASE("pvd collection: file names are XML-escaped") {
    const fs::path dir = fresh_dir("pvd_escape");
    PvdCollection pvd(dir / "series.pvd");
    pvd.add(0.0, "a&b<\"c\">.vtu");
    pvd.write();
    CHECK(read_text(dir / "series.pvd").find("file=\"a&amp;b&lt;&quot;c&quot;&gt;.vtu\"") !=
          std::string::npos);
}

TEST_CASE("energy csv: header and rows round-trip at full precision, each row flushed") {
    const fs::path dir = fresh_dir("csv");
    const std::vector<std::string> columns = {"time", "kinetic", "elastic", "intact_bonds"};
    const std::vector<std::vector<double>> rows = {{0.0, 1.0 / 3.0, -0.0, 4.0},
                                                   {1e-7 / 3.0, 1e-300, pi * 1e20, 3.0},
                                                   {0.1, 2.0 / 3.0, 5e-324, 2.0}};
    EnergyCsv csv(dir / "energy.csv", columns);
    for (std::size_t r = 0; r < rows.size(); ++r) {
        csv.row(rows[r]);

        // Read back while the writer is still open: the flushed rows are all there.
        std::ifstream in(dir / "energy.csv");
        std::string line;
        REQUIRE(std::getline(in, line));
        CHECK(split_csv(line) == columns);
        for (std::size_t k = 0; k <= r; ++k) {
            INFO("row " << k << ": " << line);
            REQUIRE(std::getline(in, line));
            const std::vector<std::string> fields = split_csv(line);
            REQUIRE(fields.size() == columns.size());
            for (std::size_t c = 0; c < columns.size(); ++c) {
                CHECK(std::strtod(fields[c].c_str(), nullptr) == rows[k][c]);
            }
        }
        CHECK(!std::getline(in, line));
    }
    CHECK_THROWS_AS(csv.row({1.0, 2.0}), std::invalid_argument);
    CHECK_THROWS_AS(EnergyCsv(dir / "bad.csv", {"time", "a,b"}), std::invalid_argument);
}

TEST_CASE("series writer: numbered steps, walls and collections that list only complete files") {
    const fs::path dir = fresh_dir("series") / "run";
    SeriesWriter series(dir);  // creates the nested directory
    REQUIRE(fs::is_directory(dir));
    series.write_walls(two_walls());
    CHECK_THROWS_AS(series.write_walls(two_walls()), std::logic_error);

    // Four steps; the spheres move and bonds break: 4, 3, 2, then no bond listed.
    FiveSpheres s;
    FourBonds b;
    const std::vector<std::size_t> index = {0, 10, 20, 1000000};
    const std::vector<double> time = {0.0, 1e-6 / 3.0, 2e-6 / 3.0, 0.1};
    const std::vector<std::vector<std::int32_t>> listed = {{0, 1, 2, 3}, {3, 0, 2}, {0, 2}, {}};
    const std::vector<std::vector<std::uint8_t>> intact = {
        {1, 1, 1, 1}, {1, 0, 1, 1}, {1, 0, 1, 0}, {0, 0, 0, 0}};
    std::vector<Particles> written;
    std::vector<BondObservables> observed;
    for (std::size_t step = 0; step < 4; ++step) {
        for (std::size_t i = 0; i < s.particles.size(); ++i) {
            s.particles.position[i] += 1e-5 * s.particles.velocity[i] / 3.0;
        }
        b.bonds.intact = intact[step];
        BondObservables o;
        for (const std::int32_t id : listed[step]) {
            o.bond.push_back(id);
            o.normal_force.push_back(0.1 * id - 1.0 / (step + 3.0));
            o.shear_force.push_back(1e-9 * id);
            o.bending_moment.push_back(1e-12 * (step + 1.0) / 3.0);
            o.twist_moment.push_back(-1e-13 * id);
            o.strain.push_back(1e-6 * (id - 1.5) / 7.0);
            o.energy.push_back(1e-19 * id * (step + 1.0));
        }
        series.write_step(index[step], time[step], s.particles, s.ft, b.bonds, o);
        written.push_back(s.particles);
        observed.push_back(o);
    }
    // A step that does not advance in time is rejected before any file is written.
    CHECK_THROWS_AS(series.write_step(11, time[3], s.particles, s.ft, b.bonds, observed[3]),
                    std::invalid_argument);
    CHECK(!fs::exists(dir / "particles_000011.vtu"));
    CHECK(no_tmp_files(dir));

    const std::vector<std::string> particle_files = {"particles_000000.vtu", "particles_000010.vtu",
                                                     "particles_000020.vtu",
                                                     "particles_1000000.vtu"};
    const std::vector<std::string> bond_files = {"bonds_000000.vtu", "bonds_000010.vtu",
                                                 "bonds_000020.vtu", "bonds_1000000.vtu"};
    const std::vector<PvdEntry> particles_pvd = parse_pvd(dir / "particles.pvd");
    const std::vector<PvdEntry> bonds_pvd = parse_pvd(dir / "bonds.pvd");
    REQUIRE(particles_pvd.size() == 4);
    REQUIRE(bonds_pvd.size() == 4);
    for (std::size_t step = 0; step < 4; ++step) {
        INFO("step " << step);
        CHECK(particles_pvd[step].time == time[step]);
        CHECK(bonds_pvd[step].time == time[step]);
        REQUIRE(particles_pvd[step].file == particle_files[step]);
        REQUIRE(bonds_pvd[step].file == bond_files[step]);
        check_particles_file(dir / particles_pvd[step].file, written[step], s.ft);
        check_bonds_file(dir / bonds_pvd[step].file, written[step], b.bonds, observed[step]);
    }

    const std::vector<PvdEntry> walls_pvd = parse_pvd(dir / "walls.pvd");
    REQUIRE(walls_pvd.size() == 1);
    CHECK(walls_pvd[0].time == 0.0);
    CHECK(walls_pvd[0].file == "walls.vtu");
    CHECK(read_vtu(dir / "walls.vtu")->GetNumberOfCells() == 2);
}

TEST_CASE("SeriesWriter: moving walls are a series, each file where the motion put the walls") {
    const fs::path dir = fresh_dir("walls_series");
    WallMesh walls = two_walls();
    walls.vertex_wall = {0, 0, 0, 1};
    // Wall 0 fixed; wall 1 translates at (0, 0, -0.5) m/s and spins at 2 rad/s about z through
    // its vertex's start, so that vertex only translates.
    walls.motion = {WallMotion{},
                    WallMotion{Vec3(0.0, 0.0, -0.5), Vec3(0.0, 0.0, 2.0), walls.vertices[3]}};
    REQUIRE(walls.moving());
    SeriesWriter series(dir);
    const std::vector<double> times = {0.0, 0.25, 1.0};
    for (std::size_t k = 0; k < times.size(); ++k)
        series.write_walls_step(k, times[k], walls.at(times[k]));
    CHECK_THROWS_AS(series.write_walls_step(3, 1.0, walls.at(1.0)), std::invalid_argument);
    CHECK_THROWS_AS(series.write_walls(walls), std::logic_error);
    CHECK(!fs::exists(dir / "walls.vtu"));
    CHECK(no_tmp_files(dir));
    const std::vector<PvdEntry> pvd = parse_pvd(dir / "walls.pvd");
    REQUIRE(pvd.size() == times.size());
    for (std::size_t k = 0; k < times.size(); ++k) {
        INFO("step " << k);
        CHECK(pvd[k].time == times[k]);
        std::vector<Vec3> expected = walls.vertices;
        expected[3] += times[k] * Vec3(0.0, 0.0, -0.5);  // on the rotation axis: no turn
        check_points(read_vtu(dir / pvd[k].file), expected);
    }
}

TEST_CASE("write_json: pretty-printed with 2 spaces, written atomically, round-trips") {
    const fs::path dir = fresh_dir("json");
    const nlohmann::json value = {
        {"version", "0.1.0"}, {"dt", 1e-7 / 3.0}, {"pipeline", {"gravity", "cohesion fiber bond"}}};
    write_json(dir / "run.json", value);
    CHECK(no_tmp_files(dir));
    const std::string text = read_text(dir / "run.json");
    CHECK(text == value.dump(2) + "\n");
    CHECK(text.find("\n  \"dt\": ") != std::string::npos);
    const nlohmann::json back = nlohmann::json::parse(text);
    CHECK(back == value);
    CHECK(back["dt"].get<double>() == 1e-7 / 3.0);
    CHECK_THROWS_AS(write_json(dir / "missing" / "run.json", value), std::runtime_error);
}
