// The closed form of a private pool: one client, a TimedInitiator that
// presents a beat per clock (beat spacing >= the units' clock, END_RESP delay
// <= it), in front of an uncontested RoundRobinArbiter and its TimedTargets
// of fixed timing. Such a pool's beats can be timed without putting each one
// through the 4-phase protocol, and this times them the way that protocol
// does (docs/timing.md "Closed form of a private pool"):
//   - beat j arrives at a_0 = the call's time, a_j = accept(j-1) + spacing;
//   - the arbiter grants at once (no arbitration wait) the unit with the
//     fewest beats in flight (granted, result not shown before a_j), the
//     lowest index on ties;
//   - the unit accepts at max(first edge >= a_j, its previous accept + II)
//     and shows its result at ready = accept + latency; results reach the
//     client in order and at ready, since accepts are a spacing apart and
//     every unit has the same latency (so neither the unit's nor the
//     client's response channel is still busy);
//   - the call returns at the last beat's ready.
// Units, arbiter and initiator keep their statistics as if the beats had
// gone through them (accepted, completed, waits, busy time, grants, round
// trips); the observer (trace) sees each transaction with its times. The
// beat-level path stays the reference: a test runs both on the same steps
// and compares every command, cycle and statistic.
#pragma once

#include <cstddef>
#include <cstdint>
#include <deque>
#include <typeindex>
#include <vector>

#include <systemc>

#include "tlm/protocol/round_robin_arbiter.hpp"
#include "tlm/protocol/timed_target.hpp"

namespace mrca::protocol {

class DirectPool {
  public:
    // The arbiter's client 0 is the pool's only client; units[k] is bound to
    // its unit socket k. Throws std::invalid_argument when the pool does not
    // qualify (see eligible()).
    DirectPool(RoundRobinArbiter& arbiter, std::vector<TimedTarget*> units);

    // Whether such a pool has a closed form: one client, at least one unit,
    // every unit of fixed timing (latency >= 1), one clock, one latency and
    // one request / response size among them.
    static bool eligible(const RoundRobinArbiter& arbiter, const std::vector<TimedTarget*>& units);

    const sc_core::sc_time& clock() const { return clock_; }
    std::size_t request_bytes() const { return units_.front()->request_bytes(); }
    std::size_t response_bytes() const { return units_.front()->response_bytes(); }

    struct Beat {
        sc_core::sc_time accept, ready;  // END_REQ; the result shown to the client
        bool ok = true;                  // false: an error response
    };
    // One beat arriving at `arrival` (not before the previous beat's accept):
    // grants it, computes its response into `response` and accounts it.
    Beat issue(const sc_core::sc_time& arrival, const uint8_t* request, uint8_t* response, uint16_t tuser);
    // The same on the request's struct (TimedTarget::set_typed_compute),
    // when every unit computes that type: no packing either way.
    bool typed(std::type_index request) const;
    Beat issue_typed(const sc_core::sc_time& arrival, const void* request, void* response, uint16_t tuser);

  private:
    std::size_t grant(const sc_core::sc_time& arrival);  // the unit the arbiter would choose
    void set_idle(std::size_t unit, bool idle);
    Beat granted(std::size_t unit, const sc_core::sc_time& arrival, const TransactionTiming& t);

    RoundRobinArbiter& arbiter_;
    std::vector<TimedTarget*> units_;
    sc_core::sc_time clock_;
    std::type_index typed_ = std::type_index(typeid(void));  // what every unit computes typed (void: none)
    // Beats in flight (granted, result not shown before the next arrival):
    // per unit a count, and all of them as (ready, unit) in grant order,
    // which is ready order (accepts are a spacing apart, one latency), so
    // releasing is popping the front. idle_: bit k set while unit k has none.
    std::vector<uint32_t> in_flight_;
    std::deque<std::pair<sc_core::sc_time, std::size_t>> flight_;
    std::vector<uint64_t> idle_;
};

}  // namespace mrca::protocol
