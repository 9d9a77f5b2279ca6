#include "tlm/system/accelerator_report.hpp"

#include <algorithm>
#include <vector>

#include "tlm/system/latency_stats.hpp"

namespace mrca::system {

nlohmann::ordered_json latency_report(const Accelerator& a) {
    using nlohmann::ordered_json;
    const sc_core::sc_time clock = a.clock();
    const ControlPlane& control = a.control();
    const double now_cycles = sc_core::sc_time_stamp() / clock;
    // Busy share of the time the accelerator was working on steps (between
    // steps it idles by design, so the share of all elapsed time says little).
    double step_cycles = 0;
    for (const StepRecord& r : control.steps()) step_cycles += static_cast<double>(r.latency_cycles);
    auto in_steps = [step_cycles](uint64_t busy) { return step_cycles > 0 ? static_cast<double>(busy) / step_cycles : 0.0; };
    auto unit_json = [&](const protocol::UnitTarget& t) {
        const protocol::UnitStats s = t.stats();
        ordered_json j;
        j["instance"] = t.name();
        j["transactions"] = s.accepted;
        j["busy_cycles"] = s.busy_cycles;
        j["idle_cycles"] = static_cast<uint64_t>(std::max(0.0, now_cycles - static_cast<double>(s.busy_cycles)));
        j["utilisation"] = now_cycles > 0 ? static_cast<double>(s.busy_cycles) / now_cycles : 0.0;
        j["utilisation_in_steps"] = in_steps(s.busy_cycles);
        j["unit_wait_cycles"] = static_cast<uint64_t>(s.total_wait / clock);
        return j;
    };
    auto arbiter_json = [&](const protocol::RoundRobinArbiter& arb) {
        ordered_json j;
        j["arbiter"] = arb.name();
        uint64_t total = 0, max = 0;
        for (std::size_t c = 0; c < arb.clients(); ++c) {
            const protocol::ClientStats& s = arb.client_stats(c);
            total += static_cast<uint64_t>(s.total_arbitration_wait / clock);
            max = std::max(max, static_cast<uint64_t>(s.max_arbitration_wait / clock));
        }
        j["clients"] = arb.clients();
        j["arbitration_wait_cycles"] = total;
        j["max_arbitration_wait_cycles"] = max;
        return j;
    };
    ordered_json units = ordered_json::array(), arbiters = ordered_json::array();
    for (const UnitPool& p : a.pools()) {
        for (const PoolChannel& c : p.channels) arbiters.push_back(arbiter_json(*c.arbiter));
        for (std::size_t j = 0; j < p.channels.front().units.size(); ++j) {
            for (const PoolChannel& c : p.channels) {
                ordered_json u = unit_json(*c.units[j]);
                // A selector's wait for its CORDIC is inside its own time: no unit wait.
                if (c.unit == axis::Unit::velocity_selector) u.erase("unit_wait_cycles");
                units.push_back(u);
            }
        }
    }
    std::vector<uint64_t> latencies;
    for (const StepRecord& r : control.steps())
        if (r.completed) latencies.push_back(r.latency_cycles);
    const LatencySummary l = summarise(latencies);
    const double ns = a.architecture().clock_ns;
    ordered_json j;
    j["architecture"] = a.architecture().name;
    j["robots"] = a.robots();
    j["clock_ns"] = ns;
    j["steps"] = control.steps().size();
    j["watchdog_trips"] = control.watchdog_trips();
    golden::StepCounters total;
    for (const StepRecord& r : control.steps()) {
        total.iterations += r.counters.iterations;
        total.fallbacks += r.counters.fallbacks;
        total.overflows += r.counters.overflows;
        total.avoided += r.counters.avoided;
    }
    j["selector_iterations"] = total.iterations;
    j["fallbacks"] = total.fallbacks;
    j["overflows"] = total.overflows;
    j["avoided"] = total.avoided;
    j["latency_cycles"] = {{"min", l.min}, {"p50", l.p50}, {"p99", l.p99}, {"max", l.max}, {"mean", l.mean}};
    j["latency_ns"] = {{"min", l.min * ns}, {"p50", l.p50 * ns}, {"p99", l.p99 * ns}, {"max", l.max * ns}};
    j["units"] = units;
    j["arbiters"] = arbiters;
    // Shared controllers only (every other report stays as it was).
    const std::vector<ControllerStats> cs = control.controller_stats();
    if (!cs.empty()) {
        ordered_json controllers = ordered_json::array();
        for (const ControllerStats& c : cs) {
            const uint64_t busy = static_cast<uint64_t>(c.busy / clock);
            controllers.push_back({{"instance", c.instance},
                                   {"robots", c.robots},
                                   {"busy_cycles", busy},
                                   {"utilisation_in_steps", in_steps(busy)}});
        }
        j["controllers"] = controllers;
    }
    return j;
}

}  // namespace mrca::system
