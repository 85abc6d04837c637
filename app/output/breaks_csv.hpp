#pragma once
// breaks.csv (docs/output.md): one line per bond that broke, in the order found, flushed as it is
// written: step, time, bond, its two spheres and fiber, the cause, where and the energy released.

#include <filesystem>
#include <fstream>
#include <vector>

#include "lib/state/bonds.hpp"
#include "lib/state/particles.hpp"

namespace fiberdem::app {

class BreaksCsv {
  public:
    /// Creates (truncates) `path` with the header line. Throws std::runtime_error naming the
    /// path if it cannot be written.
    explicit BreaksCsv(std::filesystem::path path);

    /// A resumed run: continues the file at `path` with its rows up to step `last_step`; later
    /// rows (a run killed after its last checkpoint wrote them) are dropped, the file rewritten
    /// atomically. Throws std::runtime_error naming the path when it is missing or its header
    /// is not breaks.csv's.
    static BreaksCsv continued(std::filesystem::path path, double last_step);

    /// Appends the breaks found in the state of step `step`, and flushes. Throws
    /// std::runtime_error naming the path if the write fails.
    void rows(std::size_t step, const std::vector<BondBreak>& breaks, const Bonds& bonds,
              const Particles& p);

    static const char* header();

  private:
    BreaksCsv() = default;
    std::filesystem::path path_;
    std::ofstream out_;
};

}  // namespace fiberdem::app
