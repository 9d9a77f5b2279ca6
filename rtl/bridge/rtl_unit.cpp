#include "rtl/bridge/rtl_unit.hpp"

#include <algorithm>
#include <cstring>
#include <utility>

#include "tlm/protocol/axis_extension.hpp"

namespace mrca::rtl {

using sc_core::sc_time;
using sc_core::SC_ZERO_TIME;

using protocol::next_edge;

RtlUnit::RtlUnit(const sc_core::sc_module_name& name, const sc_time& clock_period, std::unique_ptr<AxisPins> pins)
    : UnitTarget(name, "mrca/rtl/rtl_unit", clock_period, pins->input_bytes(), pins->output_bytes()),
      pins_(std::move(pins)),
      response_(
          "response",
          [this](tlm::tlm_generic_payload& gp, tlm::tlm_phase& phase, sc_time& delay) {
              return socket->nb_transport_bw(gp, phase, delay);
          },
          [this](const std::string& what) { report(what); }),
      last_out_(response_bytes_),
      scratch_(response_bytes_),
      in_mon_(std::string(name) + " s_axis"),
      out_mon_(std::string(name) + " m_axis"),
      saved_in_mon_(in_mon_),
      saved_out_mon_(out_mon_),
      out_before_(response_bytes_) {
    if (clock_period == SC_ZERO_TIME) SC_REPORT_ERROR("mrca/rtl/rtl_unit", "clock period is zero");

    SC_HAS_PROCESS(RtlUnit);
    SC_THREAD(clock_thread);
    SC_METHOD(end_request_method);
    sensitive << end_req_event_;
    dont_initialize();
    SC_METHOD(invalid_method);
    sensitive << invalid_event_;
    dont_initialize();
}

RtlUnitStats RtlUnit::rtl_stats() const {
    RtlUnitStats s;
    s.unit = base_stats();
    s.unit.completed = blocking_completed_ + response_.completed();
    s.model_cycles = pins_->cycles();
    s.skipped_cycles = skipped_;
    s.replays = replays_;
    s.protocol_violations = in_mon_.violation_count() + out_mon_.violation_count();
    s.output_stalled_edges = stalled_edges_;
    return s;
}

void RtlUnit::set_output_stall(double probability, uint64_t seed) {
    stall_ = probability;
    stall_rng_.seed(seed);
}

uint64_t RtlUnit::inner_operations() const { return pins_->inner_operations(); }

// ---- requests ----------------------------------------------------------------

void RtlUnit::enqueue(tlm::tlm_generic_payload& gp, const sc_time& arrival, sc_core::sc_event* done) {
    Request r;
    r.gp = &gp;
    r.timing.arrival = arrival;
    r.timing.blocking = done != nullptr;
    r.done = done;
    const protocol::AxisExtension* ext = protocol::axis_of(gp);
    r.timing.tuser = ext != nullptr ? ext->tuser : 0;
    // The checks of every unit target; a malformed payload never reaches the pins.
    r.valid = check_payload(gp);
    const sc_time now = sc_core::sc_time_stamp();
    if (!r.valid) {
        r.timing.accept = std::max(next_edge(arrival, clock_period()), now);
        invalid_.push_back(r);
        invalid_event_.notify(r.timing.accept - now);
        return;
    }
    queue_.push_back(r);
    // A late arrival: the edge at this very time was already simulated (its
    // output made an initiator send this request in zero time), without a
    // beat offered to it. The request arrived at the edge, so it belongs to
    // it, as in TimedTarget: evaluate the edge again from the state saved
    // before it, now with TVALID high. Its output cannot change (every
    // output is registered, latency >= 1); edge() checks that.
    if (ticked_ && arrival == last_edge_ && now == last_edge_ && !last_edge_offered_ && queue_.size() == 1) {
        edge(true);
    }
    work_event_.notify(SC_ZERO_TIME);
}

void RtlUnit::b_transport(tlm::tlm_generic_payload& gp, sc_time& delay) {
    // The pins take real simulated time: the caller's thread waits for it.
    sc_core::sc_event done;
    enqueue(gp, sc_core::sc_time_stamp() + delay, &done);
    sc_core::wait(done);
    delay = SC_ZERO_TIME;
}

unsigned RtlUnit::transport_dbg(tlm::tlm_generic_payload&) {
    // Evaluating through the pins would disturb the model's state and take
    // cycles: the RTL offers no debug transport.
    return 0;
}

// ---- the clock -----------------------------------------------------------------

sc_time RtlUnit::next_tick_time() const {
    const sc_time now = sc_core::sc_time_stamp();
    sc_time t = next_edge(now, clock_period());
    if (ticked_ && t <= last_edge_) t = last_edge_ + clock_period();
    // Nothing inside the model: its state is at rest, so the edges up to the
    // head's arrival would change nothing; skip them.
    if (in_flight_.empty() && !queue_.empty()) t = std::max(t, next_edge(queue_.front().timing.arrival, clock_period()));
    return t;
}

void RtlUnit::clock_thread() {
    for (;;) {
        if (!has_work()) {
            sc_core::wait(work_event_);  // idle: nothing scheduled, no cycle spent
            continue;
        }
        const sc_time e = next_tick_time();
        const sc_time now = sc_core::sc_time_stamp();
        if (e > now) {
            sc_core::wait(e - now, work_event_);
            continue;
        }
        edge(false);
    }
}

void RtlUnit::edge(bool replay) {
    const sc_time e = sc_core::sc_time_stamp();
    if (replay) {
        pins_->restore();
        in_mon_ = saved_in_mon_;
        out_mon_ = saved_out_mon_;
        ++replays_;
    } else {
        skipped_ += ticked_ ? cycles(e - last_edge_) - 1 : cycles(e);
        pins_->save();
        saved_in_mon_ = in_mon_;
        saved_out_mon_ = out_mon_;
    }
    Request* head = (!queue_.empty() && queue_.front().timing.arrival <= e) ? &queue_.front() : nullptr;
    if (head != nullptr) {
        const protocol::AxisExtension* ext = protocol::axis_of(*head->gp);
        pins_->set_input(true, head->gp->get_data_ptr(), head->timing.tuser, ext != nullptr ? ext->tlast : true);
    } else {
        pins_->set_input(false, nullptr, 0, false);
    }
    // Results are always taken (TimedTarget: no back pressure into II) unless
    // set_output_stall asks for back-pressure; a replay drives what the edge had.
    const bool ready_now = replay ? last_edge_ready_ : out_ready_;
    last_edge_ready_ = ready_now;
    pins_->set_output_ready(ready_now);
    const bool took = head != nullptr && pins_->input_ready();
    check_protocol(head, took, ready_now);
    pins_->tick(static_cast<uint64_t>(e.value()));
    ticked_ = true;
    last_edge_ = e;
    last_edge_offered_ = head != nullptr;

    if (took) {
        Request r = queue_.front();
        queue_.pop_front();
        r.timing.accept = e;
        accepted(std::move(r));
    }

    const bool out = pins_->output_valid();
    uint16_t tuser = 0;
    bool tlast = false;
    if (out) pins_->read_output(scratch_.data(), tuser, tlast);
    if (replay) {
        if (out != last_edge_output_ || (out && (scratch_ != last_out_ || tuser != last_out_user_)))
            report("the output after an edge changed with the input sampled at that edge");
        return;
    }
    last_edge_output_ = out;
    if (out) {  // what a replay of this edge must show again, taken or not
        last_out_ = scratch_;
        last_out_user_ = tuser;
    }
    // TREADY for the next edge: the result shown now transfers there when high.
    out_ready_ = stall_ <= 0.0 || std::uniform_real_distribution<double>(0.0, 1.0)(stall_rng_) >= stall_;
    if (out && !out_ready_) ++stalled_edges_;
    if (!out || !out_ready_) return;
    if (in_flight_.empty()) {
        report("an output beat came out with no beat inside the model");
        return;
    }
    Request r = in_flight_.front();
    in_flight_.pop_front();
    if (tuser != r.timing.tuser) report("TUSER of the output beat is not the input beat's");
    std::memcpy(r.gp->get_data_ptr() + request_bytes_, scratch_.data(), response_bytes_);
    r.gp->set_response_status(tlm::TLM_OK_RESPONSE);
    r.timing.ready = e;
    result_ready(std::move(r));
}

void RtlUnit::check_protocol(const Request* head, bool took, bool out_ready) {
    const uint64_t n = pins_->cycles();
    if (head != nullptr) {
        const protocol::AxisExtension* ext = protocol::axis_of(*head->gp);
        in_mon_.sample(n, true, took, head->gp->get_data_ptr(), request_bytes_, head->timing.tuser,
                       ext != nullptr ? ext->tlast : true);
    } else {
        in_mon_.sample(n, false, false, nullptr, 0, 0, false);
    }
    const bool valid = pins_->output_valid();
    uint16_t user = 0;
    bool last = false;
    if (valid) pins_->read_output(out_before_.data(), user, last);
    const uint64_t before = out_mon_.violation_count() + in_mon_.violation_count();
    out_mon_.sample(n, valid, out_ready, out_before_.data(), response_bytes_, user, last);
    if (out_mon_.violation_count() + in_mon_.violation_count() > before) {
        const auto& v = out_mon_.violations().empty() ? in_mon_.violations() : out_mon_.violations();
        report("AXI4-Stream: " + v.back());
    }
}

void RtlUnit::accepted(Request r) {
    ++stats_.accepted;
    account_wait(r.timing.arrival, r.timing.accept);
    if (r.done == nullptr) {
        end_req_.push_back(r);
        // Immediate, in the delta of the accepting edge, as TimedTarget's
        // END_REQ: a delta later, a shared pool's arbiter grants simultaneous
        // requests in another order than with the TLM unit (rtl_swap_test.py).
        end_req_event_.notify();
    }
    in_flight_.push_back(std::move(r));
}

void RtlUnit::end_request_method() {
    while (!end_req_.empty()) {
        tlm::tlm_generic_payload* gp = end_req_.front().gp;
        end_req_.pop_front();
        tlm::tlm_phase phase = tlm::END_REQ;
        sc_time delay = SC_ZERO_TIME;
        if (socket->nb_transport_bw(*gp, phase, delay) == tlm::TLM_COMPLETED) {
            // The initiator ended the transaction early: drop its result.
            for (Request& f : in_flight_)
                if (f.gp == gp) f.discard = true;
        }
    }
}

void RtlUnit::invalid_method() {
    const sc_time now = sc_core::sc_time_stamp();
    while (!invalid_.empty() && invalid_.front().timing.accept <= now) {
        Request r = invalid_.front();
        invalid_.pop_front();
        ++stats_.accepted;
        ++stats_.errors;
        r.timing.ready = now;
        if (r.done == nullptr) {
            tlm::tlm_phase phase = tlm::END_REQ;
            sc_time delay = SC_ZERO_TIME;
            if (socket->nb_transport_bw(*r.gp, phase, delay) == tlm::TLM_COMPLETED) r.discard = true;
        }
        result_ready(std::move(r));
    }
    if (!invalid_.empty()) invalid_event_.notify(invalid_.front().timing.accept - now);
}

// ---- responses (the ResponseChannel, as TimedTarget) --------------------------------

void RtlUnit::result_ready(Request r) {
    const sc_time end = r.timing.ready;
    if (r.valid) account_busy(r.timing.accept, end);
    if (r.discard) {
        if (r.gp->has_mm()) r.gp->release();
        return;
    }
    if (r.done != nullptr) {
        r.timing.begin_resp = r.timing.ready;
        ++blocking_completed_;
        response_.observe(r.timing, *r.gp);
        r.done->notify();
        return;
    }
    response_.ready(*r.gp, r.timing);
}

}  // namespace mrca::rtl
