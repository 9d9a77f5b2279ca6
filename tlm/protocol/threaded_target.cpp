#include "tlm/protocol/threaded_target.hpp"

#include <algorithm>

#include "tlm/protocol/axis_extension.hpp"

namespace mrca::protocol {

using sc_core::sc_time;
using sc_core::SC_ZERO_TIME;

ThreadedTarget::ThreadedTarget(const sc_core::sc_module_name& name)
    : UnitTarget(name, "mrca/protocol/threaded_target", SC_ZERO_TIME, 0, 0) {
    SC_HAS_PROCESS(ThreadedTarget);
    SC_THREAD(worker);
}

UnitStats ThreadedTarget::stats() const {
    UnitStats s = base_stats();
    s.completed = completed_;
    return s;
}

void ThreadedTarget::begin_request(tlm::tlm_generic_payload& gp, const sc_time& arrival) {
    queue_.push_back({&gp, arrival});
    arrived_.notify(arrival - sc_core::sc_time_stamp());  // END_REQ comes when the worker takes it
}

void ThreadedTarget::end_response(tlm::tlm_generic_payload&, const sc_time& delay) {
    response_open_ = false;
    response_done_.notify(delay);
}

void ThreadedTarget::worker() {
    for (;;) {
        while (queue_.empty() || queue_.front().arrival > sc_core::sc_time_stamp()) {
            if (queue_.empty()) wait(arrived_);
            else wait(queue_.front().arrival - sc_core::sc_time_stamp());
        }
        if (clock_period() != SC_ZERO_TIME) {
            const sc_time edge = std::max(next_edge(sc_core::sc_time_stamp(), clock_period()), free_at_);
            if (edge > sc_core::sc_time_stamp()) wait(edge - sc_core::sc_time_stamp());
        }
        const Pending next = queue_.front();
        tlm::tlm_generic_payload* gp = next.gp;
        queue_.pop_front();
        ++stats_.accepted;
        const sc_time start = sc_core::sc_time_stamp();

        tlm::tlm_phase phase = tlm::END_REQ;
        sc_time t = SC_ZERO_TIME;
        socket->nb_transport_bw(*gp, phase, t);

        serve(*gp);
        account_busy(start, sc_core::sc_time_stamp());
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

        free_at_ = sc_core::sc_time_stamp() + periods(clock_period(), recovery_);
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
