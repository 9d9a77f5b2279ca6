// Shares K units among M clients (a shared pool: docs/design.md, Timing).
// Each request goes to a unit whose request channel is free (the least
// loaded one: fewest transactions in flight, then the lowest index); when
// none is free, requests wait here and are granted round-robin over the
// clients, starting after the client granted last, so
// no client waits more than M - 1 grants. Responses route back to the client
// that sent the request. The arbiter adds no delay of its own (it is
// combinational in hardware); how many units sit behind it, and how many
// clients, is an instantiation choice.
//
// Base protocol on both sides: a client gets END_REQ when a unit accepted
// its request (so its next BEGIN_REQ waits for that, which is the back
// pressure); a client's response channel carries one response at a time
// (responses from several units to one client queue here, in arrival order,
// and hold their unit's response channel until the client's END_RESP).
// b_transport is forwarded to the units in turn, without arbitration.
//
// Contested pools (set_contested: clients whose requests can meet at one
// edge, a pool shared by several controllers) grant one delta cycle after
// whatever woke the arbiter (a unit's END_REQ, a response, a timed wake-up):
// the clients issue their requests of a clock edge t in the first delta
// cycle of t (every controller request follows a timed wait), so a grant at
// t sees every request of t, as the RTL arbiter (rtl/src/pool_arbiter.v)
// sees every TVALID visible at an edge. Granting in the waking delta itself
// let a timed wake-up at t give a unit freed at t to a waiting client before
// another client's request of t had arrived, so the outcome depended on the
// order SystemC ran the processes of that delta (docs/rtl_accelerator.md "Shared
// pools"). An uncontested pool (one client, or a controller and its own
// selector, which never overlap) grants at once, as before: nothing can
// change its grants, and its delta order (the trace's track numbering)
// stays what it was.
#pragma once

#include <cstddef>
#include <cstdint>
#include <deque>
#include <memory>
#include <unordered_map>
#include <vector>

#include <systemc>
#include <tlm>
#include <tlm_utils/simple_initiator_socket.h>
#include <tlm_utils/simple_target_socket.h>

#include "tlm/protocol/payload_event_queue.hpp"

namespace mrca::protocol {

struct ClientStats {
    uint64_t requests = 0;  // requests granted to a unit
    // Arbitration wait: BEGIN_REQ arrival here -> forwarded to a unit.
    sc_core::sc_time total_arbitration_wait = sc_core::SC_ZERO_TIME;
    sc_core::sc_time max_arbitration_wait = sc_core::SC_ZERO_TIME;
    // Request wait: BEGIN_REQ arrival here -> END_REQ from the unit
    // (arbitration plus the unit's own initiation interval).
    sc_core::sc_time total_request_wait = sc_core::SC_ZERO_TIME;
    sc_core::sc_time max_request_wait = sc_core::SC_ZERO_TIME;
};

class RoundRobinArbiter : public sc_core::sc_module {
  public:
    using ClientSocket = tlm_utils::simple_target_socket_tagged<RoundRobinArbiter>;
    using UnitSocket = tlm_utils::simple_initiator_socket_tagged<RoundRobinArbiter>;

    // Sockets are named client_<i> and unit_<k>.
    RoundRobinArbiter(const sc_core::sc_module_name& name, std::size_t clients, std::size_t units);

    ClientSocket& client_socket(std::size_t i) { return *clients_.at(i); }
    UnitSocket& unit_socket(std::size_t k) { return *units_.at(k); }
    std::size_t clients() const { return clients_.size(); }
    std::size_t units() const { return units_.size(); }

    // Grant one delta later (see above); call during elaboration.
    void set_contested(bool contested) { contested_ = contested; }

    const ClientStats& client_stats(std::size_t i) const { return client_stats_.at(i); }
    uint64_t unit_grants(std::size_t k) const { return unit_grants_.at(k); }

    // A grant made by a private pool's closed form (direct_pool.hpp) instead
    // of by this arbiter: counted as an uncontested grant() counts it (no
    // arbitration wait), with its request wait (arrival to END_REQ).
    void account_direct_grant(std::size_t client, std::size_t unit, const sc_core::sc_time& request_wait);

  private:
    static constexpr std::size_t kNone = static_cast<std::size_t>(-1);
    struct Route {
        std::size_t client = kNone;
        std::size_t unit = kNone;
        sc_core::sc_time arrival;
    };
    using Payload = tlm::tlm_generic_payload;
    class RouteExtension;
    // A payload's route: on the payload itself (RouteExtension), or in
    // routes_ when another arbiter holds the payload's extension (arbiters
    // in series). nullptr: not in this arbiter.
    Route* find_route(Payload& gp);
    Route& route_of(Payload& gp);  // reports an unknown payload
    void add_route(Payload& gp, const Route& r);
    void drop_route(Payload& gp);

    tlm::tlm_sync_enum client_fw(int id, Payload& gp, tlm::tlm_phase& phase, sc_core::sc_time& delay);
    void client_b_transport(int id, Payload& gp, sc_core::sc_time& delay);
    unsigned client_transport_dbg(int id, Payload& gp);
    tlm::tlm_sync_enum unit_bw(int id, Payload& gp, tlm::tlm_phase& phase, sc_core::sc_time& delay);

    void service();        // drains the queues, sends responses, schedules the grants
    void grant_phase();    // one delta cycle later: the grants
    void grant();
    void apply_releases();
    void send_responses();
    void end_request(std::size_t unit, Payload& gp, sc_core::sc_time& delay);
    void end_unit_response(Payload& gp, sc_core::sc_time& delay);  // END_RESP to the unit, route done
    void report(const std::string& what) const;

    std::vector<std::unique_ptr<ClientSocket>> clients_;
    std::vector<std::unique_ptr<UnitSocket>> units_;

    PayloadEventQueue<Payload> arrival_peq_;   // client BEGIN_REQ at its annotated time
    PayloadEventQueue<Payload> response_peq_;  // unit BEGIN_RESP at its annotated time
    sc_core::sc_event wake_;
    sc_core::sc_event grant_event_;                   // grant_phase, one delta after service
    bool contested_ = false;

    std::unordered_map<const Payload*, Route> routes_;  // only for payloads held by another arbiter
    std::vector<std::deque<Payload*>> pending_;       // per client: requests waiting for a unit
    std::size_t pending_count_ = 0;                   // requests in pending_, all clients
    std::size_t last_granted_;                        // round-robin pointer
    std::vector<Payload*> unit_request_;              // per unit: BEGIN_REQ sent, no END_REQ yet
    std::vector<std::size_t> unit_in_flight_;         // per unit: granted, response not shown before now
    // Responses shown at a time t leave the in-flight count for grants after
    // t: a grant at t then sees the same loads whichever delta the response
    // came in (registered counters in hardware).
    std::deque<std::pair<std::size_t, sc_core::sc_time>> releases_;
    std::vector<Payload*> client_response_;           // per client: BEGIN_RESP sent, no END_RESP yet
    std::vector<sc_core::sc_time> client_free_at_;    // per client: response channel free from
    std::vector<std::deque<Payload*>> ready_;         // per client: responses waiting
    std::size_t ready_count_ = 0;                     // responses in ready_, all clients
    std::size_t next_b_unit_ = 0;

    std::vector<ClientStats> client_stats_;
    std::vector<uint64_t> unit_grants_;
};

}  // namespace mrca::protocol
