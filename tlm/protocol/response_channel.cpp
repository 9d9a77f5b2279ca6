#include "tlm/protocol/response_channel.hpp"

#include <utility>

#include "tlm/protocol/axis_extension.hpp"

namespace mrca::protocol {

using sc_core::sc_time;
using sc_core::SC_ZERO_TIME;

ResponseChannel::ResponseChannel(const sc_core::sc_module_name& name, Backward backward, Report report)
    : sc_core::sc_module(name), backward_(std::move(backward)), report_(std::move(report)) {
    SC_HAS_PROCESS(ResponseChannel);
    SC_METHOD(end_response_method);
    sensitive << end_response_event_;
    dont_initialize();
}

void ResponseChannel::ready(tlm::tlm_generic_payload& gp, const TransactionTiming& timing) {
    ready_.push_back({&gp, timing});
    if (in_progress_ == nullptr) send_next();
}

void ResponseChannel::send_next() {
    if (ready_.empty()) return;
    tlm::tlm_generic_payload* gp = ready_.front().gp;
    TransactionTiming t = ready_.front().timing;
    ready_.pop_front();
    t.begin_resp = sc_core::sc_time_stamp();
    observe(t, *gp);
    in_progress_ = gp;
    open_ = true;
    tlm::tlm_phase phase = tlm::BEGIN_RESP;
    sc_time delay = SC_ZERO_TIME;
    const tlm::tlm_sync_enum status = backward_(*gp, phase, delay);
    if (status == tlm::TLM_COMPLETED || (status == tlm::TLM_UPDATED && phase == tlm::END_RESP)) {
        finish(*gp, delay);  // ended on the return path
    } else if (status == tlm::TLM_UPDATED) {
        report_(std::string("illegal phase returned to BEGIN_RESP: ") + phase.get_name());
    }
    // TLM_ACCEPTED: wait for END_RESP on the forward path.
}

void ResponseChannel::end_response(tlm::tlm_generic_payload& gp, const sc_time& delay) {
    if (&gp != in_progress_ || !open_) {
        report_("END_RESP for a transaction whose response is not in progress");
        return;
    }
    finish(gp, delay);
}

void ResponseChannel::finish(tlm::tlm_generic_payload& gp, const sc_time& delay) {
    // Our interest in the payload ends here: give the reference back at once,
    // so a serial initiator finds it in its pool for the next request. The
    // channel itself frees at the annotated time.
    open_ = false;
    ++completed_;
    if (gp.has_mm()) gp.release();
    end_response_event_.notify(delay);
}

void ResponseChannel::end_response_method() {
    in_progress_ = nullptr;
    send_next();
}

void ResponseChannel::observe(TransactionTiming& t, const tlm::tlm_generic_payload& gp) const {
    if (!observer_) return;
    const AxisExtension* ext = axis_of(gp);
    t.tuser = ext != nullptr ? ext->tuser : 0;
    t.ok = gp.is_response_ok();
    observer_(t);
}

}  // namespace mrca::protocol
