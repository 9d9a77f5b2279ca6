// The RTL control plane: a Verilated scheduler (rtl/src/scheduler.v with a
// controller per robot, or rtl/src/scheduler_shared.v with C shared ones;
// ControlPins) behind the accelerator's step socket (a ThreadedTarget, as
// the TLM Scheduler) and, per robot or per shared controller, five AT
// initiator sockets towards the unit pools: the initiator-side transactor.
// docs/bridge.md "The control plane" has the edge rules; in short, at each
// edge e of a step:
//   1. request beats the model showed after edge e-1 go out as BEGIN_REQ
//      at e (the TLM controller issues them at the same time);
//   2. everything else happening at time e settles (END_REQs, BEGIN_RESPs);
//   3. a request's TREADY is high at e iff its END_REQ came at e; a result
//      whose BEGIN_RESP came before e is on its channel's pins, and the
//      model takes it at e (its TREADY is always high: END_RESP went out
//      with the BEGIN_RESP, annotated to e, as the TLM controller's);
//   4. the edge is evaluated.
// The model is clocked only during a step: from the step's edge until its
// commands show (BEGIN_RESP), then the commands handshake edge(s); the
// shared scheduler's step load edges come before the step's edge
// (ControlPins::set_step).
#pragma once

#include <cstddef>
#include <cstdint>
#include <deque>
#include <memory>
#include <string>
#include <vector>

#include <systemc>
#include <tlm>
#include <tlm_utils/simple_initiator_socket.h>

#include "rtl/bridge/axis_monitor.hpp"
#include "rtl/bridge/control_pins.hpp"
#include "tlm/protocol/memory_manager.hpp"
#include "tlm/protocol/threaded_target.hpp"
#include "tlm/system/control_plane.hpp"

namespace mrca::rtl {

class RtlControlPlane final : public protocol::ThreadedTarget, public system::ControlPlane {
  public:
    using Socket = tlm_utils::simple_initiator_socket_tagged<RtlControlPlane>;

    RtlControlPlane(const sc_core::sc_module_name& name, std::size_t robots, const golden::ControllerParams& params,
                    const system::ArchitectureConfig& arch, protocol::MemoryManager* mm,
                    std::unique_ptr<ControlPins> pins);
    ~RtlControlPlane() override;

    protocol::ThreadedTarget& target() override { return *this; }
    tlm::tlm_initiator_socket<>& port(std::size_t robot, system::ControlChannel c) override;
    const std::vector<system::StepRecord>& steps() const override { return steps_; }
    uint64_t watchdog_trips() const override { return watchdog_trips_; }
    void set_selector_cordic_calls(std::function<uint64_t()> f) override { selector_cordic_calls_ = std::move(f); }
    std::string impl() const override { return "rtl " + pins_->variant(); }
    std::size_t controllers() const override { return slots_; }  // one per robot, or the shared ones

    uint64_t model_cycles() const { return pins_->cycles(); }
    // AXI4-Stream rules broken on any request or result channel (AxisMonitor,
    // every simulated edge; each one is also an SC_REPORT_ERROR).
    uint64_t protocol_violations() const;
    // Waveforms of the model (FST), from now on.
    void open_trace(const std::string& path) { pins_->open_trace(path, static_cast<uint64_t>(clock_.value())); }

  private:
    // One slot's channel towards a pool: at most one request in flight and
    // two responses (the pins hold one beat each).
    struct Channel {
        tlm::tlm_generic_payload* request = nullptr;  // shown by the model, not yet taken at the pins
        bool issued = false;                         // BEGIN_REQ sent
        bool accepted = false;                       // END_REQ came
        sc_core::sc_time accepted_at;
        std::size_t request_bytes = 0;
        // BEGIN_RESPs that came, not yet taken at the pins (at most two: one
        // for this edge, the next one its unit sent at it), oldest first.
        struct Response {
            tlm::tlm_generic_payload* gp;
            sc_core::sc_time at;    // BEGIN_RESP
            sc_core::sc_time take;  // the edge the model takes it at (its END_RESP's time)
        };
        std::deque<Response> responses;
        bool request_taken = false, result_taken = false;  // at the edge being evaluated
        AxisMonitor request_monitor{""}, result_monitor{""};
    };

    void serve(tlm::tlm_generic_payload& gp) override;
    tlm::tlm_sync_enum nb_transport_bw(int id, tlm::tlm_generic_payload& gp, tlm::tlm_phase& phase,
                                       sc_core::sc_time& delay);
    Channel& channel(std::size_t r, std::size_t p) { return channels_[r * kControlChannelCount + p]; }
    void run_edge(const sc_core::sc_time& e, uint64_t ops[kControlChannelCount]);
    void check(AxisMonitor& m, uint64_t before);

    std::size_t robots_;
    golden::ControllerParams params_;
    system::ArchitectureConfig arch_;
    sc_core::sc_time clock_;
    protocol::MemoryManager* mm_;
    std::unique_ptr<ControlPins> pins_;
    std::size_t slots_;  // channel slots: robots, or shared controllers
    std::vector<std::unique_ptr<Socket>> sockets_;  // slot r, port p at r * 5 + p
    std::vector<Channel> channels_;
    std::vector<system::StepRecord> steps_;
    uint64_t watchdog_trips_ = 0;
    std::function<uint64_t()> selector_cordic_calls_;
};

}  // namespace mrca::rtl
