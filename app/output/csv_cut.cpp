#include "app/output/csv_cut.hpp"

#include <cstdlib>
#include <fstream>
#include <stdexcept>

#include "app/output/atomic_file.hpp"

namespace fiberdem::app {

void cut_csv_after(const std::filesystem::path& path, const std::string& header, double last_step,
                   const std::string& what) {
    std::ifstream in(path);
    if (!in) throw std::runtime_error(path.string() + ": cannot open the run's " + what);
    std::string line, kept;
    if (!std::getline(in, line) || line != header)
        throw std::runtime_error(path.string() + ": its header is not " + what + "'s");
    kept = line + "\n";
    // Whole rows only (each is written at once, ending in a newline).
    while (std::getline(in, line) && !in.eof()) {
        char* end = nullptr;
        const double step = std::strtod(line.c_str(), &end);
        if (end == line.c_str() || step > last_step) break;
        kept += line + "\n";
    }
    in.close();
    write_text_file_atomically(path, kept);
}

}  // namespace fiberdem::app
