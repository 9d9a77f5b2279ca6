// The generic AT transactor between a TLM-2.0 target socket and the
// AXI4-Stream pins of one Verilated block (docs/bridge.md). It is a
// protocol::UnitTarget as protocol::TimedTarget is (the same socket, the
// 4-phase base protocol, the payload convention of axis_extension.hpp, the
// observer with TransactionTiming, UnitStats), but the result and the timing
// come from the RTL:
//   - requests queue in arrival order; the head drives s_axis_* (TVALID,
//     TDATA, TUSER, TLAST) from its arrival on;
//   - the model is clocked edge by edge (edges at multiples of the clock
//     period) only while a request is queued or a beat is inside it; an idle
//     unit has no process scheduled, so idle time costs no cycle at all, and
//     the first edge after an idle period is the first edge at or after the
//     new request's arrival;
//   - END_REQ at the edge that samples TVALID && TREADY on the input;
//   - m_axis_*_tready is held high: a result is taken at the edge after which
//     TVALID shows it (TransactionTiming::ready); BEGIN_RESP then, or when
//     the response channel frees (one response at a time: TimedTarget's
//     ResponseChannel). set_output_stall() adds random back-pressure instead
//     (protocol checks; the timing is then the RTL's, not the TLM's);
//   - an AxisMonitor on each channel checks the AXI4-Stream rules every edge.
// So the RTL's cycles are the transaction's timing; TimedTarget with the
// micro-architecture's latency and II must give the same (regress/bridge).
#pragma once

#include <cstddef>
#include <cstdint>
#include <deque>
#include <functional>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include <systemc>
#include <tlm>

#include "rtl/bridge/axis_monitor.hpp"
#include "rtl/bridge/axis_pins.hpp"
#include "tlm/protocol/response_channel.hpp"
#include "tlm/protocol/unit_target.hpp"

namespace mrca::rtl {

struct RtlUnitStats {
    protocol::UnitStats unit;  // as TimedTarget's (busy = union of [accept, ready))
    uint64_t model_cycles = 0;  // rising edges the model was clocked (reset excluded)
    uint64_t skipped_cycles = 0;  // edges of idle periods that were not simulated
    uint64_t replays = 0;        // edges evaluated again for a late arrival (rtl_unit.cpp)
    uint64_t protocol_violations = 0;  // AXI4-Stream rules broken on either channel (AxisMonitor)
    uint64_t output_stalled_edges = 0;  // edges a result waited for TREADY (set_output_stall)
};

class RtlUnit : public protocol::UnitTarget {
  public:
    // pins: the block's model (make_*_pins); its input/output bytes are the
    // payload's request/response bytes.
    RtlUnit(const sc_core::sc_module_name& name, const sc_core::sc_time& clock_period, std::unique_ptr<AxisPins> pins);

    void set_observer(Observer observer) override { response_.set_observer(std::move(observer)); }
    protocol::UnitStats stats() const override { return rtl_stats().unit; }
    RtlUnitStats rtl_stats() const;
    std::string impl() const override { return "rtl (" + pins_->variant() + ")"; }
    // The RTL selector's CORDIC operations (AxisPins::inner_operations).
    uint64_t inner_operations() const override;
    AxisPins& pins() { return *pins_; }
    // Random back-pressure on the output channel (protocol checks): each
    // edge TREADY is low with this probability. The results stay exact, their
    // timing then is no longer the TLM's. 0 (the default): always ready.
    void set_output_stall(double probability, uint64_t seed);
    // The AXI4-Stream monitors of the input and output channels.
    const AxisMonitor& input_monitor() const { return in_mon_; }
    const AxisMonitor& output_monitor() const { return out_mon_; }
    // --trace-rtl: the model's signals into an FST file (AxisPins::open_trace).
    void trace_to(const std::string& path) { pins_->open_trace(path, static_cast<uint64_t>(clock_period().value())); }

  private:
    struct Request {
        tlm::tlm_generic_payload* gp;
        protocol::TransactionTiming timing;
        bool valid = true;         // a well-formed payload (else answered with an error, bypassing the pins)
        bool discard = false;      // the initiator completed it at END_REQ: drop the result
        sc_core::sc_event* done = nullptr;  // b_transport waits on it
    };

    void begin_request(tlm::tlm_generic_payload& gp, const sc_core::sc_time& arrival) override {
        enqueue(gp, arrival, nullptr);
    }
    void end_response(tlm::tlm_generic_payload& gp, const sc_core::sc_time& delay) override {
        response_.end_response(gp, delay);
    }
    void b_transport(tlm::tlm_generic_payload& gp, sc_core::sc_time& delay) override;
    unsigned transport_dbg(tlm::tlm_generic_payload& gp) override;
    std::string describe() const override { return std::string(name()) + " (" + pins_->variant() + ")"; }

    void enqueue(tlm::tlm_generic_payload& gp, const sc_core::sc_time& arrival, sc_core::sc_event* done);
    bool has_work() const { return !queue_.empty() || !in_flight_.empty(); }
    sc_core::sc_time next_tick_time() const;
    void clock_thread();
    void edge(bool replay);
    void check_protocol(const Request* head, bool took, bool out_ready);
    void accepted(Request r);
    void end_request_method();
    void result_ready(Request r);

    std::unique_ptr<AxisPins> pins_;
    protocol::ResponseChannel response_;  // as TimedTarget's

    std::deque<Request> queue_;      // not yet accepted by the model, in arrival order
    std::deque<Request> in_flight_;  // accepted, result not out yet
    std::deque<Request> end_req_;    // accepted, END_REQ to send
    std::deque<Request> invalid_;    // malformed payloads: END_REQ and error response at their edge
    sc_core::sc_event work_event_, end_req_event_, invalid_event_;
    uint64_t blocking_completed_ = 0;  // b_transport calls

    // The last edge simulated, and what it did (for late arrivals).
    bool ticked_ = false;
    sc_core::sc_time last_edge_;
    bool last_edge_offered_ = false;   // TVALID was high at it
    bool last_edge_output_ = false;    // TVALID of the output was high after it
    std::vector<uint8_t> last_out_, scratch_;
    uint16_t last_out_user_ = 0;

    // Protocol checks and back-pressure; the monitors' state before the last
    // edge is kept for its replay, as the model's.
    AxisMonitor in_mon_, out_mon_, saved_in_mon_, saved_out_mon_;
    std::vector<uint8_t> out_before_;  // the output's TDATA before an edge
    double stall_ = 0.0;
    std::mt19937_64 stall_rng_;
    bool out_ready_ = true;         // TREADY to drive at the next edge
    bool last_edge_ready_ = true;   // TREADY driven at the last edge
    uint64_t stalled_edges_ = 0;

    uint64_t skipped_ = 0, replays_ = 0;

    void invalid_method();
};

}  // namespace mrca::rtl
