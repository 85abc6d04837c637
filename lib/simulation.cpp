#include "lib/simulation.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "lib/parallel.hpp"

namespace fiberdem {

Momentum momentum(const Particles& p) {
    Momentum m;
    for (std::size_t i = 0; i < p.size(); ++i) {
        if (p.fixed[i]) continue;
        const Vec3 mv = p.mass[i] * p.velocity[i];
        m.linear += mv;
        m.angular += p.position[i].cross(mv) + p.inertia[i] * p.angular_velocity[i];
    }
    return m;
}

Simulation::Simulation(Particles& p, std::vector<std::unique_ptr<ForceTerm>> terms, double dt,
                       double energy_floor, Clamps clamps)
    : p_(p),
      terms_(std::move(terms)),
      dt_(dt),
      energy_floor_(energy_floor),
      clamps_(std::move(clamps)) {
    // The clamps' spheres move from the start: the dashpots see their velocities.
    clamps_.place(p_, time_, nullptr);
    // No time passes in the initial evaluation: contact histories must not advance.
    TermEnergy e = evaluate_forces(StepContext{time_, 0.0});
    clamp_power_ = clamps_.power(p_, ft_);
    e.work += clamp_power_;
    energy_.kinetic = kinetic_energy(p_);
    energy_.elastic = e.potential;
    energy_.external = e.external;
    energy_.broken_bonds = e.released;
    energy_.plastic_work = e.plastic;
    dissipation_power_ = e.dissipation;
    work_power_ = e.work;
    initial_total_ = energy_.total();
    initial_internal_ = energy_.kinetic + energy_.elastic;
    initial_external_ = energy_.external;

    // Without walls, clamps or drag the internal energy (kinetic in the centre-of-mass frame +
    // elastic + dissipated) is conserved: a long fall cannot hide energy an unstable step made.
    bool neutral = p_.size() >= 2;
    for (const auto& term : terms_) neutral = neutral && term->centre_of_mass_neutral();
    for (std::size_t i = 0; i < p_.size() && neutral; ++i) neutral = !p_.fixed[i];
    if (neutral) {
        for (const double m : p_.mass) total_mass_ += m;
        momentum_ = fiberdem::momentum(p_).linear;
        initial_internal_cm_ = internal_energy_cm();
    }
    centre_of_mass_check_ = neutral && total_mass_ > 0.0;
}

double Simulation::internal_energy_cm() const {
    return energy_.kinetic - 0.5 * momentum_.squaredNorm() / total_mass_ + energy_.elastic +
           energy_.dissipated;
}

namespace {

using Clock = std::chrono::steady_clock;

double seconds(Clock::time_point from, Clock::time_point to) {
    return std::chrono::duration<double>(to - from).count();
}

}  // namespace

TermEnergy Simulation::evaluate_forces(const StepContext& ctx) {
    // The accumulators start at zero: kick_drift zeroes them once it has used the old forces
    // (which saves a pass over the spheres), and a new size starts from zero.
    if (ft_.force.size() != p_.size()) ft_.reset(p_.size());
    TermEnergy sum;
    for (std::size_t k = 0; k < terms_.size(); ++k) {
        const auto t = profiling_ ? Clock::now() : Clock::time_point{};
        sum += terms_[k]->compute(p_, ft_, ctx);
        if (profiling_) profile_.term_seconds[k] += seconds(t, Clock::now());
    }
    return sum;
}

Simulation::~Simulation() {
    reset_split();
    if (team_choice_ && team_choice_->size() == 1) set_thread_count(most_threads_);
}

void Simulation::choose_team_size() {
    most_threads_ = thread_count();
    team_choice_.emplace(static_cast<std::size_t>(most_threads_));
}

void Simulation::step() {
    const auto start = Clock::now();
    integrator_.kick_drift(p_, ft_, dt_, moved_);
    ++steps_;
    time_ = static_cast<double>(steps_) * dt_;  // no accumulated round-off
    clamps_.place(p_, time_, &moved_);          // the integrator leaves fixed spheres alone
    const auto forces_start = profiling_ ? Clock::now() : Clock::time_point{};
    TermEnergy e = evaluate_forces(StepContext{time_, dt_, &moved_});
    const auto kick_start = profiling_ ? Clock::now() : Clock::time_point{};
    if (!clamps_.empty()) {
        const double power = clamps_.power(p_, ft_);
        clamp_work_ += 0.5 * dt_ * (clamp_power_ + power);
        clamp_power_ = power;
        e.work += power;
    }
    const VelocityVerlet::Motion motion = integrator_.kick(p_, ft_, dt_);
    clamps_.place(p_, time_, nullptr);  // the kick zeroed the fixed spheres' velocities
    book(e, motion);
    check();
    const auto end = Clock::now();
    if (profiling_)
        profile_.integration_seconds += seconds(start, forces_start) + seconds(kick_start, end);
    adapt_threads(seconds(start, end));
}

void Simulation::book(const TermEnergy& e, const VelocityVerlet::Motion& motion) {
    energy_.kinetic = motion.kinetic;
    momentum_ = motion.momentum;
    energy_.elastic = e.potential;
    energy_.external = e.external;
    // A bond that breaks takes its stored energy with it (it is gone, not dissipated).
    energy_.broken_bonds += e.released;
    energy_.plastic_work += e.plastic;
    // Trapezoidal rule on the dissipation power keeps the balance second order.
    energy_.dissipated += 0.5 * dt_ * (dissipation_power_ + e.dissipation);
    dissipation_power_ = e.dissipation;
    energy_.work += 0.5 * dt_ * (work_power_ + e.work);
    work_power_ = e.work;
}

void Simulation::adapt_threads(double step_seconds) {
    const std::size_t n = p_.size();
    most_ranges_ = std::max(most_ranges_, range_count(n));
    if (range_count(n) > 1 && ++steps_since_balance_ >= balance_interval) {
        steps_since_balance_ = 0;
        if (balance_threads(n)) ++profile_.cut_moves;
    }
    if (team_choice_ && n >= default_grain) {  // a step that runs on more than one thread at all
        team_choice_->record(step_seconds);
        if (static_cast<int>(team_choice_->size()) != thread_count())
            set_thread_count(static_cast<int>(team_choice_->size()));
    }
}

Simulation::Profile Simulation::profile() const {
    Profile p = profile_;
    p.thread_wait_seconds = fiberdem::thread_wait_seconds();
    for (std::size_t t = 0; t < p.thread_wait_seconds.size() && t < waits_at_enable_.size(); ++t)
        p.thread_wait_seconds[t] -= waits_at_enable_[t];
    if (p.thread_wait_seconds.size() < 2) p.thread_wait_seconds.clear();
    return p;
}

std::vector<std::size_t> Simulation::thread_spheres() const {
    const std::size_t n = p_.size(), count = most_ranges_;
    if (count < 2) return {};
    std::vector<std::size_t> first(count + 1, n);
    for (std::size_t t = 0; t < count; ++t) first[t] = range_of(n, t, count).begin;
    return first;
}

void Simulation::check() {
    if (divergence_) return;
    const double internal = energy_.kinetic + energy_.elastic;
    if (!std::isfinite(internal) || !std::isfinite(energy_.external)) {
        divergence_ = "the state became non-finite (NaN or inf)";
        return;
    }
    // Kinetic + elastic energy can only come from the initial state, the work of the external
    // field and that of moving walls; energy created beyond that budget means the integration
    // is unstable.
    max_external_work_ = std::max(max_external_work_, initial_external_ - energy_.external);
    max_wall_work_ = std::max(max_wall_work_, std::abs(energy_.work));
    const double budget = initial_internal_ + max_external_work_ + max_wall_work_ + energy_floor_;
    const double created = energy_.total() - initial_total_;
    if (created > budget) {
        std::ostringstream m;
        m.precision(4);
        m << "energy grew by " << created << " J with no work input (budget " << budget
          << " J): the integration is unstable";
        divergence_ = m.str();
        return;
    }
    if (centre_of_mass_check_) {
        // The frame change cancels the kinetic energy of the fall: its round-off, ~1e-16 of
        // the kinetic energy per sphere, must not count (1e-9 leaves a wide margin).
        const double grown = internal_energy_cm() - initial_internal_cm_;
        if (grown > initial_internal_cm_ + energy_floor_ + 1e-9 * energy_.kinetic) {
            std::ostringstream m;
            m.precision(4);
            m << "the internal energy (kinetic in the centre-of-mass frame + elastic + "
                 "dissipated) grew by "
              << grown << " J, more than it was (" << initial_internal_cm_
              << " J): the integration is unstable";
            divergence_ = m.str();
        }
    }
}

namespace {

std::string term_prefix(std::size_t k) { return "term." + std::to_string(k) + "."; }

/// The terms' names, one per line: an archive of another pipeline is refused by it.
std::vector<char> term_names(const std::vector<std::unique_ptr<ForceTerm>>& terms) {
    std::string names;
    for (const auto& t : terms) names += t->name() + "\n";
    return std::vector<char>(names.begin(), names.end());
}

}  // namespace

StateArchive Simulation::export_state() const { return export_state(false); }

StateArchive Simulation::export_state_view() const { return export_state(true); }

StateArchive Simulation::export_state(bool view) const {
    if (divergence_) throw std::logic_error("Simulation::export_state: the run diverged");
    StateArchive a;
    a.put("simulation.terms", term_names(terms_));
    a.put_value<std::uint64_t>("simulation.steps", steps_);
    a.put_value("simulation.time", time_);
    a.put_value("simulation.dt", dt_);
    // The sphere arrays, the largest part: seen in place for a checkpoint written at once.
    const auto put = [&](const std::string& name, const auto& values) {
        if (view)
            a.put_view(name, values);
        else
            a.put(name, values);
    };
    put("particles.position", p_.position);
    put("particles.velocity", p_.velocity);
    put("particles.angular_velocity", p_.angular_velocity);
    put("particles.orientation", p_.orientation);
    put("forces.force", ft_.force);
    put("forces.torque", ft_.torque);
    // The energy balance and the divergence check's references, in one array. A new field of
    // EnergyBalance must join it (and import_state), or a resumed run would lose it.
    static_assert(sizeof(EnergyBalance) == 7 * sizeof(double));
    a.put(
        "simulation.energy",
        std::vector<double>{energy_.kinetic, energy_.elastic, energy_.external, energy_.dissipated,
                            energy_.work, energy_.broken_bonds, dissipation_power_, work_power_,
                            max_wall_work_, initial_total_, initial_internal_, max_external_work_,
                            initial_external_, initial_internal_cm_, energy_.plastic_work});
    a.put_value("simulation.momentum", momentum_);
    if (!clamps_.empty())
        a.put("simulation.clamp_work", std::vector<double>{clamp_work_, clamp_power_});
    for (std::size_t k = 0; k < terms_.size(); ++k)
        if (const TermState* t = terms_[k]->state()) t->export_state(a, term_prefix(k));
    return a;
}

void Simulation::import_state(const StateArchive& in) {
    if (in.get<char>("simulation.terms") != term_names(terms_))
        throw StateError(
            "state array \"simulation.terms\" lists other force terms than this run's");
    if (in.get_value<double>("simulation.dt") != dt_)
        throw StateError("state array \"simulation.dt\" differs from this run's dt");
    const std::size_t n = p_.size();
    steps_ = in.get_value<std::uint64_t>("simulation.steps");
    time_ = static_cast<double>(steps_) * dt_;
    if (in.get_value<double>("simulation.time") != time_)
        throw StateError("state array \"simulation.time\" is not steps x dt");
    p_.position = in.get<Vec3>("particles.position", n);
    p_.velocity = in.get<Vec3>("particles.velocity", n);
    p_.angular_velocity = in.get<Vec3>("particles.angular_velocity", n);
    p_.orientation = in.get<Quat>("particles.orientation", n);
    ft_.force = in.get<Vec3>("forces.force", n);
    ft_.torque = in.get<Vec3>("forces.torque", n);
    const std::vector<double> e = in.get<double>("simulation.energy", 15);
    energy_.kinetic = e[0];
    energy_.elastic = e[1];
    energy_.external = e[2];
    energy_.dissipated = e[3];
    energy_.work = e[4];
    energy_.broken_bonds = e[5];
    dissipation_power_ = e[6];
    work_power_ = e[7];
    max_wall_work_ = e[8];
    initial_total_ = e[9];
    initial_internal_ = e[10];
    max_external_work_ = e[11];
    initial_external_ = e[12];
    initial_internal_cm_ = e[13];
    energy_.plastic_work = e[14];
    momentum_ = in.get_value<Vec3>("simulation.momentum");
    if (!clamps_.empty()) {
        const std::vector<double> w = in.get<double>("simulation.clamp_work", 2);
        clamp_work_ = w[0];
        clamp_power_ = w[1];
    }
    for (std::size_t k = 0; k < terms_.size(); ++k)
        if (TermState* t = terms_[k]->state()) t->import_state(in, term_prefix(k));
    moved_.clear();
    divergence_.reset();
}

std::vector<TimeStepLimit> Simulation::time_step_limits() const {
    std::vector<TimeStepLimit> all;
    for (const auto& term : terms_) {
        auto l = term->time_step_limits(p_);
        all.insert(all.end(), l.begin(), l.end());
    }
    return all;
}

std::optional<TimeStepLimit> governing_limit(const std::vector<TimeStepLimit>& limits) {
    std::optional<TimeStepLimit> best;
    for (const auto& l : limits)
        if (!best || l.dt < best->dt) best = l;
    return best;
}

}  // namespace fiberdem
