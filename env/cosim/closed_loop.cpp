#include "env/cosim/closed_loop.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "env/cosim/sampler.hpp"
#include "tlm/system/accelerator_report.hpp"
#include "tlm/system/step_payload.hpp"

namespace mrca::cosim {

using sc_core::sc_time;

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();
// Skin of the separation pair list: all pairs are looked at again once a
// robot has moved 0.25 m, about every 0.6 s at top speed.
constexpr double kSeparationSkin_m = 0.5;
}  // namespace

SoftwarePolicyParams software_params(const LoopConfig& config) {
    SoftwarePolicyParams p;
    p.period_s = config.scenario.control_period_s;
    p.radius_m = world::RobotModel{}.circumradius_m();
    p.v_max_m_s = config.params.planner.v_max.to_real();
    p.gain_per_s = config.params.planner.gain_q8_8 / 256.0;
    p.tolerance_m = config.params.target_tolerance.to_real();
    p.symmetry = config.orca_symmetry;
    p.noise_seed = config.scenario.seed.value_or(0);
    return p;
}

RobotWorld::RobotWorld(const sc_core::sc_module_name& name, const LoopConfig& config,
                       const system::Accelerator* accelerator, system::TraceRecorder* trace)
    : sc_module(name),
      cfg_(config),
      accelerator_(accelerator),
      trace_(trace),
      n_(config.scenario.robots.size()),
      separation_pairs_(kSeparationSkin_m) {
    const scenario::Scenario& s = cfg_.scenario;
    if (n_ == 0) throw std::invalid_argument("the scenario has no robots");
    if (cfg_.software_policy.empty() && cfg_.golden_accelerator) {
        result_.golden_accelerator = true;  // answers in answer_in_golden(), no port
    } else if (cfg_.software_policy.empty()) {
        if (accelerator_ == nullptr) throw std::invalid_argument("no accelerator and no software policy");
        if (accelerator_->robots() != n_)
            throw std::invalid_argument("the accelerator was elaborated for " + std::to_string(accelerator_->robots()) +
                                        " robots, the scenario has " + std::to_string(n_));
        port_ = std::make_unique<protocol::TimedInitiator>("port");
        port_->set_errors_are_fatal(false);  // a failed step is counted, its commands are not applied
    } else {
        policy_ = make_software_policy(cfg_.software_policy, software_params(cfg_), n_);
        result_.software_policy = true;
    }

    world_ = world::make_physics(cfg_.world, scenario::kPhysicsStep_s, s.wheel_controller);
    top_speed_ = world_->robot().top_speed_m_s();
    holds_velocity_ = world_->holds_velocity_between_commands() || cfg_.zero_acceleration;
    period_s_ = s.control_period_s;
    steps_per_period_ = scenario::physics_steps_per_period(s);
    periods_ = scenario::control_steps(s);
    if (steps_per_period_ < 1 || periods_ < 1) throw std::invalid_argument("control period or duration too short");

    result_.tolerance_m = cfg_.tolerance_m ? *cfg_.tolerance_m : cfg_.params.target_tolerance.to_real();
    result_.stopped_tolerance_m = result_.tolerance_m * cfg_.stopped_factor;
    {
        const double far = 1.001 * std::max(result_.tolerance_m, result_.stopped_tolerance_m) + 1e-9;
        far2_ = far * far;
    }

    track_.assign(n_, RobotTrack{});
    result_.robots.resize(n_);
    result_.min_separation_m = kInf;

    for (std::size_t i = 0; i < n_; ++i) {
        const scenario::RobotSpec& r = s.robots[i];
        const double h = scenario::initial_heading_rad(r);
        double speed = 0.0;
        if (r.velocity) speed = r.velocity->x() * std::cos(h) + r.velocity->y() * std::sin(h);
        const int id = world_->add_robot(r.start.x(), r.start.y(), h, speed);
        world_->add_marker(r.target.x(), r.target.y(), id);
        // Until the first command arrives the robot keeps what it was doing.
        if (r.velocity) {
            track_[i].cmd_vx = r.velocity->x();
            track_[i].cmd_vy = r.velocity->y();
        }
        const world::RobotPose p = world_->pose(id);
        track_[i].prev_vx = p.vx;
        track_[i].prev_vy = p.vy;
        track_[i].last_x = p.x;
        track_[i].last_y = p.y;
        RobotResult& rr = result_.robots[i];
        rr.index = static_cast<int>(i);
        rr.id = r.id;
        rr.start_x = r.start.x();
        rr.start_y = r.start.y();
        rr.target_x = r.target.x();
        rr.target_y = r.target.y();
        rr.straight_line_m = (r.target - r.start).norm();
    }
    // Separation at t = 0 counts too.
    after_step();
    if (trace_ != nullptr && (cfg_.trace_steps == 0 || policy_ || cfg_.golden_accelerator)) trace_->set_enabled(false);
    if (accelerator_ != nullptr) accelerator_steps_before_ = accelerator_->control().steps().size();

    SC_HAS_PROCESS(RobotWorld);
    SC_THREAD(physics);
    if (port_) SC_THREAD(port_thread);
}

RobotWorld::~RobotWorld() = default;

void RobotWorld::physics() {
    const sc_time dt(scenario::kPhysicsStep_s, sc_core::SC_SEC);
    for (int64_t step = 0;; ++step) {
        // A response that arrived strictly before now takes effect from this step.
        if (inbox_full_ && inbox_time_ < sc_core::sc_time_stamp()) {
            install(inbox_);
            inbox_full_ = false;
        }
        if (step % steps_per_period_ == 0) {
            const int64_t period = step / steps_per_period_;
            const bool end = period >= periods_ || everyone_home();
            sample(period, end);
            if (end) {
                result_.stopped_early = period < periods_;
                finish();
                sc_core::sc_stop();
                return;
            }
        }
        for (std::size_t i = 0; i < n_; ++i) {
            const world::DriveResult d = world_->drive(static_cast<int>(i), track_[i].cmd_vx, track_[i].cmd_vy);
            result_.wheel_clipped_updates += d.clipped;
            result_.motor_clips += d.motor_clip;
        }
        world_->step();
        after_step();
        wait(dt);
    }
}

void RobotWorld::sample(int64_t period, bool end) {
    const double t = world_->time();
    const std::size_t base = result_.rows.size();
    const bool send = !in_flight_;
    std::vector<golden::RobotState> states(n_);
    std::vector<PolicyInput> inputs(policy_ ? n_ : 0);
    for (std::size_t i = 0; i < n_; ++i) {
        const scenario::RobotSpec& spec = cfg_.scenario.robots[i];
        const world::RobotPose p = world_->pose(static_cast<int>(i));
        PhysicalState ps;
        ps.x = p.x;
        ps.y = p.y;
        ps.vx = p.vx;
        ps.vy = p.vy;
        if (spec.accel) {
            ps.ax = spec.accel->x();
            ps.ay = spec.accel->y();
        } else if (period > 0 && !holds_velocity_) {
            ps.ax = finite_difference(p.vx, track_[i].prev_vx, period_s_);
            ps.ay = finite_difference(p.vy, track_[i].prev_vy, period_s_);
        }
        track_[i].prev_vx = p.vx;
        track_[i].prev_vy = p.vy;
        ps.tx = spec.target.x();
        ps.ty = spec.target.y();

        TrajectoryRow row;
        row.t_s = t;
        row.index = static_cast<int>(i);
        row.id = spec.id;
        row.x = p.x;
        row.y = p.y;
        row.heading_rad = p.heading_rad;
        row.vx = p.vx;
        row.vy = p.vy;
        row.ax = ps.ax;
        row.ay = ps.ay;
        if (send && !end) {
            row.sent = true;
            if (policy_) {
                inputs[i] = PolicyInput{ps.x, ps.y, ps.vx, ps.vy, ps.tx, ps.ty};
            } else {
                row.q = quantise(ps, track_[i].free_steps, &result_.quantisation_saturations);
                row.quantised = true;
                states[i] = row.q;
            }
        }
        result_.rows.push_back(row);
    }
    const bool sent = n_ > 0 && result_.rows[base].sent;
    if (sent && policy_) {
        ++result_.steps_sent;
        answer_in_software(base, inputs);
    } else if (sent && result_.golden_accelerator) {
        ++result_.steps_sent;
        answer_in_golden(base, states);
    } else if (sent) {
        request_ = system::pack_states(states);
        request_rows_ = base;
        request_deadline_ = sc_core::sc_time_stamp() + sc_time(period_s_, sc_core::SC_SEC);
        in_flight_ = true;
        request_pending_ = true;
        ++result_.steps_sent;
        go_.notify(sc_core::SC_ZERO_TIME);
    } else if (!send && !end) {
        ++result_.skipped_periods;
    }
    if (cfg_.progress) {
        LoopProgress pr;
        pr.t_s = t;
        pr.duration_s = cfg_.scenario.duration_s;
        pr.robots = n_;
        pr.arrived = static_cast<std::size_t>(
            std::count_if(track_.begin(), track_.end(), [](const RobotTrack& k) { return k.arrived_now; }));
        pr.steps = result_.steps_answered;
        cfg_.progress(pr);
    }
}

// The software policy answers at the sample instant (latency 0): the
// physics installs the answer like an accelerator response with that time
// stamp, from the next 1 ms step on, which is when the default
// architecture's answers (well under 1 ms) take effect too.
void RobotWorld::answer_in_software(std::size_t base, const std::vector<PolicyInput>& in) {
    std::vector<PolicyOutput> out;
    policy_->step(in, out);
    const double now = sc_core::sc_time_stamp().to_seconds();
    std::vector<Command> commands(n_);
    for (std::size_t i = 0; i < n_; ++i) {
        TrajectoryRow& row = result_.rows[base + i];
        row.answered = true;
        row.answered_s = now;
        row.cmd_vx = out[i].vx;
        row.cmd_vy = out[i].vy;
        row.command.reached = out[i].reached;
        row.command.avoided = out[i].avoided;
        commands[i] = Command{out[i].vx, out[i].vy, out[i].reached, 0};
    }
    deliver_now(base, std::move(commands));
}

// An answer at the sample instant (software policy, golden model): the
// physics installs it from the next 1 ms step.
void RobotWorld::deliver_now(std::size_t base, std::vector<Command> commands) {
    ++result_.steps_answered;
    result_.response_s.push_back(0.0);
    inbox_ = std::move(commands);
    inbox_rows_ = base;
    inbox_time_ = sc_core::sc_time_stamp();
    inbox_full_ = true;
}

// The golden model answers at the sample instant, installed from the next
// 1 ms step as a software policy's answer is: where the timed accelerator's
// answer also comes within that step, the motion is the same (a test).
void RobotWorld::answer_in_golden(std::size_t base, const std::vector<golden::RobotState>& states) {
    const golden::StepResult step = golden::accelerator_step(states, cfg_.params);
    add_counters(step.counters);
    deliver_now(base, record_commands(base, step.commands, sc_core::sc_time_stamp().to_seconds()));
}

// The accelerator's commands (timed or golden) into the step's rows, and as
// the physics applies them.
std::vector<RobotWorld::Command> RobotWorld::record_commands(std::size_t base,
                                                             const std::vector<golden::RobotCommand>& commands,
                                                             double answered_s) {
    std::vector<Command> applied(commands.size());
    for (std::size_t i = 0; i < commands.size(); ++i) {
        const golden::RobotCommand& c = commands[i];
        applied[i] = Command{c.vx.to_real(), c.vy.to_real(), c.reached, c.free_steps};
    }
    for (std::size_t i = 0; i < n_ && i < commands.size() && base + i < result_.rows.size(); ++i) {
        TrajectoryRow& row = result_.rows[base + i];
        row.answered = true;
        row.answered_s = answered_s;
        row.command = commands[i];
        row.cmd_vx = applied[i].vx;
        row.cmd_vy = applied[i].vy;
    }
    return applied;
}

void RobotWorld::add_counters(const golden::StepCounters& k) {
    golden::StepCounters& sum = result_.counters;
    sum.iterations += k.iterations;
    sum.fallbacks += k.fallbacks;
    sum.overflows += k.overflows;
    sum.reached += k.reached;
    sum.avoided += k.avoided;
    sum.um_ops += k.um_ops;
    sum.cd_ops += k.cd_ops;
    sum.vs_ops += k.vs_ops;
    sum.cordic_ops += k.cordic_ops;
}

void RobotWorld::port_thread() {
    protocol::TimedInitiator& port = *port_;
    const system::Accelerator& accelerator = *accelerator_;
    for (;;) {
        while (!request_pending_) wait(go_);  // a request may predate this thread's first wait
        request_pending_ = false;
        const sc_time issued = sc_core::sc_time_stamp();
        const std::size_t rows = request_rows_;
        const sc_time deadline = request_deadline_;
        const uint64_t errors = port.stats().errors;
        const std::vector<uint8_t> response = port.transport(request_, n_ * system::kCommandBytes, 0);
        const sc_time answered = sc_core::sc_time_stamp();
        in_flight_ = false;
        const auto& steps = accelerator.control().steps();
        if (port.stats().errors != errors || steps.size() <= accelerator_steps_before_ || !steps.back().completed) {
            ++result_.failed_steps;  // watchdog or a refused step: keep the previous commands
            continue;
        }
        accelerator_steps_before_ = steps.size();
        const system::StepRecord& rec = steps.back();
        ++result_.steps_answered;
        result_.latency_cycles.push_back(rec.latency_cycles);
        result_.response_s.push_back((answered - issued).to_seconds());
        add_counters(rec.counters);
        if (answered >= deadline) ++result_.deadline_misses;
        inbox_ = record_commands(rows, system::unpack_commands(response.data(), response.size()),
                                 answered.to_seconds());
        inbox_rows_ = rows;
        inbox_time_ = answered;
        inbox_full_ = true;
        if (trace_ != nullptr && trace_->enabled() &&
            (result_.steps_answered >= cfg_.trace_steps ||
             (cfg_.trace_max_events != 0 && trace_->size() >= cfg_.trace_max_events))) {
            trace_->set_enabled(false);
            traced_steps_ = result_.steps_answered;
        }
    }
}

void RobotWorld::install(const std::vector<Command>& commands) {
    for (std::size_t i = 0; i < n_; ++i) {
        const Command& c = commands[i];
        track_[i].applied_reached = c.reached;
        track_[i].have_command = true;
        track_[i].cmd_vx = c.vx;
        track_[i].cmd_vy = c.vy;
        track_[i].free_steps = c.free_steps;
        if (std::hypot(track_[i].cmd_vx, track_[i].cmd_vy) > top_speed_) ++result_.wheel_clips;
    }
}

void RobotWorld::after_step() {
    const double t = world_->time();
    std::vector<double>& xs = xs_;
    std::vector<double>& ys = ys_;
    xs.resize(n_);
    ys.resize(n_);
    for (std::size_t i = 0; i < n_; ++i) {
        const world::RobotPose p = world_->pose(static_cast<int>(i));
        xs[i] = p.x;
        ys[i] = p.y;
        RobotResult& r = result_.robots[i];
        // hypot(0, 0) is 0: a robot standing still adds nothing (and costs nothing).
        if (p.x != track_[i].last_x || p.y != track_[i].last_y)
            r.path_length_m += std::hypot(p.x - track_[i].last_x, p.y - track_[i].last_y);
        track_[i].last_x = p.x;
        track_[i].last_y = p.y;
        const bool stopped = track_[i].have_command && track_[i].applied_reached;
        // A robot clearly outside both tolerances (squared distance, with a
        // margin far above hypot's rounding) needs no exact distance.
        const double tx = r.target_x - p.x, ty = r.target_y - p.y;
        if (tx * tx + ty * ty > far2_) {
            track_[i].arrived_now = false;
        } else {
            const double d = std::hypot(tx, ty);
            track_[i].arrived_now = d <= result_.tolerance_m || (stopped && d <= result_.stopped_tolerance_m);
        }
        if (track_[i].arrived_now && !r.arrival_s) r.arrival_s = t;
        if (!world_->on_floor(static_cast<int>(i))) r.left_floor = true;
    }
    // A pair farther apart than both robots' nearest distance so far changes
    // nothing, so after t = 0 only the pairs the list keeps are measured; in
    // the same (lexicographic) order as all pairs, so the first pair to reach
    // the minimum is the same.
    auto measure = [&](std::size_t i, std::size_t j) {
        const double dx = xs[i] - xs[j], dy = ys[i] - ys[j];
        const double d2 = dx * dx + dy * dy;
        if (d2 < track_[i].min_d2) track_[i].min_d2 = d2;
        if (d2 < track_[j].min_d2) track_[j].min_d2 = d2;
        if (d2 < result_.min_separation_m) {  // holds d^2 until finish()
            result_.min_separation_m = d2;
            result_.min_separation_a = static_cast<int>(i);
            result_.min_separation_b = static_cast<int>(j);
            result_.min_separation_s = t;
        }
    };
    if (!separation_started_) {
        for (std::size_t i = 0; i < n_; ++i)
            for (std::size_t j = i + 1; j < n_; ++j) measure(i, j);
        separation_started_ = true;
    } else if (n_ >= 2) {
        reach_.resize(n_);
        for (std::size_t i = 0; i < n_; ++i) reach_[i] = std::sqrt(track_[i].min_d2);
        if (separation_pairs_.refresh(xs, ys, reach_)) ++result_.separation_rebuilds;
        for (const auto& [i, j] : separation_pairs_.pairs()) measure(static_cast<std::size_t>(i), static_cast<std::size_t>(j));
    }
    const world::ContactLog& log = world_->contacts();
    while (result_.contacts.size() < log.events.size()) {
        const world::ContactEvent& e = log.events[result_.contacts.size()];
        ContactRecord c;
        c.event = e;
        const auto a = static_cast<std::size_t>(e.robot_a), b = static_cast<std::size_t>(e.robot_b);
        c.x = 0.5 * (xs[a] + xs[b]);
        c.y = 0.5 * (ys[a] + ys[b]);
        result_.contacts.push_back(c);
    }
}

bool RobotWorld::everyone_home() const {
    if (in_flight_) return false;
    for (std::size_t i = 0; i < n_; ++i)
        if (!track_[i].arrived_now || !track_[i].have_command || !track_[i].applied_reached) return false;
    return true;
}

void RobotWorld::finish() {
    result_.end_s = world_->time();
    result_.physics_steps = world_->steps();
    result_.in_flight_at_end = in_flight_;
    result_.min_separation_m = std::sqrt(result_.min_separation_m);
    const world::ContactLog& log = world_->contacts();
    for (std::size_t k = 0; k < result_.contacts.size(); ++k) result_.contacts[k].event = log.events[k];
    result_.robot_contact_joints = log.robot_contact_joints;
    result_.contact_max_depth_m = log.max_depth_m;
    for (std::size_t i = 0; i < n_; ++i) {
        const world::RobotPose p = world_->pose(static_cast<int>(i));
        RobotResult& r = result_.robots[i];
        r.final_x = p.x;
        r.final_y = p.y;
        r.final_heading_rad = p.heading_rad;
        r.final_distance_m = std::hypot(r.target_x - p.x, r.target_y - p.y);
        r.reached = track_[i].arrived_now;
        r.left_after_arrival = r.arrival_s.has_value() && !r.reached;
        r.min_separation_m = std::sqrt(track_[i].min_d2);
    }
    if (accelerator_ != nullptr) {
        result_.watchdog_trips = accelerator_->control().watchdog_trips();
        // Still recording at the end: every step answered so far; stopped:
        // the steps answered then (at most trace_steps).
        result_.trace_steps_recorded =
            trace_ == nullptr ? 0
            : trace_->enabled()
                ? static_cast<std::size_t>(std::min<uint64_t>(result_.steps_answered, cfg_.trace_steps))
                : static_cast<std::size_t>(traced_steps_);
        result_.accelerator_report = system::latency_report(*accelerator_);
    }
    finished_ = true;
}

LoopResult run_closed_loop(const LoopConfig& config, system::TraceRecorder* trace) {
    const std::size_t n = config.scenario.robots.size();
    std::unique_ptr<system::Accelerator> accelerator;
    if (config.software_policy.empty() && !config.golden_accelerator)
        accelerator = std::make_unique<system::Accelerator>("accelerator", n, config.params, config.arch, trace,
                                                            config.units);
    RobotWorld world("world", config, accelerator.get(), trace);
    if (accelerator) world.port()->socket.bind(accelerator->socket());
    sc_core::sc_start();
    if (!world.finished()) throw std::runtime_error("the simulation stopped before the end of the run");
    LoopResult r = std::move(world.result());
    r.impl = accelerator ? accelerator->impl_summary() : nlohmann::ordered_json(nullptr);
    return r;
}

}  // namespace mrca::cosim
