#include "lib/simulation.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <functional>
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
                       double energy_floor)
    : p_(p), terms_(std::move(terms)), dt_(dt), energy_floor_(energy_floor) {
    for (const auto& term : terms_)
        if (TeamForceTerm* t = term->team_term()) team_terms_.push_back(t);
    if (team_terms_.size() != terms_.size()) team_terms_.clear();
    for (const auto& term : terms_)
        if (term->watches_drift()) drift_watchers_.push_back(term.get());
    // No time passes in the initial evaluation: contact histories must not advance.
    const TermEnergy e = evaluate_forces(0.0);
    energy_.kinetic = kinetic_energy(p_);
    energy_.elastic = e.potential;
    energy_.external = e.external;
    energy_.broken_bonds = e.released;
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

TermEnergy Simulation::evaluate_forces(double dt) {
    // The accumulators start at zero: kick_drift zeroes them once it has used the old forces
    // (which saves a pass over the spheres), and a new size starts from zero.
    const std::size_t n = p_.size();
    if (ft_.force.size() != n) ft_.reset(n);
    TermEnergy sum;
    const StepContext ctx{time_, dt};
    if (!profiling_) {
        for (auto& term : terms_) sum += term->compute(p_, ft_, ctx);
        return sum;
    }
    auto t = Clock::now();
    for (std::size_t k = 0; k < terms_.size(); ++k) {
        sum += terms_[k]->compute(p_, ft_, ctx);
        const auto now = Clock::now();
        profile_.term_seconds[k] += seconds(t, now);
        t = now;
    }
    return sum;
}

std::function<void(std::size_t, std::size_t, double)> Simulation::start_drift_watch() {
    for (ForceTerm* w : drift_watchers_) w->before_drift(p_);
    return [this](std::size_t begin, std::size_t end, double moved) {
        for (ForceTerm* w : drift_watchers_) w->after_drift(p_, begin, end, moved);
    };
}

TermEnergy Simulation::evaluate_forces_and_kick(VelocityVerlet::Motion& motion, bool drift_next) {
    const std::size_t n = p_.size();
    if (ft_.force.size() != n) ft_.reset(n);
    const StepContext ctx{time_, dt_};
    auto t = profiling_ ? Clock::now() : Clock::time_point{};
    auto lap = [&](double& seconds_of_part) {  // on one thread only
        if (!profiling_) return;
        const auto now = Clock::now();
        seconds_of_part += seconds(t, now);
        t = now;
    };
    std::vector<double>& term_seconds = profile_.term_seconds;
    const std::size_t k_end = team_terms_.size();
    for (std::size_t k = 0; k < k_end; ++k) {
        team_terms_[k]->prepare(p_, ctx);
        lap(term_seconds[k]);
    }
    integrator_.prepare_kick(p_);
    std::function<void(std::size_t, std::size_t, double)> watch;
    if (drift_next) {
        watch = start_drift_watch();
        integrator_.prepare_drift(p_);
    }
    std::vector<double>& waits = profile_.thread_wait_seconds;
    if (profiling_ && waits.size() < static_cast<std::size_t>(thread_count()))
        waits.resize(static_cast<std::size_t>(thread_count()), 0.0);
    // A term that adds forces after the team's barrier (the contacts' terms for later threads'
    // spheres) does so at once, unless it is the last: then each thread kicks the blocks that
    // no other thread reads, and that get no more forces, while it would wait at the barrier
    // for the others (TeamForceTerm::hold_blocks), and the rest after it.
    const auto two_stage = [](const TeamForceTerm* t) {
        return t->reads() == TeamForceTerm::Reads::any_sphere_then_barrier;
    };
    const bool last_two_stage = k_end > 0 && two_stage(team_terms_[k_end - 1]);
    const std::size_t team_size = team_size_for(n);
    bool wait = false;
    if (team_size > 1) {
        held_.assign(block_count(n), 0);
        for (const TeamForceTerm* term : team_terms_) term->hold_blocks(team_size, held_);
        wait = last_two_stage || std::find(held_.begin(), held_.end(), 1) != held_.end();
    }
    if (work_.size() < team_size) work_.resize(team_size);
    const auto team_start = team_choice_ ? Clock::now() : Clock::time_point{};
    run_team(n, [&](const Team& shared) {
        Team team = shared;
        ThreadWork& work = work_[team.index];
        const auto start = team.size > 1 ? Clock::now() : Clock::time_point{};
        const double waited_before = work.waited;
        if (team.size > 1) team.waited = &work.waited;
        const auto kick = [&](BlockFilter filter) {
            if (drift_next)
                integrator_.kick_then_drift_team(p_, ft_, dt_, team, watch, filter);
            else
                integrator_.kick_team(p_, ft_, dt_, team, filter);
        };
        for (std::size_t k = 0; k < k_end; ++k) {
            TeamForceTerm* term = team_terms_[k];
            term->compute_team(p_, ft_, ctx, team);
            if (team.size > 1 && two_stage(term) && k + 1 < k_end) {
                team.barrier();
                term->after_barrier(p_, ft_, ctx, team);
            }
            if (team.index == 0) lap(term_seconds[k]);
        }
        if (team.size == 1) {
            kick(BlockFilter{});
        } else {
            // Every term writes only this thread's spheres: their forces are complete once
            // this thread's terms are done, except in the held blocks. The others need nothing
            // more from this thread before the barrier: it arrives first, so that its kicks do
            // not keep them waiting.
            if (wait) team.arrive();
            kick(BlockFilter{held_.data(), 0});
            if (team.index == 0) lap(profile_.integration_seconds);
            if (wait) team.wait();
            if (last_two_stage) {
                team_terms_[k_end - 1]->after_barrier(p_, ft_, ctx, team);
                if (team.index == 0) lap(term_seconds[k_end - 1]);
            }
            kick(BlockFilter{held_.data(), 1});
        }
        if (team.size > 1)
            work.busy += seconds(start, Clock::now()) - (work.waited - waited_before);
        if (profiling_ && team.size > 1) {
            team.barrier();  // the wait for the last thread to finish counts as the team's too
            waits[team.index] += work.waited - waited_before;
        }
        if (team.index == 0) lap(profile_.integration_seconds);
    });
    if (team_choice_ && n >= default_grain) {  // a loop that runs on a team at all
        team_choice_->record(seconds(team_start, Clock::now()));
        if (static_cast<int>(team_choice_->size()) != thread_count())
            set_thread_count(static_cast<int>(team_choice_->size()));
    }
    if (team_size > 1 && ++steps_since_balance_ == balance_interval) balance(n, team_size);
    TermEnergy sum;
    for (std::size_t k = 0; k < k_end; ++k) {
        sum += team_terms_[k]->finish();
        lap(term_seconds[k]);
    }
    motion = integrator_.kick_total();
    lap(profile_.integration_seconds);
    return sum;
}

Simulation::~Simulation() {
    set_team_cut(0, {});
    if (team_choice_ && team_choice_->size() == 1) set_thread_count(most_threads_);
}

void Simulation::choose_team_size() {
    most_threads_ = thread_count();
    team_choice_.emplace(static_cast<std::size_t>(most_threads_));
}

void Simulation::balance(std::size_t n, std::size_t team) {
    steps_since_balance_ = 0;
    const std::size_t blocks = block_count(n);
    if (cut_.size() != team + 1 || cut_.back() != blocks) {
        cut_.assign(team + 1, 0);
        for (std::size_t t = 0; t < team; ++t) cut_[t + 1] = team_blocks(blocks, t, team).second;
    }
    std::vector<double> busy(team);
    for (std::size_t t = 0; t < team; ++t) busy[t] = work_[t].busy;
    std::vector<std::size_t> cut = balanced_cut(cut_, busy);
    for (ThreadWork& w : work_) w.busy = 0.0;
    if (cut != cut_) ++profile_.cut_moves;
    cut_ = std::move(cut);
    set_team_cut(blocks, cut_);
}

std::vector<std::size_t> Simulation::thread_spheres() const {
    const std::size_t team = work_.size(), n = p_.size();  // work_: one per thread of the team
    if (team < 2) return {};
    std::vector<std::size_t> first(team + 1, n);
    for (std::size_t t = 0; t < team; ++t) first[t] = team_range(n, t, team).first;
    return first;
}

void Simulation::step(bool then_step) {
    const auto t0 = profiling_ ? Clock::now() : Clock::time_point{};
    if (drifted_)
        drifted_ = false;  // the last step's team did it
    else
        integrator_.kick_drift(p_, ft_, dt_, start_drift_watch());
    ++steps_;
    time_ = static_cast<double>(steps_) * dt_;  // no accumulated round-off
    if (profiling_) profile_.integration_seconds += seconds(t0, Clock::now());
    TermEnergy e;
    VelocityVerlet::Motion motion;
    if (!team_terms_.empty()) {
        // One thread team for all the terms and the kick (and the next step's drift).
        e = evaluate_forces_and_kick(motion, then_step);
        drifted_ = then_step;
    } else {
        e = evaluate_forces(dt_);
        const auto t2 = profiling_ ? Clock::now() : Clock::time_point{};
        motion = integrator_.kick(p_, ft_, dt_);
        if (profiling_) profile_.integration_seconds += seconds(t2, Clock::now());
    }
    energy_.kinetic = motion.kinetic;
    momentum_ = motion.momentum;
    energy_.elastic = e.potential;
    energy_.external = e.external;
    // A bond that breaks takes its stored energy with it (it is gone, not dissipated).
    energy_.broken_bonds += e.released;
    // Trapezoidal rule on the dissipation power keeps the balance second order.
    energy_.dissipated += 0.5 * dt_ * (dissipation_power_ + e.dissipation);
    dissipation_power_ = e.dissipation;
    energy_.work += 0.5 * dt_ * (work_power_ + e.work);
    work_power_ = e.work;
    check();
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

StateArchive Simulation::export_state() const {
    if (!state_complete())
        throw std::logic_error(
            "Simulation::export_state: the state is not complete (the next step's drift has run, "
            "or the run diverged)");
    StateArchive a;
    a.put("simulation.terms", term_names(terms_));
    a.put_value<std::uint64_t>("simulation.steps", steps_);
    a.put_value("simulation.time", time_);
    a.put_value("simulation.dt", dt_);
    a.put("particles.position", p_.position);
    a.put("particles.velocity", p_.velocity);
    a.put("particles.angular_velocity", p_.angular_velocity);
    a.put("particles.orientation", p_.orientation);
    a.put("forces.force", ft_.force);
    a.put("forces.torque", ft_.torque);
    // The energy balance and the divergence check's references, in one array. A new field of
    // EnergyBalance must join it (and import_state), or a resumed run would lose it.
    static_assert(sizeof(EnergyBalance) == 6 * sizeof(double));
    a.put("simulation.energy",
          std::vector<double>{
              energy_.kinetic, energy_.elastic, energy_.external, energy_.dissipated, energy_.work,
              energy_.broken_bonds, dissipation_power_, work_power_, max_wall_work_, initial_total_,
              initial_internal_, max_external_work_, initial_external_, initial_internal_cm_});
    a.put_value("simulation.momentum", momentum_);
    for (std::size_t k = 0; k < terms_.size(); ++k) terms_[k]->export_state(a, term_prefix(k));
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
    const std::vector<double> e = in.get<double>("simulation.energy", 14);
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
    momentum_ = in.get_value<Vec3>("simulation.momentum");
    for (std::size_t k = 0; k < terms_.size(); ++k) terms_[k]->import_state(in, term_prefix(k));
    drifted_ = false;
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
