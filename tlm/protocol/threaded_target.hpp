// An AT target whose work takes a thread: it serves one request at a time
// and may itself wait on other units while doing so (the velocity selector
// calls its CORDIC channels, the scheduler runs a whole control step).
// Base protocol, 4 phases: BEGIN_REQ is queued; END_REQ is sent when the
// worker takes the request (so a busy target back-pressures its initiator);
// BEGIN_RESP when serve() returns; the next request waits for END_RESP (or a
// TLM_COMPLETED return), the response-channel exclusion rule.
#pragma once

#include <cstdint>
#include <deque>
#include <functional>

#include <systemc>
#include <tlm>
#include <tlm_utils/simple_target_socket.h>

#include "tlm/protocol/unit_target.hpp"

namespace mrca::protocol {

class ThreadedTarget : public UnitTarget {
  public:
    explicit ThreadedTarget(const sc_core::sc_module_name& name);

    // Called once per transaction when its response starts (traces, reports).
    void set_observer(Observer observer) override { observer_ = std::move(observer); }
    // accepted, completed; busy_cycles when clocked (set_clock).
    UnitStats stats() const override;
    // A clocked FSM: requests are taken at clock edges (multiples of period),
    // the first edge at or after arrival, and no earlier than `recovery`
    // cycles after the previous response started (the cycle in which an RTL
    // FSM hands its result over). Unclocked (the default): at once.
    void set_clock(const sc_core::sc_time& period, unsigned recovery) {
        set_clock_period(period);
        recovery_ = recovery;
    }

  protected:
    // Serves one request in the worker thread (may call wait()): reads the
    // request bytes, writes the response bytes, sets the response status.
    virtual void serve(tlm::tlm_generic_payload& gp) = 0;

  private:
    void begin_request(tlm::tlm_generic_payload& gp, const sc_core::sc_time& arrival) override;
    void end_response(tlm::tlm_generic_payload& gp, const sc_core::sc_time& delay) override;
    void worker();

    struct Pending {
        tlm::tlm_generic_payload* gp;
        sc_core::sc_time arrival;
    };
    std::deque<Pending> queue_;
    unsigned recovery_ = 0;
    sc_core::sc_time free_at_ = sc_core::SC_ZERO_TIME;  // clocked: earliest next acceptance
    sc_core::sc_event arrived_;
    sc_core::sc_event response_done_;
    bool response_open_ = false;
    uint64_t completed_ = 0;
    Observer observer_;
};

}  // namespace mrca::protocol
