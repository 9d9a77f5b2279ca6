// An approximately-timed TLM-2.0 target for one arithmetic unit
// (docs/timing.md), modelled on Accellera's examples/tlm/at_4_phase target: the
// unit owns its timing, two payload event queues schedule END_REQ and
// BEGIN_RESP, and the base protocol's four phases are used throughout.
//
// Timing, with T = clock period, L = latency, II = initiation interval:
//   accept(n)     = max(first clock edge >= arrival(n), accept(n-1) + II*T)
//                   END_REQ is sent at accept(n): the unit took the input
//   ready(n)      = accept(n) + L*T: the result exists
//   BEGIN_RESP(n) = max(ready(n), end of response n-1): the response channel
//                   carries one response at a time (base protocol exclusion
//                   rule); a response ends with the initiator's END_RESP or
//                   its TLM_COMPLETED / TLM_UPDATED(END_RESP) return.
// Results wait in an output queue while the response channel is busy; the
// unit is not stalled by a slow consumer (no back pressure into II).
// b_transport takes the same accept slot and returns with the delay
// annotated to ready(n), so simple blocking callers see the same timing.
//
// A block whose timing depends on the data (neighbour_select's spatial grid)
// gives a TimingOf hook: each request's own latency and II from its bytes,
// in place of the fixed ones, at its acceptance. Results must still be
// ready in request order (an II of at least the latency keeps them so);
// one that would pass the one before it is reported as an error.
//
// Payload: the stream convention of axis_extension.hpp. The compute callback
// gets the request bytes and fills the response bytes; it runs when the
// result is ready (at ready(n)), as at_4_phase executes its memory operation.
#pragma once

#include <cstddef>
#include <cstdint>
#include <deque>
#include <functional>
#include <string>
#include <typeindex>
#include <typeinfo>
#include <utility>
#include <vector>

#include <systemc>
#include <tlm>

#include "tlm/protocol/payload_event_queue.hpp"
#include "tlm/protocol/response_channel.hpp"
#include "tlm/protocol/unit_target.hpp"

namespace mrca::protocol {

struct UnitTiming {
    sc_core::sc_time clock_period = sc_core::sc_time(10, sc_core::SC_NS);  // one cycle
    unsigned latency = 1;  // cycles from acceptance (END_REQ) to the result
    unsigned ii = 1;       // initiation interval: cycles between acceptances, >= 1
};

class TimedTarget : public UnitTarget {
  public:
    // in: the request bytes (n of them); out: the response bytes to fill.
    // Throwing std::exception answers TLM_GENERIC_ERROR_RESPONSE.
    using Compute = std::function<void(const uint8_t* in, std::size_t n, std::vector<uint8_t>& out)>;
    // in: the request bytes; returns {latency, ii} in cycles (ii >= 1).
    using TimingOf = std::function<std::pair<unsigned, unsigned>(const uint8_t* in, std::size_t n)>;

    // request_bytes / response_bytes: the block's beats (axis::request_bytes(unit), ...).
    TimedTarget(const sc_core::sc_module_name& name, const UnitTiming& timing, std::size_t request_bytes,
                std::size_t response_bytes, Compute compute);

    void set_observer(Observer observer) override { response_.set_observer(std::move(observer)); }
    void set_timing_of(TimingOf timing_of) { timing_of_ = std::move(timing_of); }

    const UnitTiming& timing() const { return timing_; }
    UnitStats stats() const override;

    // The closed form of a private pool (direct_pool.hpp): one request
    // arriving at `arrival` (request_bytes() in, response_bytes() out) takes
    // its accept slot, is computed at once and is accounted as the 4-phase
    // path accounts it (accepted, completed, waits, busy time; the observer
    // with BEGIN_RESP = ready, which is when a private pool shows it).
    // Fixed timing only (no TimingOf). Returns false for an error response
    // (counted). t: the transaction's times.
    bool direct_transaction(const sc_core::sc_time& arrival, const uint8_t* request, uint8_t* response,
                            uint16_t tuser, TransactionTiming& t);
    bool fixed_timing() const { return !timing_of_; }

    // The same, on the request's struct: the block's own function (the one
    // its Compute wraps in unpack and pack) straight from the caller's In to
    // its Out, for a closed form whose caller holds them typed. Blocks that
    // give one: set_typed_compute<In, Out>(f) with f(const In&) -> Out.
    template <class In, class Out, class F>
    void set_typed_compute(F f) {
        typed_request_ = std::type_index(typeid(In));
        typed_compute_ = [f](const void* in, void* out) { *static_cast<Out*>(out) = f(*static_cast<const In*>(in)); };
    }
    bool has_typed_compute(std::type_index request) const { return typed_compute_ && typed_request_ == request; }
    std::type_index typed_request() const { return typed_request_; }  // void: none
    bool direct_typed_transaction(const sc_core::sc_time& arrival, const void* request, void* response,
                                  uint16_t tuser, TransactionTiming& t);
    std::size_t request_bytes() const { return request_bytes_; }
    std::size_t response_bytes() const { return response_bytes_; }

  private:
    void begin_request(tlm::tlm_generic_payload& gp, const sc_core::sc_time& arrival) override;
    void end_response(tlm::tlm_generic_payload& gp, const sc_core::sc_time& delay) override {
        response_.end_response(gp, delay);
    }
    void b_transport(tlm::tlm_generic_payload& gp, sc_core::sc_time& delay) override;
    unsigned transport_dbg(tlm::tlm_generic_payload& gp) override;

    // Returns the accept time; latency: the request's own (cycles).
    sc_core::sc_time reserve_slot(const sc_core::sc_time& arrival, tlm::tlm_generic_payload& gp, unsigned& latency);
    sc_core::sc_time take_slot(const sc_core::sc_time& arrival, unsigned latency, unsigned ii);  // accounted
    void execute(tlm::tlm_generic_payload& gp);
    bool compute_into(const uint8_t* request, uint8_t* response);  // false: an error response
    // Runs a compute; an exception is a warning naming the unit and false.
    template <class Fn>
    bool guarded(Fn compute);
    // A direct transaction's timing and accounting around `compute` (returns ok).
    template <class Fn>
    bool direct(const sc_core::sc_time& arrival, uint16_t tuser, TransactionTiming& t, Fn compute);
    void end_request_method();
    void begin_response_method();

    UnitTiming timing_;
    Compute compute_;
    TimingOf timing_of_;  // empty: the fixed timing_
    std::function<void(const void*, void*)> typed_compute_;  // empty: none
    std::type_index typed_request_ = std::type_index(typeid(void));

    PayloadEventQueue<tlm::tlm_generic_payload> end_request_peq_;
    PayloadEventQueue<tlm::tlm_generic_payload> response_peq_;
    ResponseChannel response_;

    // Everything flows in order (accept times only grow, ready times too),
    // so plain FIFOs carry each transaction's times from phase to phase.
    std::deque<std::pair<sc_core::sc_time, unsigned>> arrivals_;  // not yet END_REQ'd: arrival, latency
    std::deque<TransactionTiming> computing_;    // END_REQ'd, result not ready yet
    uint64_t blocking_completed_ = 0;            // b_transport calls
    uint64_t direct_completed_ = 0;              // direct_transaction calls

    sc_core::sc_time next_accept_ = sc_core::SC_ZERO_TIME;  // earliest time of the next acceptance
    sc_core::sc_time last_ready_ = sc_core::SC_ZERO_TIME;   // the previous request's ready time
    std::vector<uint8_t> out_;  // response scratch, reused
};

}  // namespace mrca::protocol
