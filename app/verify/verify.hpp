#pragma once
// `fiberdem verify`: error against run time for every verification case, the critical time step
// against the largest stable one, and (with --stability) the stability map (DESIGN.md §5, §7).

#include <filesystem>
#include <string>

namespace fiberdem::app {

struct VerifyOptions {
    bool quick = false;                        ///< short ladders, fewer refinements (< 1 min)
    std::filesystem::path out = "out/verify";  ///< where the CSV, Markdown and PNG go
    std::string only;                          ///< run only the studies whose name contains this
    bool stability = false;                    ///< the stability study instead of the accuracy
};

/// Runs the studies, prints the tables, writes the files. Returns 0 when every case is within its
/// tolerance (and order, estimate bracket, stability), 1 when one is not, 2 for a --case that
/// matches nothing.
int run_verify(const VerifyOptions& options);

}  // namespace fiberdem::app
