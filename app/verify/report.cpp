#include "app/verify/report.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <sstream>

#include "app/verify/case_support.hpp"

namespace fiberdem::app {

namespace {

std::string num(double x, int precision = 3) {
    if (std::isnan(x)) return "–";
    if (std::isinf(x)) return "inf";
    return fmt_g(x, precision);
}

// Full precision for the CSV files.
std::string full(double x) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.17g", x);
    return buf;
}

std::string convergence_name(Convergence c) {
    switch (c) {
        case Convergence::second_order:
            return "second_order";
        case Convergence::reported:
            return "reported";
        default:
            return "none";
    }
}

std::string expected_order(Convergence c) {
    switch (c) {
        case Convergence::second_order:
            return "2";
        case Convergence::reported:
            return "not asserted";
        default:
            return "0: static";
    }
}

std::string quote_for_shell(const std::string& s) {
    std::string q = "'";
    for (const char ch : s) q += ch == '\'' ? std::string("'\\''") : std::string(1, ch);
    return q + "'";
}

}  // namespace

std::string cases_summary_markdown(const std::vector<CaseResult>& results) {
    std::ostringstream s;
    s << "| case | error at dt = auto (0.5 dt_c) | finest dt/dt_c | steps | wall [s] | error | "
         "order (expected) | tolerance | result |\n";
    s << "|---|---|---|---|---|---|---|---|---|\n";
    for (const CaseResult& r : results) {
        const RungResult& fine = r.rungs.back();
        double at_auto = std::numeric_limits<double>::quiet_NaN();
        for (const RungResult& g : r.rungs)
            if (g.fraction == 0.5) at_auto = g.outcome.error;
        s << "| " << r.spec.name << " | " << num(at_auto, 2) << " | " << num(fine.fraction) << " | "
          << fine.outcome.steps << " | " << num(fine.outcome.wall_s, 2) << " | "
          << num(fine.outcome.error, 2) << " | " << num(fine.order, 3) << " ("
          << expected_order(r.spec.convergence) << ") | " << num(r.spec.tolerance, 2) << " | "
          << (r.passed() ? "pass" : "**FAIL**") << " |\n";
    }
    return s.str();
}

std::string rungs_markdown(const std::vector<CaseResult>& results) {
    std::ostringstream s;
    s << "| case | dt/dt_c | dt [s] | steps | wall [s] | error | order |\n";
    s << "|---|---|---|---|---|---|---|\n";
    for (const CaseResult& r : results)
        for (const RungResult& g : r.rungs)
            s << "| " << r.spec.name << " | " << num(g.fraction) << " | " << num(g.dt) << " | "
              << g.outcome.steps << " | " << num(g.outcome.wall_s, 2) << " | "
              << num(g.outcome.error, 3) << " | " << num(g.order, 3) << " |\n";
    return s.str();
}

std::string cases_csv(const std::vector<CaseResult>& results) {
    std::ostringstream s;
    s << "case,fraction,dt_s,dt_critical_s,steps,wall_s,error,order,tolerance,convergence,"
         "passed\n";
    for (const CaseResult& r : results)
        for (const RungResult& g : r.rungs)
            s << r.spec.name << "," << full(g.fraction) << "," << full(g.dt) << ","
              << full(r.spec.dt_critical) << "," << g.outcome.steps << "," << full(g.outcome.wall_s)
              << "," << full(g.outcome.error) << "," << full(g.order) << ","
              << full(r.spec.tolerance) << "," << convergence_name(r.spec.convergence) << ","
              << (r.passed() ? 1 : 0) << "\n";
    return s.str();
}

std::string cases_notes_markdown(const std::vector<CaseResult>& results) {
    std::ostringstream s;
    for (const CaseResult& r : results) {
        s << "- **" << r.spec.name << "**: " << r.spec.system << ". Reference: " << r.spec.reference
          << ". Error: " << r.spec.measure << ". Tolerance " << num(r.spec.tolerance, 3) << " = "
          << r.spec.tolerance_note << ". dt_c = " << num(r.spec.dt_critical, 4) << " s.";
        if (!r.spec.note.empty()) s << " " << r.spec.note << ".";
        s << "\n";
    }
    return s.str();
}

std::string model_error_markdown(const std::vector<ModelErrorRow>& rows) {
    std::ostringstream s;
    s << "| quantity | N | s_0/L | discrete chain | Euler–Bernoulli | error vs EB | order | "
         "Timoshenko | error vs Timoshenko | order |\n";
    s << "|---|---|---|---|---|---|---|---|---|---|\n";
    for (const ModelErrorRow& r : rows)
        s << "| " << r.quantity << " | " << r.spheres << " | " << num(r.s_0_over_L) << " | "
          << num(r.discrete, 6) << " | " << num(r.euler_bernoulli, 6) << " | " << num(r.error_eb, 3)
          << " | " << num(r.order_eb, 3) << " | " << num(r.timoshenko, 6) << " | "
          << num(r.error_timoshenko, 3) << " | " << num(r.order_timoshenko, 3) << " |\n";
    return s.str();
}

std::string model_error_csv(const std::vector<ModelErrorRow>& rows) {
    std::ostringstream s;
    s << "quantity,spheres,s_0_over_L,discrete,euler_bernoulli,timoshenko,error_eb,"
         "error_timoshenko,order_eb,order_timoshenko\n";
    for (const ModelErrorRow& r : rows)
        s << r.quantity << "," << r.spheres << "," << full(r.s_0_over_L) << "," << full(r.discrete)
          << "," << full(r.euler_bernoulli) << "," << full(r.timoshenko) << "," << full(r.error_eb)
          << "," << full(r.error_timoshenko) << "," << full(r.order_eb) << ","
          << full(r.order_timoshenko) << "\n";
    return s.str();
}

std::string critical_step_markdown(const std::vector<CriticalStepRow>& rows) {
    std::ostringstream s;
    s << "| system | D | estimate dt_c [s] | governing mode | largest stable dt [s] | "
         "estimate / stable | below and within 3x |\n";
    s << "|---|---|---|---|---|---|---|\n";
    for (const CriticalStepRow& r : rows) {
        const bool ok = r.ratio() <= 1.0 && r.ratio() >= 1.0 / 3.0;
        s << "| " << r.system << " | " << num(r.D) << " | " << num(r.dt_estimate, 4) << " | "
          << r.mode << " | " << num(r.dt_stable, 4) << " | " << num(r.ratio(), 3) << " | "
          << (ok ? "yes" : "**no**") << " |\n";
    }
    return s.str();
}

std::string critical_step_csv(const std::vector<CriticalStepRow>& rows) {
    std::ostringstream s;
    s << "system,D,dt_estimate_s,mode,dt_stable_s,ratio\n";
    for (const CriticalStepRow& r : rows)
        s << '"' << r.system << "\"," << full(r.D) << "," << full(r.dt_estimate) << "," << r.mode
          << "," << full(r.dt_stable) << "," << full(r.ratio()) << "\n";
    return s.str();
}

std::string stability_csv(const std::vector<StabilityCell>& cells) {
    std::ostringstream s;
    s << "Y_Pa,r_m,D,mass_ratio,spacing,dt_s,steps,finished,bounded,energy_ratio,bonds_broken,"
         "failure\n";
    for (const StabilityCell& c : cells)
        s << full(c.Y) << "," << full(c.r) << "," << full(c.D) << "," << full(c.mass_ratio) << ",\""
          << spacing_name(c.spacing) << "\"," << full(c.dt) << "," << c.steps << ","
          << (c.finished ? 1 : 0) << "," << (c.bounded ? 1 : 0) << "," << full(c.energy_ratio)
          << "," << c.bonds_broken << ",\"" << c.failure << "\"\n";
    return s.str();
}

std::optional<std::string> plot_work_precision(const std::filesystem::path& csv,
                                               const std::filesystem::path& png) {
    const std::string python = "/usr/bin/python3";
    const std::filesystem::path script = FIBERDEM_VERIFY_PLOT_SCRIPT;
    if (!std::filesystem::exists(python)) return python + " not found";
    if (!std::filesystem::exists(script)) return script.string() + " not found";
    const std::string command = quote_for_shell(python) + " " + quote_for_shell(script) + " " +
                                quote_for_shell(csv.string()) + " " + quote_for_shell(png.string());
    const int status = std::system(command.c_str());
    if (status != 0)
        return "the plot script failed (status " + std::to_string(status) + "): " + command;
    return std::nullopt;
}

}  // namespace fiberdem::app
