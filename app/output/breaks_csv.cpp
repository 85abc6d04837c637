#include "app/output/breaks_csv.hpp"

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <stdexcept>
#include <string>
#include <utility>

#include "app/output/csv_cut.hpp"

namespace fiberdem::app {

const char* BreaksCsv::header() {
    return "step,time,bond,sphere_i,sphere_j,fiber,cause,x,y,z,energy";
}

BreaksCsv::BreaksCsv(std::filesystem::path path) : path_(std::move(path)) {
    out_.open(path_, std::ios::out | std::ios::trunc);
    out_ << header() << '\n' << std::flush;
    if (!out_) throw std::runtime_error(path_.string() + ": cannot write: " + std::strerror(errno));
}

BreaksCsv BreaksCsv::continued(std::filesystem::path path, double last_step) {
    BreaksCsv csv;
    csv.path_ = std::move(path);
    cut_csv_after(csv.path_, header(), last_step, "breaks.csv");
    csv.out_.open(csv.path_, std::ios::out | std::ios::app);
    if (!csv.out_) throw std::runtime_error(csv.path_.string() + ": cannot open for writing");
    return csv;
}

void BreaksCsv::rows(std::size_t step, const std::vector<BondBreak>& breaks, const Bonds& bonds,
                     const Particles& p) {
    std::string text;
    char line[512];
    for (const BondBreak& b : breaks) {
        const std::int32_t i = bonds.i[b.bond], j = bonds.j[b.bond];
        std::snprintf(line, sizeof line, "%zu,%.17g,%u,%d,%d,%d,%s,%.17g,%.17g,%.17g,%.17g\n", step,
                      b.time, b.bond, i, j, p.fiber_id[static_cast<std::size_t>(i)], name(b.cause),
                      b.position.x(), b.position.y(), b.position.z(), b.energy);
        text += line;
    }
    out_.write(text.data(), static_cast<std::streamsize>(text.size()));
    out_.flush();
    if (!out_)
        throw std::runtime_error(path_.string() + ": cannot write a row: " + std::strerror(errno));
}

}  // namespace fiberdem::app
