#include "tlm/protocol/timed_target.hpp"

#include <algorithm>
#include <cstring>
#include <exception>
#include <tuple>
#include <utility>

#include "tlm/protocol/axis_extension.hpp"

namespace mrca::protocol {

using sc_core::sc_time;
using sc_core::SC_ZERO_TIME;

TimedTarget::TimedTarget(const sc_core::sc_module_name& name, const UnitTiming& timing, std::size_t request_bytes,
                         std::size_t response_bytes, Compute compute)
    : UnitTarget(name, "mrca/protocol/timed_target", timing.clock_period, request_bytes, response_bytes),
      timing_(timing),
      compute_(std::move(compute)),
      end_request_peq_("end_request_peq"),
      response_peq_("response_peq"),
      response_(
          "response",
          [this](tlm::tlm_generic_payload& gp, tlm::tlm_phase& phase, sc_time& delay) {
              return socket->nb_transport_bw(gp, phase, delay);
          },
          [this](const std::string& what) { report(what); }) {
    if (timing_.ii == 0) SC_REPORT_ERROR("mrca/protocol/timed_target", "initiation interval must be >= 1 cycle");
    if (timing_.clock_period == SC_ZERO_TIME) SC_REPORT_ERROR("mrca/protocol/timed_target", "clock period is zero");
    SC_HAS_PROCESS(TimedTarget);
    SC_METHOD(end_request_method);
    sensitive << end_request_peq_.get_event();
    dont_initialize();
    SC_METHOD(begin_response_method);
    sensitive << response_peq_.get_event();
    dont_initialize();
}

UnitStats TimedTarget::stats() const {
    UnitStats s = base_stats();
    s.completed = blocking_completed_ + direct_completed_ + response_.completed();
    return s;
}

sc_time TimedTarget::reserve_slot(const sc_time& arrival, tlm::tlm_generic_payload& gp, unsigned& latency) {
    latency = timing_.latency;
    unsigned ii = timing_.ii;
    if (timing_of_ && gp.get_data_length() >= request_bytes_) {
        std::tie(latency, ii) = timing_of_(gp.get_data_ptr(), request_bytes_);
        if (ii == 0) report("the request's timing has an initiation interval of 0 cycles");
        ii = std::max(ii, 1u);
    }
    return take_slot(arrival, latency, ii);
}

sc_time TimedTarget::take_slot(const sc_time& arrival, unsigned latency, unsigned ii) {
    const sc_time& T = timing_.clock_period;
    const sc_time accept = std::max(next_edge(arrival, T), next_accept_);
    next_accept_ = accept + periods(T, ii);
    const sc_time ready = accept + periods(T, latency);
    if (ready < last_ready_) report("a request's result would be ready before the one accepted before it");
    last_ready_ = std::max(ready, last_ready_);
    account_busy(accept, accept + periods(T, std::max(latency, ii)));
    account_wait(arrival, accept);
    return accept;
}

template <class Fn>
bool TimedTarget::guarded(Fn compute) {
    try {
        return compute();
    } catch (const std::exception& e) {
        SC_REPORT_WARNING("mrca/protocol/timed_target", (std::string(name()) + ": " + e.what()).c_str());
        return false;
    }
}

bool TimedTarget::compute_into(const uint8_t* request, uint8_t* response) {
    out_.clear();
    return guarded([&] {
        compute_(request, request_bytes_, out_);
        if (out_.size() != response_bytes_) {
            report("compute returned " + std::to_string(out_.size()) + " bytes, the block's response has " +
                   std::to_string(response_bytes_));
            return false;
        }
        std::memcpy(response, out_.data(), response_bytes_);
        return true;
    });
}

void TimedTarget::execute(tlm::tlm_generic_payload& gp) {
    if (check_payload(gp)) {
        const bool ok = compute_into(gp.get_data_ptr(), gp.get_data_ptr() + request_bytes_);
        gp.set_response_status(ok ? tlm::TLM_OK_RESPONSE : tlm::TLM_GENERIC_ERROR_RESPONSE);
    }
    if (!gp.is_response_ok()) ++stats_.errors;
}

template <class Fn>
bool TimedTarget::direct(const sc_time& arrival, uint16_t tuser, TransactionTiming& t, Fn compute) {
    if (timing_of_) report("a direct transaction needs the fixed timing (this unit's timing depends on its data)");
    t.arrival = arrival;
    t.accept = take_slot(arrival, timing_.latency, timing_.ii);
    t.ready = t.accept + periods(timing_.clock_period, timing_.latency);
    ++stats_.accepted;
    t.ok = compute();
    if (!t.ok) ++stats_.errors;
    ++direct_completed_;
    t.begin_resp = t.ready;
    t.tuser = tuser;
    response_.observe_direct(t);
    return t.ok;
}

bool TimedTarget::direct_transaction(const sc_time& arrival, const uint8_t* request, uint8_t* response,
                                     uint16_t tuser, TransactionTiming& t) {
    return direct(arrival, tuser, t, [&] { return compute_into(request, response); });
}

bool TimedTarget::direct_typed_transaction(const sc_time& arrival, const void* request, void* response,
                                           uint16_t tuser, TransactionTiming& t) {
    return direct(arrival, tuser, t, [&] {
        return guarded([&] {
            typed_compute_(request, response);
            return true;
        });
    });
}

void TimedTarget::begin_request(tlm::tlm_generic_payload& gp, const sc_time& arrival) {
    unsigned latency = 0;
    const sc_time accept = reserve_slot(arrival, gp, latency);
    arrivals_.emplace_back(arrival, latency);
    end_request_peq_.notify(gp, accept - sc_core::sc_time_stamp());
}

void TimedTarget::end_request_method() {
    while (tlm::tlm_generic_payload* gp = end_request_peq_.get_next_transaction()) {
        TransactionTiming t;
        t.arrival = arrivals_.front().first;
        t.accept = sc_core::sc_time_stamp();
        t.ready = t.accept + periods(timing_.clock_period, arrivals_.front().second);
        arrivals_.pop_front();
        ++stats_.accepted;
        tlm::tlm_phase phase = tlm::END_REQ;
        sc_time delay = SC_ZERO_TIME;
        const tlm::tlm_sync_enum status = socket->nb_transport_bw(*gp, phase, delay);
        if (status == tlm::TLM_COMPLETED) {
            // The initiator ended the transaction early: no response is wanted.
            if (gp->has_mm()) gp->release();
            continue;
        }
        computing_.push_back(t);
        response_peq_.notify(*gp, t.ready - t.accept);
    }
}

void TimedTarget::begin_response_method() {
    while (tlm::tlm_generic_payload* gp = response_peq_.get_next_transaction()) {
        execute(*gp);
        const TransactionTiming t = computing_.front();
        computing_.pop_front();
        response_.ready(*gp, t);
    }
}

void TimedTarget::b_transport(tlm::tlm_generic_payload& gp, sc_time& delay) {
    const sc_time now = sc_core::sc_time_stamp();
    TransactionTiming t;
    t.arrival = now + delay;
    unsigned latency = 0;
    t.accept = reserve_slot(t.arrival, gp, latency);
    t.ready = t.accept + periods(timing_.clock_period, latency);
    t.begin_resp = t.ready;
    t.blocking = true;
    ++stats_.accepted;
    execute(gp);
    ++blocking_completed_;
    response_.observe(t, gp);
    delay = t.ready - now;
}

unsigned TimedTarget::transport_dbg(tlm::tlm_generic_payload& gp) {
    // Untimed evaluation for debuggers and checkers: same convention, no
    // timing, no statistics.
    const uint64_t errors = stats_.errors;
    execute(gp);
    stats_.errors = errors;
    return gp.is_response_ok() ? static_cast<unsigned>(gp.get_data_length()) : 0u;
}

}  // namespace mrca::protocol
