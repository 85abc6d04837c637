#pragma once
// The report of `fiberdem verify`: CSV files, Markdown tables and the work-precision plot.

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "app/verify/cases.hpp"
#include "app/verify/critical_step_study.hpp"
#include "app/verify/stability_study.hpp"
#include "app/verify/verify_case.hpp"

namespace fiberdem::app {

/// One row per case: finest rung, error, observed order, tolerance, pass.
std::string cases_summary_markdown(const std::vector<CaseResult>& results);
/// One row per rung of every case.
std::string rungs_markdown(const std::vector<CaseResult>& results);
/// One line per rung: case, fraction, dt_s, steps, wall_s, error, order, tolerance, convergence,
/// passed. The plot script reads it.
std::string cases_csv(const std::vector<CaseResult>& results);
/// What each case simulates, its reference, measure, tolerance and notes.
std::string cases_notes_markdown(const std::vector<CaseResult>& results);

std::string model_error_markdown(const std::vector<ModelErrorRow>& rows);
std::string model_error_csv(const std::vector<ModelErrorRow>& rows);

std::string critical_step_markdown(const std::vector<CriticalStepRow>& rows);
std::string critical_step_csv(const std::vector<CriticalStepRow>& rows);

std::string stability_csv(const std::vector<StabilityCell>& cells);

/// Runs app/verify/plot_work_precision.py with /usr/bin/python3 on the cases CSV. Returns what
/// went wrong, or nothing when the PNG was written.
std::optional<std::string> plot_work_precision(const std::filesystem::path& csv,
                                               const std::filesystem::path& png);

}  // namespace fiberdem::app
