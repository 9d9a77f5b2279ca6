// The response path of an approximately-timed target (TLM-2.0 base
// protocol), shared by protocol::TimedTarget and rtl::RtlUnit so that the TLM
// unit and the transactor of its RTL twin answer alike: one response at a
// time, from BEGIN_RESP until END_RESP on the forward path or a
// TLM_COMPLETED / TLM_UPDATED(END_RESP) return, the channel free again at the
// response's annotated end; results that become ready meanwhile wait in
// order (the unit is not stalled by a slow consumer). The observer sees each
// transaction at its BEGIN_RESP; the payload's reference is released when its
// response ends.
#pragma once

#include <cstdint>
#include <deque>
#include <functional>
#include <string>

#include <systemc>
#include <tlm>

namespace mrca::protocol {

// What happened to one transaction, for traces and reports.
struct TransactionTiming {
    sc_core::sc_time arrival;     // BEGIN_REQ (sc_time_stamp() + its annotated delay)
    sc_core::sc_time accept;      // END_REQ: the unit took the input
    sc_core::sc_time ready;       // accept + latency: the result exists
    sc_core::sc_time begin_resp;  // BEGIN_RESP; later than ready while the response channel was busy
    uint16_t tuser = 0;           // TUSER of the beat (robot id); 0 without an AxisExtension
    bool ok = true;               // the response status is TLM_OK_RESPONSE
    bool blocking = false;        // came through b_transport (begin_resp = ready)
};

using TransactionObserver = std::function<void(const TransactionTiming&)>;

class ResponseChannel : public sc_core::sc_module {
  public:
    // backward: the target socket's nb_transport_bw; report: an error of the
    // initiator's protocol, named by the owner.
    using Backward = std::function<tlm::tlm_sync_enum(tlm::tlm_generic_payload&, tlm::tlm_phase&, sc_core::sc_time&)>;
    using Report = std::function<void(const std::string&)>;

    ResponseChannel(const sc_core::sc_module_name& name, Backward backward, Report report);

    void set_observer(TransactionObserver observer) { observer_ = std::move(observer); }
    // gp's result exists now: BEGIN_RESP now, or when the channel frees.
    void ready(tlm::tlm_generic_payload& gp, const TransactionTiming& timing);
    // END_RESP on the forward path.
    void end_response(tlm::tlm_generic_payload& gp, const sc_core::sc_time& delay);
    // The observer for a transaction that bypasses the channel (b_transport):
    // fills tuser and ok from the payload.
    void observe(TransactionTiming& t, const tlm::tlm_generic_payload& gp) const;
    // The observer for a transaction timed without payloads (a private
    // pool's closed form): t complete, tuser and ok included.
    void observe_direct(const TransactionTiming& t) const {
        if (observer_) observer_(t);
    }
    // Responses ended through the channel.
    uint64_t completed() const { return completed_; }

  private:
    struct Ready {
        tlm::tlm_generic_payload* gp;
        TransactionTiming timing;
    };
    void send_next();
    void finish(tlm::tlm_generic_payload& gp, const sc_core::sc_time& delay);
    void end_response_method();

    Backward backward_;
    Report report_;
    TransactionObserver observer_;
    std::deque<Ready> ready_;  // results waiting for the channel
    // Busy from BEGIN_RESP until the end of the response (its annotated
    // time); open_ clears as soon as it has ended.
    tlm::tlm_generic_payload* in_progress_ = nullptr;
    bool open_ = false;
    sc_core::sc_event end_response_event_;
    uint64_t completed_ = 0;
};

}  // namespace mrca::protocol
