#pragma once
// A resume's CSV files (energy.csv, breaks.csv) continue after its checkpoint: the rows written
// after it (a run killed later) are dropped first, so that the file has neither duplicates nor
// holes.

#include <filesystem>
#include <string>

namespace fiberdem::app {

/// Rewrites `path` (atomically) with its header and the whole rows whose first column, the step,
/// is at most last_step; `what` names the file in messages ("energy.csv"). Throws
/// std::runtime_error naming the file when it cannot be read or its header is not `header`.
void cut_csv_after(const std::filesystem::path& path, const std::string& header, double last_step,
                   const std::string& what);

}  // namespace fiberdem::app
