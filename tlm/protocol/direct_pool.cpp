#include "tlm/protocol/direct_pool.hpp"

#include <stdexcept>
#include <utility>

namespace mrca::protocol {

using sc_core::sc_time;

bool DirectPool::eligible(const RoundRobinArbiter& arbiter, const std::vector<TimedTarget*>& units) {
    if (arbiter.clients() != 1 || units.empty() || units.size() != arbiter.units()) return false;
    const TimedTarget* first = units.front();
    if (first == nullptr) return false;
    for (const TimedTarget* u : units) {
        if (u == nullptr || !u->fixed_timing() || u->timing().latency == 0) return false;
        if (u->timing().clock_period != first->timing().clock_period || u->timing().latency != first->timing().latency ||
            u->request_bytes() != first->request_bytes() || u->response_bytes() != first->response_bytes())
            return false;
    }
    return true;
}

DirectPool::DirectPool(RoundRobinArbiter& arbiter, std::vector<TimedTarget*> units)
    : arbiter_(arbiter), units_(std::move(units)), in_flight_(units_.size()) {
    if (!eligible(arbiter_, units_))
        throw std::invalid_argument(std::string(arbiter_.name()) + ": the pool has no closed form");
    clock_ = units_.front()->timing().clock_period;
}

std::size_t DirectPool::grant(const sc_time& arrival) {
    // The arbiter's choice: fewest in flight, lowest index on ties (its scan
    // stops at the first idle unit). Releases of results shown before the
    // grant count (RoundRobinArbiter::apply_releases: strictly before).
    std::size_t unit = 0, least = static_cast<std::size_t>(-1);
    for (std::size_t k = 0; k < units_.size(); ++k) {
        std::deque<sc_time>& f = in_flight_[k];
        while (!f.empty() && f.front() < arrival) f.pop_front();
        if (f.size() < least) {
            least = f.size();
            unit = k;
            if (least == 0) break;
        }
    }
    return unit;
}

DirectPool::Beat DirectPool::granted(std::size_t unit, const sc_time& arrival, const TransactionTiming& t) {
    in_flight_[unit].push_back(t.ready);
    arbiter_.account_direct_grant(0, unit, t.accept - arrival);
    return Beat{t.accept, t.ready, t.ok};
}

DirectPool::Beat DirectPool::issue(const sc_time& arrival, const uint8_t* request, uint8_t* response, uint16_t tuser) {
    const std::size_t unit = grant(arrival);
    TransactionTiming t;
    units_[unit]->direct_transaction(arrival, request, response, tuser, t);
    return granted(unit, arrival, t);
}

bool DirectPool::typed(std::type_index request) const {
    for (const TimedTarget* u : units_)
        if (!u->has_typed_compute(request)) return false;
    return true;
}

DirectPool::Beat DirectPool::issue_typed(const sc_time& arrival, const void* request, void* response, uint16_t tuser) {
    const std::size_t unit = grant(arrival);
    TransactionTiming t;
    units_[unit]->direct_typed_transaction(arrival, request, response, tuser, t);
    return granted(unit, arrival, t);
}

}  // namespace mrca::protocol
