#include "env/cosim/closed_loop.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "env/cosim/sampler.hpp"
#include "tlm/system/step_payload.hpp"

namespace mrca::cosim {

using sc_core::sc_time;

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();
}  // namespace

RobotWorld::RobotWorld(const sc_core::sc_module_name& name, const LoopConfig& config,
                       const system::Accelerator& accelerator, system::TraceRecorder* trace)
    : sc_module(name),
      port("port"),
      cfg_(config),
      accelerator_(accelerator),
      trace_(trace),
      n_(config.scenario.robots.size()) {
    const scenario::Scenario& s = cfg_.scenario;
    if (n_ == 0) throw std::invalid_argument("the scenario has no robots");
    if (accelerator_.robots() != n_)
        throw std::invalid_argument("the accelerator was elaborated for " + std::to_string(accelerator_.robots()) +
                                    " robots, the scenario has " + std::to_string(n_));
    port.set_errors_are_fatal(false);  // a failed step is counted, its commands are not applied

    world::WorldParams wp;
    wp.step_s = scenario::kPhysicsStep_s;
    world_ = std::make_unique<world::World>(wp);
    top_speed_ = wp.robot.top_speed_m_s();
    period_s_ = s.control_period_s;
    steps_per_period_ = scenario::physics_steps_per_period(s);
    periods_ = scenario::control_steps(s);
    if (steps_per_period_ < 1 || periods_ < 1) throw std::invalid_argument("control period or duration too short");

    result_.tolerance_m = cfg_.tolerance_m ? *cfg_.tolerance_m : cfg_.params.target_tolerance.to_real();
    result_.stopped_tolerance_m = result_.tolerance_m * cfg_.stopped_factor;

    applied_.assign(n_, golden::RobotCommand{});
    have_command_.assign(n_, false);
    cmd_vx_.assign(n_, 0.0);
    cmd_vy_.assign(n_, 0.0);
    free_steps_.assign(n_, 0);
    prev_vx_.assign(n_, 0.0);
    prev_vy_.assign(n_, 0.0);
    last_x_.assign(n_, 0.0);
    last_y_.assign(n_, 0.0);
    min_d2_.assign(n_, kInf);
    arrived_now_.assign(n_, false);
    result_.robots.resize(n_);
    result_.min_separation_m = kInf;

    for (std::size_t i = 0; i < n_; ++i) {
        const scenario::RobotSpec& r = s.robots[i];
        const double h = scenario::initial_heading_rad(r);
        double speed = 0.0;
        if (r.velocity) speed = r.velocity->x() * std::cos(h) + r.velocity->y() * std::sin(h);
        const int id = world_->add_robot(r.start.x(), r.start.y(), h, speed);
        world_->add_marker(r.target.x(), r.target.y(), id);
        wheels_.push_back(control::make_wheel_controller(s.wheel_controller, wp.robot));
        // Until the first command arrives the robot keeps what it was doing.
        if (r.velocity) {
            cmd_vx_[i] = r.velocity->x();
            cmd_vy_[i] = r.velocity->y();
        }
        const world::RobotPose p = world_->pose(id);
        prev_vx_[i] = p.vx;
        prev_vy_[i] = p.vy;
        last_x_[i] = p.x;
        last_y_[i] = p.y;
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
    if (trace_ != nullptr && cfg_.trace_steps == 0) trace_->set_enabled(false);
    accelerator_steps_before_ = accelerator_.control().steps().size();

    SC_HAS_PROCESS(RobotWorld);
    SC_THREAD(physics);
    SC_THREAD(port_thread);
}

RobotWorld::~RobotWorld() = default;

void RobotWorld::physics() {
    const sc_time dt(scenario::kPhysicsStep_s, sc_core::SC_SEC);
    for (int64_t step = 0;; ++step) {
        // A response that arrived strictly before now takes effect from this step.
        if (inbox_full_ && inbox_time_ < sc_core::sc_time_stamp()) {
            install(inbox_, inbox_rows_);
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
            const world::RobotPose p = world_->pose(static_cast<int>(i));
            const control::WheelCommand w = wheels_[i]->update(Eigen::Vector2d(cmd_vx_[i], cmd_vy_[i]), p.heading_rad);
            result_.wheel_clipped_updates += w.clipped;
            result_.motor_clips += world_->set_wheel_speeds(static_cast<int>(i), w.left_rad_s, w.right_rad_s);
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
        } else if (period > 0) {
            ps.ax = finite_difference(p.vx, prev_vx_[i], period_s_);
            ps.ay = finite_difference(p.vy, prev_vy_[i], period_s_);
        }
        prev_vx_[i] = p.vx;
        prev_vy_[i] = p.vy;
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
            row.q = quantise(ps, free_steps_[i], &result_.quantisation_saturations);
            states[i] = row.q;
        }
        result_.rows.push_back(row);
    }
    const bool sent = n_ > 0 && result_.rows[base].sent;
    if (sent) {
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
        pr.arrived = static_cast<std::size_t>(std::count(arrived_now_.begin(), arrived_now_.end(), true));
        pr.steps = result_.steps_answered;
        cfg_.progress(pr);
    }
}

void RobotWorld::port_thread() {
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
        const auto& steps = accelerator_.control().steps();
        if (port.stats().errors != errors || steps.size() <= accelerator_steps_before_ || !steps.back().completed) {
            ++result_.failed_steps;  // watchdog or a refused step: keep the previous commands
            continue;
        }
        accelerator_steps_before_ = steps.size();
        const system::StepRecord& rec = steps.back();
        ++result_.steps_answered;
        result_.latency_cycles.push_back(rec.latency_cycles);
        result_.response_s.push_back((answered - issued).to_seconds());
        const golden::StepCounters& k = rec.counters;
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
        if (answered >= deadline) ++result_.deadline_misses;
        const std::vector<golden::RobotCommand> commands =
            system::unpack_commands(response.data(), response.size());
        for (std::size_t i = 0; i < n_ && rows + i < result_.rows.size(); ++i) {
            TrajectoryRow& row = result_.rows[rows + i];
            row.answered = true;
            row.answered_s = answered.to_seconds();
            row.command = commands[i];
        }
        inbox_ = commands;
        inbox_rows_ = rows;
        inbox_time_ = answered;
        inbox_full_ = true;
        if (trace_ != nullptr && result_.steps_answered >= cfg_.trace_steps) trace_->set_enabled(false);
    }
}

void RobotWorld::install(const std::vector<golden::RobotCommand>& commands, std::size_t /*row_base*/) {
    for (std::size_t i = 0; i < n_; ++i) {
        const golden::RobotCommand& c = commands[i];
        applied_[i] = c;
        have_command_[i] = true;
        cmd_vx_[i] = c.vx.to_real();
        cmd_vy_[i] = c.vy.to_real();
        free_steps_[i] = c.free_steps;
        if (std::hypot(cmd_vx_[i], cmd_vy_[i]) > top_speed_) ++result_.wheel_clips;
    }
}

void RobotWorld::after_step() {
    const double t = world_->time();
    std::vector<double> xs(n_), ys(n_);
    for (std::size_t i = 0; i < n_; ++i) {
        const world::RobotPose p = world_->pose(static_cast<int>(i));
        xs[i] = p.x;
        ys[i] = p.y;
        RobotResult& r = result_.robots[i];
        r.path_length_m += std::hypot(p.x - last_x_[i], p.y - last_y_[i]);
        last_x_[i] = p.x;
        last_y_[i] = p.y;
        const double d = std::hypot(r.target_x - p.x, r.target_y - p.y);
        const bool stopped = have_command_[i] && applied_[i].reached;
        arrived_now_[i] = d <= result_.tolerance_m || (stopped && d <= result_.stopped_tolerance_m);
        if (arrived_now_[i] && !r.arrival_s) r.arrival_s = t;
        if (!world_->on_floor(static_cast<int>(i))) r.left_floor = true;
    }
    for (std::size_t i = 0; i < n_; ++i) {
        for (std::size_t j = i + 1; j < n_; ++j) {
            const double dx = xs[i] - xs[j], dy = ys[i] - ys[j];
            const double d2 = dx * dx + dy * dy;
            if (d2 < min_d2_[i]) min_d2_[i] = d2;
            if (d2 < min_d2_[j]) min_d2_[j] = d2;
            if (d2 < result_.min_separation_m) {  // holds d^2 until finish()
                result_.min_separation_m = d2;
                result_.min_separation_a = static_cast<int>(i);
                result_.min_separation_b = static_cast<int>(j);
                result_.min_separation_s = t;
            }
        }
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
        if (!arrived_now_[i] || !have_command_[i] || !applied_[i].reached) return false;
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
        r.reached = arrived_now_[i];
        r.left_after_arrival = r.arrival_s.has_value() && !r.reached;
        r.min_separation_m = std::sqrt(min_d2_[i]);
    }
    result_.watchdog_trips = accelerator_.control().watchdog_trips();
    result_.trace_steps_recorded =
        trace_ == nullptr ? 0 : static_cast<std::size_t>(std::min<uint64_t>(result_.steps_answered, cfg_.trace_steps));
    result_.accelerator_report = accelerator_.report();
    finished_ = true;
}

LoopResult run_closed_loop(const LoopConfig& config, system::TraceRecorder* trace) {
    const std::size_t n = config.scenario.robots.size();
    system::Accelerator accelerator("accelerator", n, config.params, config.arch, trace, config.units);
    RobotWorld world("world", config, accelerator, trace);
    world.port.socket.bind(accelerator.socket());
    sc_core::sc_start();
    if (!world.finished()) throw std::runtime_error("the simulation stopped before the end of the run");
    LoopResult r = std::move(world.result());
    r.impl = accelerator.impl_summary();
    return r;
}

}  // namespace mrca::cosim
