// Round trips of the collections and series (STYLE.md §7.8): .pvd collections, energy.csv, a
// run's numbered series with fixed and moving walls, and run.json, read back as text (and the
// series' files with VTK) and compared exactly with what was written.

#include "tests/app/output_checks.hpp"

using namespace fiberdem;
using namespace fiberdem::app;
using namespace fiberdem::test;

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
