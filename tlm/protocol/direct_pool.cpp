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
    : arbiter_(arbiter),
      units_(std::move(units)),
      in_flight_(units_.size(), 0),
      idle_((units_.size() + 63) / 64, 0) {
    if (!eligible(arbiter_, units_))
        throw std::invalid_argument(std::string(arbiter_.name()) + ": the pool has no closed form");
    clock_ = units_.front()->timing().clock_period;
    for (std::size_t k = 0; k < units_.size(); ++k) set_idle(k, true);
    // The typed form when every unit has the first one's.
    const std::type_index first = units_.front()->typed_request();
    bool all = true;
    for (const TimedTarget* u : units_) all = all && u->has_typed_compute(first);
    if (all) typed_ = first;
}

void DirectPool::set_idle(std::size_t unit, bool idle) {
    const uint64_t bit = uint64_t{1} << (unit % 64);
    if (idle) idle_[unit / 64] |= bit;
    else idle_[unit / 64] &= ~bit;
}

std::size_t DirectPool::grant(const sc_time& arrival) {
    // Results shown before the grant are released (as
    // RoundRobinArbiter::apply_releases: strictly before).
    while (!flight_.empty() && flight_.front().first < arrival) {
        const std::size_t u = flight_.front().second;
        flight_.pop_front();
        if (--in_flight_[u] == 0) set_idle(u, true);
    }
    // The arbiter's choice: fewest in flight, the lowest index on ties; so
    // the lowest idle unit when there is one.
    for (std::size_t w = 0; w < idle_.size(); ++w)
        if (idle_[w] != 0) return w * 64 + static_cast<std::size_t>(__builtin_ctzll(idle_[w]));
    std::size_t unit = 0;
    for (std::size_t k = 1; k < units_.size(); ++k)
        if (in_flight_[k] < in_flight_[unit]) unit = k;
    return unit;
}

DirectPool::Beat DirectPool::granted(std::size_t unit, const sc_time& arrival, const TransactionTiming& t) {
    if (!flight_.empty() && t.ready < flight_.back().first)
        throw std::logic_error(std::string(arbiter_.name()) + ": a closed-form result before an earlier one");
    if (in_flight_[unit]++ == 0) set_idle(unit, false);
    flight_.emplace_back(t.ready, unit);
    arbiter_.account_direct_grant(0, unit, t.accept - arrival);
    return Beat{t.accept, t.ready, t.ok};
}

DirectPool::Beat DirectPool::issue(const sc_time& arrival, const uint8_t* request, uint8_t* response, uint16_t tuser) {
    const std::size_t unit = grant(arrival);
    TransactionTiming t;
    units_[unit]->direct_transaction(arrival, request, response, tuser, t);
    return granted(unit, arrival, t);
}

bool DirectPool::typed(std::type_index request) const { return request == typed_ && typed_ != typeid(void); }

DirectPool::Beat DirectPool::issue_typed(const sc_time& arrival, const void* request, void* response, uint16_t tuser) {
    const std::size_t unit = grant(arrival);
    TransactionTiming t;
    units_[unit]->direct_typed_transaction(arrival, request, response, tuser, t);
    return granted(unit, arrival, t);
}

}  // namespace mrca::protocol
