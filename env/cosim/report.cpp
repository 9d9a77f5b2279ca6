#include "env/cosim/report.hpp"

#include <charconv>
#include <cmath>

#include "tlm/system/latency_stats.hpp"

namespace mrca::cosim {

using nlohmann::ordered_json;

std::string shortest(double v) {
    char buf[64];
    const auto res = std::to_chars(buf, buf + sizeof buf, v);
    return std::string(buf, res.ptr);
}

namespace {

// JSON has no infinity or NaN: those become null.
ordered_json number(double v) { return std::isfinite(v) ? ordered_json(v) : ordered_json(nullptr); }

ordered_json optional_number(const std::optional<double>& v) { return v ? number(*v) : ordered_json(nullptr); }

int id_of(const LoopResult& r, int index) {
    return index >= 0 && static_cast<std::size_t>(index) < r.robots.size() ? r.robots[static_cast<std::size_t>(index)].id
                                                                           : -1;
}

}  // namespace

ordered_json summary_json(const LoopResult& r, const RunInfo& info) {
    ordered_json j;
    std::size_t reached = 0;
    for (const RobotResult& x : r.robots) reached += x.reached;
    j["scenario"] = info.scenario;
    j["policy"] = info.policy;
    // No architecture under a software policy or the untimed golden model.
    const bool untimed = r.software_policy || r.golden_accelerator;
    j["architecture"] = untimed ? ordered_json(nullptr) : ordered_json(info.architecture);
    // Written only when it is the golden model, so that timed runs keep their bytes.
    if (r.golden_accelerator) j["accelerator_model"] = "golden";
    // Written only for the kinematic world, so that ODE runs keep the bytes
    // they had before there was a choice (absent: "ode").
    if (info.world != "ode") j["world"] = info.world;
    j["wheel_controller"] = info.wheel_controller;
    j["seed"] = info.seed ? ordered_json(*info.seed) : ordered_json(nullptr);
    j["all_reached"] = reached == r.robots.size();
    j["reached_count"] = reached;
    j["robot_count"] = r.robots.size();
    j["duration_s"] = info.duration_s;
    j["end_s"] = r.end_s;
    j["stopped_early"] = r.stopped_early;
    j["control_period_s"] = info.control_period_s;
    j["arrival_rule"] = {{"tolerance_m", r.tolerance_m}, {"stopped_tolerance_m", r.stopped_tolerance_m}};

    ordered_json robots = ordered_json::array();
    for (const RobotResult& x : r.robots) {
        ordered_json o;
        o["id"] = x.id;
        o["index"] = x.index;
        o["reached"] = x.reached;
        o["arrival_s"] = optional_number(x.arrival_s);
        o["left_after_arrival"] = x.left_after_arrival;
        o["final_distance_m"] = x.final_distance_m;
        o["path_length_m"] = x.path_length_m;
        o["straight_line_m"] = x.straight_line_m;
        o["path_ratio"] = x.straight_line_m > 0 ? number(x.path_length_m / x.straight_line_m) : ordered_json(nullptr);
        o["min_separation_m"] = number(x.min_separation_m);
        o["start"] = {x.start_x, x.start_y};
        o["target"] = {x.target_x, x.target_y};
        o["final"] = {x.final_x, x.final_y};
        o["final_heading_rad"] = x.final_heading_rad;
        o["left_floor"] = x.left_floor;
        robots.push_back(o);
    }
    j["robots"] = robots;

    ordered_json events = ordered_json::array();
    for (const ContactRecord& c : r.contacts) {
        ordered_json e;
        e["pair"] = {id_of(r, c.event.robot_a), id_of(r, c.event.robot_b)};
        e["robots"] = {c.event.robot_a, c.event.robot_b};
        e["start_s"] = c.event.start_s;
        e["last_s"] = c.event.last_s;
        e["max_depth_m"] = c.event.max_depth_m;
        e["joints"] = c.event.joints;
        e["at"] = {c.x, c.y};
        events.push_back(e);
    }
    ordered_json safety;
    safety["physical_contacts"] = r.contacts.size();
    safety["contact_events"] = events;
    safety["robot_contact_joints"] = r.robot_contact_joints;
    safety["max_contact_depth_m"] = r.contact_max_depth_m;
    safety["min_separation_m"] = number(r.min_separation_m);
    safety["min_separation_pair"] = r.min_separation_a < 0
                                        ? ordered_json(nullptr)
                                        : ordered_json({id_of(r, r.min_separation_a), id_of(r, r.min_separation_b)});
    safety["min_separation_s"] = r.min_separation_a < 0 ? ordered_json(nullptr) : ordered_json(r.min_separation_s);
    safety["footprint_m"] = world::RobotModel{}.footprint_m();
    std::size_t off = 0;
    for (const RobotResult& x : r.robots) off += x.left_floor;
    safety["robots_off_floor"] = off;
    j["safety"] = safety;

    // A software policy and the golden model answer every step at its
    // sample instant: what only timing has (cycles, clock, the watchdog) is
    // null; a software policy has no hardware counters either (selector,
    // Q5.11 overflows, unit operations) and counts its avoiding commands
    // from the rows. One key order for all three, so the bytes stay put.
    const system::LatencySummary l = system::summarise(r.latency_cycles);
    ordered_json acc;
    acc["steps"] = r.steps_answered;
    acc["steps_sent"] = r.steps_sent;
    if (untimed) {
        acc["latency_cycles"] = nullptr;
        acc["clock_ns"] = nullptr;
        acc["latency_us"] = nullptr;
        acc["max_response_s"] = 0.0;
    } else {
        acc["latency_cycles"] = {{"min", l.min}, {"p50", l.p50}, {"p99", l.p99}, {"max", l.max}, {"mean", l.mean}};
        const double clock_ns = r.accelerator_report.value("clock_ns", 0.0);
        acc["clock_ns"] = clock_ns;
        acc["latency_us"] = {{"p50", static_cast<double>(l.p50) * clock_ns * 1e-3},
                             {"p99", static_cast<double>(l.p99) * clock_ns * 1e-3},
                             {"max", static_cast<double>(l.max) * clock_ns * 1e-3}};
        double worst = 0;
        for (double s : r.response_s) worst = std::max(worst, s);
        acc["max_response_s"] = worst;
    }
    acc["deadline_misses"] = r.deadline_misses;
    acc["skipped_periods"] = r.skipped_periods;
    acc["failed_steps"] = r.failed_steps;
    acc["watchdog_trips"] = untimed ? ordered_json(nullptr) : ordered_json(r.watchdog_trips);
    acc["in_flight_at_end"] = !untimed && r.in_flight_at_end;
    if (r.software_policy) {
        acc["overflows"] = nullptr;
        acc["fallbacks"] = nullptr;
        uint64_t avoided = 0;
        for (const TrajectoryRow& w : r.rows) avoided += w.answered && w.command.avoided;
        acc["avoided"] = avoided;
        acc["selector_iterations"] = nullptr;
        acc["unit_ops"] = nullptr;
    } else {
        acc["overflows"] = r.counters.overflows;
        acc["fallbacks"] = r.counters.fallbacks;
        acc["avoided"] = r.counters.avoided;
        // Commands that stepped aside (rvo make way): only when there were
        // any, so that runs without make way keep their bytes.
        uint64_t made_way = 0;
        for (const TrajectoryRow& w : r.rows) made_way += w.answered && w.command.made_way;
        if (made_way > 0) acc["made_way"] = made_way;
        acc["selector_iterations"] = r.counters.iterations;
        acc["unit_ops"] = {{"update_unit", r.counters.um_ops},
                           {"collision_unit", r.counters.cd_ops},
                           {"velocity_selector", r.counters.vs_ops},
                           {"cordic", r.counters.cordic_ops}};
    }
    j["accelerator"] = acc;

    j["impl"] = r.impl;
    j["wheel_clips"] = r.wheel_clips;
    j["wheel_clipped_updates"] = r.wheel_clipped_updates;
    j["motor_clips"] = r.motor_clips;
    j["quantisation_saturations"] =
        r.software_policy ? ordered_json(nullptr) : ordered_json(r.quantisation_saturations);  // nothing is quantised
    j["physics_steps"] = r.physics_steps;

    ordered_json trace;
    trace["file"] = info.trace_file.empty() ? ordered_json(nullptr) : ordered_json(info.trace_file);
    trace["steps_recorded"] = r.trace_steps_recorded;
    trace["step_cap"] = info.trace_steps;
    trace["complete"] = !info.trace_file.empty() && r.trace_steps_recorded >= r.steps_answered;
    trace["events"] = info.trace_events;
    j["trace"] = trace;

    j["wall_s"] = info.wall_s;
    j["real_time_factor"] = info.wall_s > 0 ? number(r.end_s / info.wall_s) : ordered_json(nullptr);
    return j;
}

void write_trajectories_csv(const LoopResult& r, std::ostream& out) {
    out << "t_s,robot,index,x_m,y_m,heading_rad,vx_m_s,vy_m_s,cmd_vx_m_s,cmd_vy_m_s,ax_m_s2,ay_m_s2,"
           "sent,q_x,q_y,q_vx,q_vy,q_ax,q_ay,q_free_steps,answered_s,reached,avoided,fallback,biased,overflow,made_way\n";
    std::string line;
    for (const TrajectoryRow& w : r.rows) {
        line.clear();
        auto num = [&line](double v) {
            line += shortest(v);
            line += ',';
        };
        auto raw = [&line](long v) {
            line += std::to_string(v);
            line += ',';
        };
        num(w.t_s);
        raw(w.id);
        raw(w.index);
        num(w.x);
        num(w.y);
        num(w.heading_rad);
        num(w.vx);
        num(w.vy);
        if (w.answered) {
            num(w.cmd_vx);
            num(w.cmd_vy);
        } else {
            line += ",,";
        }
        num(w.ax);
        num(w.ay);
        raw(w.sent ? 1 : 0);
        if (w.sent && w.quantised) {
            raw(w.q.x.raw());
            raw(w.q.y.raw());
            raw(w.q.vx.raw());
            raw(w.q.vy.raw());
            raw(w.q.ax.raw());
            raw(w.q.ay.raw());
            raw(w.q.free_steps);
        } else {
            line += ",,,,,,,";
        }
        if (w.answered) {
            num(w.answered_s);
            raw(w.command.reached);
            raw(w.command.avoided);
            raw(w.command.fallback);
            raw(w.command.biased);
            raw(w.command.overflow);
            line += std::to_string(static_cast<int>(w.command.made_way));
        } else {
            line += ",,,,,,";
        }
        line += '\n';
        out << line;
    }
}

}  // namespace mrca::cosim
