// The one base of every target an accelerator pool or the world port binds:
// the TLM blocks (TimedTarget, ThreadedTarget) and the transactor of an RTL
// twin (rtl::RtlUnit) alike. It owns what they share: the target socket, the
// forward path of the 4-phase base protocol (BEGIN_REQ taken with a payload
// reference, END_RESP, anything else an error), the checks of a stream
// payload (axis_extension.hpp), clock-edge arithmetic, the busy-time union
// and the arbitration-wait statistics. A pool holds UnitTargets and does not
// know which kind it holds (docs/bridge.md "Swapping RTL into a run").
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <string>

#include <systemc>
#include <tlm>
#include <tlm_utils/simple_target_socket.h>

#include "tlm/protocol/response_channel.hpp"

namespace mrca::protocol {

struct UnitStats {
    uint64_t accepted = 0;   // requests accepted (END_REQ sent, or b_transport)
    uint64_t completed = 0;  // responses finished
    uint64_t errors = 0;     // requests answered with an error response
    // Cycles in which the unit held at least one transaction: the union over
    // transactions of [accept, accept + occupancy). Idle = elapsed - busy.
    uint64_t busy_cycles = 0;
    sc_core::sc_time total_wait = sc_core::SC_ZERO_TIME;  // sum of END_REQ - BEGIN_REQ arrival
    sc_core::sc_time max_wait = sc_core::SC_ZERO_TIME;
};

// The first clock edge at or after t; edges are at multiples of the period,
// as every unit of one clock domain starts at time 0.
inline sc_core::sc_time next_edge(const sc_core::sc_time& t, const sc_core::sc_time& period) {
    const sc_core::sc_time::value_type p = period.value();
    return sc_core::sc_time::from_value((t.value() + p - 1) / p * p);
}
// n clock periods, exactly (sc_time * double would go through a double).
inline sc_core::sc_time periods(const sc_core::sc_time& period, unsigned n) {
    return sc_core::sc_time::from_value(period.value() * n);
}

class UnitTarget : public sc_core::sc_module {
  public:
    using Observer = TransactionObserver;

    tlm_utils::simple_target_socket<UnitTarget> socket;

    // Called once per transaction, at its BEGIN_RESP (b_transport: on
    // return). Keep it cheap; it runs inside the simulation.
    virtual void set_observer(Observer observer) = 0;
    virtual UnitStats stats() const = 0;
    // "tlm", or "rtl (<Verilated variant>)".
    virtual std::string impl() const { return "tlm"; }
    // Operations the unit ran inside itself for its transactions so far (the
    // velocity selector's CORDIC calls); 0 for a unit that has none.
    virtual uint64_t inner_operations() const { return 0; }

    const sc_core::sc_time& clock_period() const { return period_; }
    // Whole clock cycles in t (t / clock period, rounded down).
    uint64_t cycles(const sc_core::sc_time& t) const { return t.value() / period_.value(); }

  protected:
    // period: the unit's clock (cycles() counts it; SC_ZERO_TIME for an
    // unclocked target, whose cycles() must not be called). request_bytes,
    // response_bytes: the block's beats; 0 when the target checks its own.
    // report_id: the message type of its SC_REPORT_ERRORs.
    UnitTarget(const sc_core::sc_module_name& name, const char* report_id, const sc_core::sc_time& period,
               std::size_t request_bytes, std::size_t response_bytes);

    // BEGIN_REQ at `arrival` (now + the annotated delay); the payload's
    // reference is already taken. The target answers later (TLM_ACCEPTED).
    virtual void begin_request(tlm::tlm_generic_payload& gp, const sc_core::sc_time& arrival) = 0;
    // END_RESP on the forward path.
    virtual void end_response(tlm::tlm_generic_payload& gp, const sc_core::sc_time& delay) = 0;
    virtual void b_transport(tlm::tlm_generic_payload& gp, sc_core::sc_time& delay);
    virtual unsigned transport_dbg(tlm::tlm_generic_payload& gp);

    // The stream payload's checks: a write, no byte enables, data of the
    // request plus response bytes, streaming width covering it. Sets the
    // error status and returns false when one fails.
    bool check_payload(tlm::tlm_generic_payload& gp) const;
    // Accounts one transaction: its wait from arrival to acceptance, and its
    // occupancy [accept, end) into the busy-time union (acceptances in order).
    void account_wait(const sc_core::sc_time& arrival, const sc_core::sc_time& accept);
    void account_busy(const sc_core::sc_time& accept, const sc_core::sc_time& end);
    // The statistics so far, busy_cycles filled in; the owner adds completed.
    UnitStats base_stats() const;
    void set_clock_period(const sc_core::sc_time& period) { period_ = period; }
    void report(const std::string& what) const;  // SC_REPORT_ERROR naming this unit (describe())
    virtual std::string describe() const { return name(); }

    std::size_t request_bytes_, response_bytes_;
    UnitStats stats_;  // accepted and errors are counted by the derived target

  private:
    tlm::tlm_sync_enum nb_transport_fw(tlm::tlm_generic_payload& gp, tlm::tlm_phase& phase,
                                       sc_core::sc_time& delay);
    void b_transport_entry(tlm::tlm_generic_payload& gp, sc_core::sc_time& delay) { b_transport(gp, delay); }
    unsigned transport_dbg_entry(tlm::tlm_generic_payload& gp) { return transport_dbg(gp); }

    const char* report_id_;
    sc_core::sc_time period_;
    sc_core::sc_time busy_until_ = sc_core::SC_ZERO_TIME, busy_time_ = sc_core::SC_ZERO_TIME;
};

}  // namespace mrca::protocol
