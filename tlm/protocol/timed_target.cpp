#include "tlm/protocol/timed_target.hpp"

#include <algorithm>
#include <cstring>
#include <exception>
#include <utility>

#include "tlm/protocol/axis_extension.hpp"

namespace mrca::protocol {

using sc_core::sc_time;
using sc_core::SC_ZERO_TIME;

namespace {
// The first clock edge at or after t (edges at multiples of the period, as
// every unit of one clock domain starts at time 0).
sc_time next_edge(const sc_time& t, const sc_time& period) {
    const sc_time::value_type p = period.value();
    const sc_time::value_type k = (t.value() + p - 1) / p;
    return sc_time::from_value(k * p);
}
// n clock periods, exactly (sc_time * double would go through a double).
sc_time periods(const sc_time& period, unsigned n) { return sc_time::from_value(period.value() * n); }
}  // namespace

TimedTarget::TimedTarget(const sc_core::sc_module_name& name, const UnitTiming& timing, std::size_t request_bytes,
                         std::size_t response_bytes, Compute compute)
    : sc_core::sc_module(name),
      socket("socket"),
      timing_(timing),
      request_bytes_(request_bytes),
      response_bytes_(response_bytes),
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
    socket.register_nb_transport_fw(this, &TimedTarget::nb_transport_fw);
    socket.register_b_transport(this, &TimedTarget::b_transport);
    socket.register_transport_dbg(this, &TimedTarget::transport_dbg);

    SC_HAS_PROCESS(TimedTarget);
    SC_METHOD(end_request_method);
    sensitive << end_request_peq_.get_event();
    dont_initialize();
    SC_METHOD(begin_response_method);
    sensitive << response_peq_.get_event();
    dont_initialize();
}

UnitStats TimedTarget::stats() const {
    UnitStats s = stats_;
    s.completed = blocking_completed_ + response_.completed();
    s.busy_cycles = cycles(busy_time_);
    return s;
}

uint64_t TimedTarget::cycles(const sc_time& t) const { return t.value() / timing_.clock_period.value(); }

void TimedTarget::report(const std::string& what) const {
    SC_REPORT_ERROR("mrca/protocol/timed_target", (std::string(name()) + ": " + what).c_str());
}

sc_time TimedTarget::reserve_slot(const sc_time& arrival) {
    const sc_time& T = timing_.clock_period;
    const sc_time accept = std::max(next_edge(arrival, T), next_accept_);
    next_accept_ = accept + periods(T, timing_.ii);
    // Busy: union of the occupancy intervals. Accept times only grow and
    // every interval has the same length, so one running end suffices.
    const sc_time end = accept + periods(T, std::max(timing_.latency, timing_.ii));
    if (accept >= busy_until_) {
        busy_time_ += end - accept;
    } else if (end > busy_until_) {
        busy_time_ += end - busy_until_;
    }
    busy_until_ = std::max(busy_until_, end);
    const sc_time wait = accept - arrival;
    stats_.total_wait += wait;
    stats_.max_wait = std::max(stats_.max_wait, wait);
    return accept;
}

void TimedTarget::execute(tlm::tlm_generic_payload& gp) {
    if (gp.get_command() != tlm::TLM_WRITE_COMMAND) {
        gp.set_response_status(tlm::TLM_COMMAND_ERROR_RESPONSE);
    } else if (gp.get_byte_enable_ptr() != nullptr) {
        gp.set_response_status(tlm::TLM_BYTE_ENABLE_ERROR_RESPONSE);
    } else if (gp.get_data_ptr() == nullptr || gp.get_data_length() != request_bytes_ + response_bytes_ ||
               gp.get_streaming_width() < gp.get_data_length()) {
        gp.set_response_status(tlm::TLM_BURST_ERROR_RESPONSE);
    } else {
        out_.clear();
        try {
            compute_(gp.get_data_ptr(), request_bytes_, out_);
            if (out_.size() != response_bytes_) {
                report("compute returned " + std::to_string(out_.size()) + " bytes, the block's response has " +
                       std::to_string(response_bytes_));
                gp.set_response_status(tlm::TLM_GENERIC_ERROR_RESPONSE);
            } else {
                std::memcpy(gp.get_data_ptr() + request_bytes_, out_.data(), response_bytes_);
                gp.set_response_status(tlm::TLM_OK_RESPONSE);
            }
        } catch (const std::exception& e) {
            SC_REPORT_WARNING("mrca/protocol/timed_target", (std::string(name()) + ": " + e.what()).c_str());
            gp.set_response_status(tlm::TLM_GENERIC_ERROR_RESPONSE);
        }
    }
    if (!gp.is_response_ok()) ++stats_.errors;
}

tlm::tlm_sync_enum TimedTarget::nb_transport_fw(tlm::tlm_generic_payload& gp, tlm::tlm_phase& phase,
                                                sc_time& delay) {
    const sc_time now = sc_core::sc_time_stamp();
    if (phase == tlm::BEGIN_REQ) {
        // We keep the payload past this call: take a reference (TLM-2.0 rule).
        if (gp.has_mm()) gp.acquire();
        const sc_time arrival = now + delay;
        const sc_time accept = reserve_slot(arrival);
        arrivals_.push_back(arrival);
        end_request_peq_.notify(gp, accept - now);
        return tlm::TLM_ACCEPTED;
    }
    if (phase == tlm::END_RESP) {
        response_.end_response(gp, delay);
        return tlm::TLM_COMPLETED;
    }
    report(std::string("illegal phase on the forward path: ") + phase.get_name());
    return tlm::TLM_COMPLETED;
}

void TimedTarget::end_request_method() {
    while (tlm::tlm_generic_payload* gp = end_request_peq_.get_next_transaction()) {
        TransactionTiming t;
        t.arrival = arrivals_.front();
        arrivals_.pop_front();
        t.accept = sc_core::sc_time_stamp();
        t.ready = t.accept + periods(timing_.clock_period, timing_.latency);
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
    t.accept = reserve_slot(t.arrival);
    t.ready = t.accept + periods(timing_.clock_period, timing_.latency);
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
