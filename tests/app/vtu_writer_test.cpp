// Round trips of the VTU writers (STYLE.md §7.8): write particles, bonds and walls files with
// app/output, read them back with VTK's own XML reader and compare every number with what was
// written. Doubles are stored as Float64 and printed with %.17g, so every comparison is exact.

#include "tests/app/output_checks.hpp"

using namespace fiberdem;
using namespace fiberdem::app;
using namespace fiberdem::test;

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
