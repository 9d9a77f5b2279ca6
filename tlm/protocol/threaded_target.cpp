#include "tlm/protocol/threaded_target.hpp"

#include <algorithm>

#include "tlm/protocol/axis_extension.hpp"

namespace mrca::protocol {

using sc_core::sc_time;
using sc_core::SC_ZERO_TIME;

ThreadedTarget::ThreadedTarget(const sc_core::sc_module_name& name) : sc_module(name), socket("socket") {
    socket.register_nb_transport_fw(this, &ThreadedTarget::nb_transport_fw);
    SC_HAS_PROCESS(ThreadedTarget);
    SC_THREAD(worker);
}

tlm::tlm_sync_enum ThreadedTarget::nb_transport_fw(tlm::tlm_generic_payload& gp, tlm::tlm_phase& phase,
                                                   sc_time& delay) {
    if (phase == tlm::BEGIN_REQ) {
        if (gp.has_mm()) gp.acquire();
        queue_.push_back({&gp, sc_core::sc_time_stamp() + delay});
        arrived_.notify(delay);
        return tlm::TLM_ACCEPTED;  // END_REQ comes when the worker takes it
    }
    if (phase == tlm::END_RESP) {
        response_open_ = false;
        response_done_.notify(delay);
        return tlm::TLM_COMPLETED;
    }
    SC_REPORT_ERROR(name(), "illegal phase on the forward path");
    return tlm::TLM_COMPLETED;
}

void ThreadedTarget::worker() {
    for (;;) {
        while (queue_.empty() || queue_.front().arrival > sc_core::sc_time_stamp()) {
            if (queue_.empty()) wait(arrived_);
            else wait(queue_.front().arrival - sc_core::sc_time_stamp());
        }
        if (period_ != SC_ZERO_TIME) {
            const sc_time::value_type p = period_.value(), now = sc_core::sc_time_stamp().value();
            const sc_time edge = std::max(sc_time::from_value((now + p - 1) / p * p), free_at_);
            if (edge > sc_core::sc_time_stamp()) wait(edge - sc_core::sc_time_stamp());
        }
        const Pending next = queue_.front();
        tlm::tlm_generic_payload* gp = next.gp;
        queue_.pop_front();
        ++accepted_;
        const sc_time start = sc_core::sc_time_stamp();

        tlm::tlm_phase phase = tlm::END_REQ;
        sc_time t = SC_ZERO_TIME;
        socket->nb_transport_bw(*gp, phase, t);

        serve(*gp);
        busy_ += sc_core::sc_time_stamp() - start;
        if (observer_) {
            TransactionTiming tt;
            tt.arrival = next.arrival;
            tt.accept = start;
            tt.ready = tt.begin_resp = sc_core::sc_time_stamp();
            const AxisExtension* ext = axis_of(*gp);
            tt.tuser = ext ? ext->tuser : 0;
            tt.ok = gp->is_response_ok();
            observer_(tt);
        }

        free_at_ = sc_core::sc_time_stamp() + period_ * recovery_;
        // One response at a time: wait for END_RESP (it may come inside the call).
        phase = tlm::BEGIN_RESP;
        t = SC_ZERO_TIME;
        response_open_ = true;
        const tlm::tlm_sync_enum s = socket->nb_transport_bw(*gp, phase, t);
        if (s == tlm::TLM_COMPLETED || (s == tlm::TLM_UPDATED && phase == tlm::END_RESP)) {
            response_open_ = false;
            if (t != SC_ZERO_TIME) wait(t);
        }
        while (response_open_) wait(response_done_);
        ++completed_;
        if (gp->has_mm()) gp->release();
    }
}

}  // namespace mrca::protocol
