#include "tlm/protocol/round_robin_arbiter.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>

namespace mrca::protocol {

using sc_core::sc_time;
using sc_core::SC_ZERO_TIME;

RoundRobinArbiter::RoundRobinArbiter(const sc_core::sc_module_name& name, std::size_t clients, std::size_t units)
    : sc_core::sc_module(name),
      arrival_peq_("arrival_peq"),
      response_peq_("response_peq"),
      pending_(clients),
      last_granted_(clients == 0 ? 0 : clients - 1),
      unit_request_(units, nullptr),
      unit_in_flight_(units, 0),
      client_response_(clients, nullptr),
      client_free_at_(clients, SC_ZERO_TIME),
      ready_(clients),
      client_stats_(clients),
      unit_grants_(units, 0) {
    if (clients == 0 || units == 0) SC_REPORT_ERROR("mrca/protocol/arbiter", "needs at least one client and one unit");
    for (std::size_t i = 0; i < clients; ++i) {
        const std::string n = "client_" + std::to_string(i);
        clients_.push_back(std::make_unique<ClientSocket>(n.c_str()));
        const int id = static_cast<int>(i);
        clients_.back()->register_nb_transport_fw(this, &RoundRobinArbiter::client_fw, id);
        clients_.back()->register_b_transport(this, &RoundRobinArbiter::client_b_transport, id);
        clients_.back()->register_transport_dbg(this, &RoundRobinArbiter::client_transport_dbg, id);
    }
    for (std::size_t k = 0; k < units; ++k) {
        const std::string n = "unit_" + std::to_string(k);
        units_.push_back(std::make_unique<UnitSocket>(n.c_str()));
        units_.back()->register_nb_transport_bw(this, &RoundRobinArbiter::unit_bw, static_cast<int>(k));
    }
    SC_HAS_PROCESS(RoundRobinArbiter);
    SC_METHOD(service);
    sensitive << arrival_peq_.get_event() << response_peq_.get_event() << wake_;
    dont_initialize();
    SC_METHOD(grant_phase);
    sensitive << grant_event_;
    dont_initialize();
}

// A payload's route rides on the payload, so that each phase finds it
// without a hash-map lookup (four per transaction were several % of a
// 64-robot run). Not an auto extension: it stays with a pooled payload
// through MemoryManager::free's reset() and is deleted with the payload. It
// describes that payload object only: a copy is in flight nowhere, so
// clone() gives a blank one and copy_from keeps ours.
class RoundRobinArbiter::RouteExtension final : public tlm::tlm_extension<RouteExtension> {
  public:
    const RoundRobinArbiter* owner = nullptr;  // the arbiter the payload is in; nullptr: none
    Route route;
    tlm::tlm_extension_base* clone() const override { return new RouteExtension; }
    void copy_from(const tlm::tlm_extension_base&) override {}
};

RoundRobinArbiter::Route* RoundRobinArbiter::find_route(Payload& gp) {
    RouteExtension* e = gp.get_extension<RouteExtension>();
    if (e != nullptr && e->owner == this) return &e->route;
    if (routes_.empty()) return nullptr;
    const auto it = routes_.find(&gp);
    return it == routes_.end() ? nullptr : &it->second;
}

RoundRobinArbiter::Route& RoundRobinArbiter::route_of(Payload& gp) {
    Route* r = find_route(gp);
    if (r == nullptr) {
        // std::out_of_range, as the map's at() threw before.
        throw std::out_of_range(std::string(name()) + ": no route for a transaction");
    }
    return *r;
}

void RoundRobinArbiter::add_route(Payload& gp, const Route& r) {
    RouteExtension* e = gp.get_extension<RouteExtension>();
    if (e == nullptr) {
        e = new RouteExtension;
        gp.set_extension(e);
    }
    if (e->owner == nullptr || e->owner == this) {
        e->owner = this;
        e->route = r;
    } else {
        routes_[&gp] = r;
    }
}

void RoundRobinArbiter::drop_route(Payload& gp) {
    RouteExtension* e = gp.get_extension<RouteExtension>();
    if (e != nullptr && e->owner == this) e->owner = nullptr;
    else routes_.erase(&gp);
}

void RoundRobinArbiter::report(const std::string& what) const {
    SC_REPORT_ERROR("mrca/protocol/arbiter", (std::string(name()) + ": " + what).c_str());
}

tlm::tlm_sync_enum RoundRobinArbiter::client_fw(int id, Payload& gp, tlm::tlm_phase& phase, sc_time& delay) {
    const std::size_t c = static_cast<std::size_t>(id);
    if (phase == tlm::BEGIN_REQ) {
        if (gp.has_mm()) gp.acquire();  // kept in our queues past this call
        add_route(gp, Route{c, kNone, sc_core::sc_time_stamp() + delay});
        arrival_peq_.notify(gp, delay);
        return tlm::TLM_ACCEPTED;
    }
    if (phase == tlm::END_RESP) {
        if (client_response_[c] != &gp) {
            report("END_RESP from client " + std::to_string(c) + " for a response not in progress");
            return tlm::TLM_COMPLETED;
        }
        client_response_[c] = nullptr;
        client_free_at_[c] = sc_core::sc_time_stamp() + delay;
        end_unit_response(gp, delay);
        wake_.notify(delay);  // the next queued response may go
        return tlm::TLM_COMPLETED;
    }
    report(std::string("illegal phase from a client: ") + phase.get_name());
    return tlm::TLM_COMPLETED;
}

tlm::tlm_sync_enum RoundRobinArbiter::unit_bw(int id, Payload& gp, tlm::tlm_phase& phase, sc_time& delay) {
    const std::size_t k = static_cast<std::size_t>(id);
    if (find_route(gp) == nullptr) {
        report("unit " + std::to_string(k) + " answered an unknown transaction");
        return tlm::TLM_COMPLETED;
    }
    if (phase == tlm::END_REQ) {
        end_request(k, gp, delay);
        return tlm::TLM_ACCEPTED;
    }
    if (phase == tlm::BEGIN_RESP) {
        if (unit_request_[k] == &gp) {  // BEGIN_RESP implies END_REQ
            sc_time d = delay;
            end_request(k, gp, d);
        }
        releases_.emplace_back(k, sc_core::sc_time_stamp() + delay);
        response_peq_.notify(gp, delay);
        return tlm::TLM_ACCEPTED;
    }
    report(std::string("illegal phase from a unit: ") + phase.get_name());
    return tlm::TLM_COMPLETED;
}

void RoundRobinArbiter::end_request(std::size_t unit, Payload& gp, sc_time& delay) {
    Route& r = route_of(gp);
    unit_request_[unit] = nullptr;
    ClientStats& s = client_stats_[r.client];
    const sc_time wait = sc_core::sc_time_stamp() + delay - r.arrival;
    s.total_request_wait += wait;
    s.max_request_wait = std::max(s.max_request_wait, wait);
    tlm::tlm_phase phase = tlm::END_REQ;
    const tlm::tlm_sync_enum status = (*clients_[r.client])->nb_transport_bw(gp, phase, delay);
    if (status != tlm::TLM_ACCEPTED) report("client answered END_REQ with other than TLM_ACCEPTED");
    wake_.notify(delay);  // the unit can take the next request
}

void RoundRobinArbiter::end_unit_response(Payload& gp, sc_time& delay) {
    const Route r = route_of(gp);
    tlm::tlm_phase phase = tlm::END_RESP;
    (*units_[r.unit])->nb_transport_fw(gp, phase, delay);
    drop_route(gp);
    if (gp.has_mm()) gp.release();
}

void RoundRobinArbiter::service() {
    while (Payload* gp = arrival_peq_.get_next_transaction()) {
        pending_[route_of(*gp).client].push_back(gp);
        ++pending_count_;
    }
    while (Payload* gp = response_peq_.get_next_transaction()) {
        ready_[route_of(*gp).client].push_back(gp);
        ++ready_count_;
    }
    if (contested_) grant_event_.notify(SC_ZERO_TIME);  // after this delta's requests are in (see the header)
    else grant();
    send_responses();
}

void RoundRobinArbiter::grant_phase() {
    while (Payload* gp = arrival_peq_.get_next_transaction()) {
        pending_[route_of(*gp).client].push_back(gp);
        ++pending_count_;
    }
    grant();
}

void RoundRobinArbiter::apply_releases() {
    const sc_time now = sc_core::sc_time_stamp();
    for (auto it = releases_.begin(); it != releases_.end();) {
        if (it->second < now) {
            --unit_in_flight_[it->first];
            it = releases_.erase(it);
        } else {
            ++it;
        }
    }
}

void RoundRobinArbiter::grant() {
    // Nothing waits: no grant, and the releases can wait for the next grant
    // (apply_releases at a later time gives that grant the same loads), so
    // skip the scans of the units and the clients.
    if (pending_count_ == 0) return;
    const std::size_t m = clients_.size();
    apply_releases();
    for (;;) {
        if (pending_count_ == 0) return;
        std::size_t unit = kNone;
        for (std::size_t k = 0; k < units_.size(); ++k) {
            if (unit_request_[k] != nullptr) continue;
            if (unit == kNone || unit_in_flight_[k] < unit_in_flight_[unit]) unit = k;
            if (unit_in_flight_[unit] == 0) break;  // none can be less loaded; lowest index wins ties
        }
        if (unit == kNone) return;
        std::size_t client = kNone;
        for (std::size_t step = 1; step <= m; ++step) {
            const std::size_t c = (last_granted_ + step) % m;
            if (!pending_[c].empty()) {
                client = c;
                break;
            }
        }
        if (client == kNone) return;

        Payload* gp = pending_[client].front();
        pending_[client].pop_front();
        --pending_count_;
        last_granted_ = client;
        Route& r = route_of(*gp);
        r.unit = unit;
        ClientStats& s = client_stats_[client];
        const sc_time wait = sc_core::sc_time_stamp() - r.arrival;
        ++s.requests;
        s.total_arbitration_wait += wait;
        s.max_arbitration_wait = std::max(s.max_arbitration_wait, wait);
        ++unit_grants_[unit];
        unit_request_[unit] = gp;
        ++unit_in_flight_[unit];

        tlm::tlm_phase phase = tlm::BEGIN_REQ;
        sc_time delay = SC_ZERO_TIME;
        const tlm::tlm_sync_enum status = (*units_[unit])->nb_transport_fw(*gp, phase, delay);
        if (status == tlm::TLM_UPDATED && phase == tlm::END_REQ) {
            end_request(unit, *gp, delay);
        } else if (status != tlm::TLM_ACCEPTED) {
            // Early responses on the return path would need their own route
            // through the response queues; no unit of ours does that.
            report("unit answered BEGIN_REQ with an early response (unsupported)");
        }
    }
}

void RoundRobinArbiter::send_responses() {
    if (ready_count_ == 0) return;  // nothing to send: skip the scan of the clients
    const sc_time now = sc_core::sc_time_stamp();
    sc_time next_wake = SC_ZERO_TIME;
    for (std::size_t c = 0; c < clients_.size(); ++c) {
        while (!ready_[c].empty() && client_response_[c] == nullptr) {
            if (client_free_at_[c] > now) {
                // The client's last response ends later: come back then.
                const sc_time d = client_free_at_[c] - now;
                if (next_wake == SC_ZERO_TIME || d < next_wake) next_wake = d;
                break;
            }
            Payload* gp = ready_[c].front();
            ready_[c].pop_front();
            --ready_count_;
            tlm::tlm_phase phase = tlm::BEGIN_RESP;
            sc_time delay = SC_ZERO_TIME;
            const tlm::tlm_sync_enum status = (*clients_[c])->nb_transport_bw(*gp, phase, delay);
            if (status == tlm::TLM_ACCEPTED) {
                client_response_[c] = gp;  // until the client's END_RESP
            } else if (status == tlm::TLM_COMPLETED || (status == tlm::TLM_UPDATED && phase == tlm::END_RESP)) {
                client_free_at_[c] = now + delay;
                end_unit_response(*gp, delay);
            } else {
                report(std::string("client answered BEGIN_RESP with phase ") + phase.get_name());
            }
        }
    }
    if (next_wake != SC_ZERO_TIME) wake_.notify(next_wake);
}

void RoundRobinArbiter::account_direct_grant(std::size_t client, std::size_t unit, const sc_time& request_wait) {
    ClientStats& s = client_stats_.at(client);
    ++s.requests;
    s.total_request_wait += request_wait;
    s.max_request_wait = std::max(s.max_request_wait, request_wait);
    ++unit_grants_.at(unit);
}

void RoundRobinArbiter::client_b_transport(int id, Payload& gp, sc_time& delay) {
    const std::size_t k = next_b_unit_;
    next_b_unit_ = (next_b_unit_ + 1) % units_.size();
    ++client_stats_[static_cast<std::size_t>(id)].requests;
    ++unit_grants_[k];
    (*units_[k])->b_transport(gp, delay);
}

unsigned RoundRobinArbiter::client_transport_dbg(int, Payload& gp) { return (*units_[0])->transport_dbg(gp); }

}  // namespace mrca::protocol
