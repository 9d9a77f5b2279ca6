#include "tlm/system/scheduler.hpp"

#include <cstring>
#include <string>

#include "tlm/config/json_fields.hpp"
#include "tlm/golden/neighbour_select.hpp"
#include "tlm/system/step_payload.hpp"

namespace mrca::system {

using sc_core::sc_time;

Scheduler::Scheduler(const sc_core::sc_module_name& name, std::size_t robots, const golden::ControllerParams& params,
                     const ArchitectureConfig& arch, std::vector<RobotController*> controllers)
    : ThreadedTarget(name),
      params_(params),
      arch_(arch),
      clock_(arch.clock_ns, sc_core::SC_NS),
      robots_(robots),
      controllers_(std::move(controllers)) {
    params_.normalise();
    if (!golden::selects_all(params_.nbr)) {
        const std::string problem = axis::neighbour_slots_problem(params_.nbr);
        if (!problem.empty()) throw config::ConfigError("max_neighbours", problem);
        nbr_port_ = std::make_unique<protocol::TimedInitiator>("nbr_port");
        nbr_ = std::make_unique<blocks::NeighbourSelect>("neighbour_select", clock_, robots_,
                                                         arch.neighbour_lanes, arch.neighbour_grid_bits);
        nbr_port_->socket.bind(nbr_->socket);
    }
}

void Scheduler::serve(tlm::tlm_generic_payload& gp) {
    const std::size_t n = robots_;
    const std::size_t req = n * kStateBytes;
    if (refuse_step(name(), gp, n, watchdog_trips_)) return;
    const sc_time start = sc_core::sc_time_stamp();
    const uint64_t selector_cordic_before = selector_cordic_calls_ ? selector_cordic_calls_() : 0;
    StepContext& s = ctx_;
    s.robots = unpack_states(gp.get_data_ptr(), req);
    s.commands.assign(n, golden::RobotCommand{});
    s.predicted.assign(n, golden::UpdateUnitOut{});
    s.counters = {};

    if (nbr_) {
        // One packet, a beat per robot, from the edge after the accepting
        // one (the beats come from the registered states), beside the target
        // checker; the controllers start at the edge that takes the last
        // list (they then check those robots only), as the RTL scheduler.
        wait(clock_);
        axis::Bytes packet;
        for (const golden::RobotState& r : s.robots) {
            const axis::Bytes b = axis::pack(axis::NeighbourSelectRobotIn{{r.x, r.y}, params_.nbr});
            packet.insert(packet.end(), b.begin(), b.end());
        }
        nbr_port_->transport(packet, n * axis::response_bytes(axis::Unit::neighbour_select), 0);
        wait(clock_);
    }
    // The target checker: every robot at once, or K a cycle (start_cycles).
    const sc_time checked = start + clock_ * static_cast<double>(arch_.start_cycles(static_cast<unsigned>(n)));
    if (sc_core::sc_time_stamp() < checked) wait(checked - sc_core::sc_time_stamp());
    s.reached = golden::check_targets(s.robots, params_);
    s.prediction_in = golden::prediction_inputs(s.robots, s.reached, params_);
    s.predictions_pending = n;
    s.controllers_pending = controllers_.size();
    s.next_robot = 0;
    s.claims.clear();
    s.grant.assign(controllers_.size(), StepContext::kNoRobot);
    for (RobotController* c : controllers_) c->start(s);

    const sc_time watchdog = clock_ * static_cast<double>(arch_.watchdog_cycles);
    const sc_time deadline = start + watchdog;
    while (s.controllers_pending > 0 && sc_core::sc_time_stamp() < deadline)
        wait(deadline - sc_core::sc_time_stamp(), s.all_done);

    const uint64_t latency = static_cast<uint64_t>((sc_core::sc_time_stamp() - start) / clock_);
    if (s.controllers_pending > 0) {
        // The controllers are still stuck in their step; report instead of hanging.
        ++watchdog_trips_;
        watchdog_trip(name(), gp, steps_, latency, arch_.watchdog_cycles);
        return;
    }
    StepRecord rec;
    rec.latency_cycles = latency;
    golden::StepCounters& k = s.counters;
    if (selector_cordic_calls_) k.cordic_ops += selector_cordic_calls_() - selector_cordic_before;
    for (const golden::UpdateUnitOut& o : s.predicted) k.overflows += o.overflow;
    count_commands(s.commands, k);
    rec.counters = k;
    steps_.push_back(rec);
    SC_REPORT_INFO_VERB(name(), ("step " + std::to_string(steps_.size() - 1) + ": " + std::to_string(n) +
                                 " robots, " + std::to_string(rec.latency_cycles) + " cycles, " +
                                 std::to_string(k.iterations) + " selector calls, " + std::to_string(k.fallbacks) +
                                 " fallbacks")
                                    .c_str(),
                        sc_core::SC_DEBUG);
    const std::vector<uint8_t> out = pack_commands(s.commands);
    std::memcpy(gp.get_data_ptr() + req, out.data(), out.size());
    gp.set_response_status(tlm::TLM_OK_RESPONSE);
}

}  // namespace mrca::system
