#include "app/verify/verify.hpp"

#include <chrono>
#include <iostream>
#include <sstream>

#include "app/output/atomic_file.hpp"
#include "app/verify/case_support.hpp"
#include "app/verify/cases.hpp"
#include "app/verify/critical_step_study.hpp"
#include "app/verify/report.hpp"
#include "app/verify/stability_study.hpp"

namespace fiberdem::app {

namespace {

constexpr const char* critical_step_name = "critical_step";
constexpr const char* model_error_name = "cantilever_model_error";

double seconds_since(std::chrono::steady_clock::time_point t0) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

bool selected(const std::string& name, const std::string& only) {
    return only.empty() || name.find(only) != std::string::npos;
}

int run_stability(const VerifyOptions& opt) {
    const auto t0 = std::chrono::steady_clock::now();
    const StabilityGrid grid = opt.quick ? corner_stability_grid() : full_stability_grid();
    const auto cells = stability_study(grid);
    const std::string map = stability_map(cells);
    std::filesystem::create_directories(opt.out);
    std::ostringstream md;
    md << "# fiberdem verify --stability" << (opt.quick ? " --quick" : "") << "\n\n"
       << "dt = auto (0.5 x the estimated critical step), " << grid.steps
       << " steps per cell; 8 spheres per fiber, heavy and light alternating, kicked, gravity.\n\n"
       << map;
    write_text_file_atomically(opt.out / "stability.md", md.str());
    write_text_file_atomically(opt.out / "stability.csv", stability_csv(cells));
    std::cout << md.str() << "\nwritten: " << (opt.out / "stability.md").string() << ", "
              << (opt.out / "stability.csv").string() << " (" << fmt_g(seconds_since(t0), 3)
              << " s)\n";
    for (const auto& c : cells)
        if (!c.bounded || !c.finished) return 1;
    return 0;
}

}  // namespace

int run_verify(const VerifyOptions& opt) {
    if (opt.stability) return run_stability(opt);
    const auto t0 = std::chrono::steady_clock::now();

    std::vector<VerifyCase> cases;
    std::vector<std::string> names;
    for (VerifyCase& c : all_cases(opt.quick)) {
        names.push_back(c.name);
        if (selected(c.name, opt.only)) cases.push_back(std::move(c));
    }
    names.push_back(model_error_name);
    names.push_back(critical_step_name);
    const bool model = selected(model_error_name, opt.only);
    const bool critical = selected(critical_step_name, opt.only);
    if (cases.empty() && !model && !critical) {
        std::cerr << "error: --case " << opt.only << " matches no study; the studies are:";
        for (const auto& n : names) std::cerr << " " << n;
        std::cerr << "\n";
        return 2;
    }

    bool ok = true;
    std::vector<CaseResult> results;
    for (const VerifyCase& c : cases) {
        const auto t = std::chrono::steady_clock::now();
        results.push_back(run_case(c));
        ok = ok && results.back().passed();
        std::cerr << "verify    " << c.name << ": error " << fmt_g(results.back().finest_error())
                  << ", order " << fmt_g(results.back().finest_order()) << " ("
                  << fmt_g(seconds_since(t), 2) << " s)\n";
    }
    std::vector<ModelErrorRow> model_rows;
    if (model)
        model_rows = cantilever_model_errors(opt.quick ? std::vector<int>{5, 10, 20, 40}
                                                       : std::vector<int>{5, 10, 20, 40, 80});
    std::vector<CriticalStepRow> critical_rows;
    if (critical) {
        critical_rows = critical_step_study({0.0, 0.01, 0.1, 1.0, 10.0, 100.0}, 3000);
        for (const auto& r : critical_rows) ok = ok && r.ratio() <= 1.0 && r.ratio() >= 1.0 / 3.0;
    }

    std::ostringstream md;
    md << "# fiberdem verify" << (opt.quick ? " --quick" : "") << "\n\n";
    if (!results.empty()) {
        md << "## Error against run time\n\nFinest rung of each case (dt_c: the estimated "
              "critical step that dt = auto scales; order: observed between the two finest "
              "rungs).\n\n"
           << cases_summary_markdown(results) << "\n### Every rung\n\n"
           << rungs_markdown(results) << "\n### The cases\n\n"
           << cases_notes_markdown(results) << "\n";
    }
    if (!model_rows.empty())
        md << "## Model error: the discrete cantilever against the continuum\n\nN free spheres "
              "on L = 0.1 m at r = 2.5 mm (EI = Y* I fixed); exact discrete values (closed form, "
              "and the chain's own eigenproblem for the frequency). Timoshenko with kappa G A = "
              "G* A, the chain's shear rigidity.\n\n"
           << model_error_markdown(model_rows) << "\n";
    if (!critical_rows.empty())
        md << "## The critical time step against the largest stable one\n\nBisection of the "
              "largest dt at which a random perturbation stays bounded for 3000 steps.\n\n"
           << critical_step_markdown(critical_rows) << "\n";

    std::filesystem::create_directories(opt.out);
    write_text_file_atomically(opt.out / "verify.md", md.str());
    std::vector<std::string> written = {"verify.md"};
    if (!results.empty()) {
        write_text_file_atomically(opt.out / "verify.csv", cases_csv(results));
        written.push_back("verify.csv");
        if (auto problem =
                plot_work_precision(opt.out / "verify.csv", opt.out / "work_precision.png"))
            std::cerr << "warning: no work-precision plot: " << *problem << "\n";
        else
            written.push_back("work_precision.png");
    }
    if (!model_rows.empty()) {
        write_text_file_atomically(opt.out / "model_error.csv", model_error_csv(model_rows));
        written.push_back("model_error.csv");
    }
    if (!critical_rows.empty()) {
        write_text_file_atomically(opt.out / "critical_step.csv", critical_step_csv(critical_rows));
        written.push_back("critical_step.csv");
    }

    std::cout << md.str();
    std::cout << "written in " << opt.out.string() << ":";
    for (const auto& w : written) std::cout << " " << w;
    std::cout << " (" << fmt_g(seconds_since(t0), 3) << " s)\n";
    if (!ok) std::cout << "verification FAILED: see the rows marked FAIL or no\n";
    return ok ? 0 : 1;
}

}  // namespace fiberdem::app
