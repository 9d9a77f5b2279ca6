#include "tlm/protocol/timed_initiator.hpp"

#include <algorithm>
#include <cstring>
#include <string>

namespace mrca::protocol {

using sc_core::sc_time;
using sc_core::SC_ZERO_TIME;

TimedInitiator::TimedInitiator(const sc_core::sc_module_name& name, MemoryManager* mm)
    : sc_core::sc_module(name),
      socket("socket"),
      own_mm_(mm == nullptr ? std::make_unique<MemoryManager>() : nullptr),
      mm_(mm == nullptr ? own_mm_.get() : mm),
      peq_(this, &TimedInitiator::peq_callback) {
    socket.register_nb_transport_bw(this, &TimedInitiator::nb_transport_bw);
}

axis::Bytes TimedInitiator::transport(const axis::Bytes& request, std::size_t response_bytes, uint16_t tuser) {
    std::vector<axis::Bytes> r = transport_batch({AxisRequest{request, tuser}}, response_bytes);
    return std::move(r.front());
}

std::vector<axis::Bytes> TimedInitiator::transport_batch(const std::vector<AxisRequest>& requests,
                                                         std::size_t response_bytes) {
    std::vector<axis::Bytes> results(requests.size());
    std::vector<Slot> slots(requests.size());  // sized once: active_ points into it
    for (std::size_t i = 0; i < requests.size(); ++i) {
        // One request in flight per socket (base protocol): wait for the
        // previous END_REQ, ours or another thread's.
        while (request_busy_) sc_core::wait(changed_);
        if (i > 0 && beat_spacing_ != SC_ZERO_TIME) {
            const sc_time earliest = last_end_request_ + beat_spacing_;
            if (sc_core::sc_time_stamp() < earliest) sc_core::wait(earliest - sc_core::sc_time_stamp());
        }
        slots[i].out = &results[i];
        issue(slots[i], requests[i], response_bytes);
        while (!slots[i].request_done) sc_core::wait(changed_);
    }
    for (const Slot& s : slots) {
        while (!s.response_done) sc_core::wait(changed_);
    }
    return results;
}

void TimedInitiator::issue(Slot& slot, const AxisRequest& request, std::size_t response_bytes) {
    request_busy_ = true;
    tlm::tlm_generic_payload* gp = mm_->allocate(request.tdata.size() + response_bytes);
    gp->acquire();
    std::memcpy(gp->get_data_ptr(), request.tdata.data(), request.tdata.size());
    AxisExtension* ext = gp->get_extension<AxisExtension>();
    ext->tuser = request.tuser;
    ext->tlast = true;
    slot.gp = gp;
    slot.request_bytes = request.tdata.size();
    slot.issued = sc_core::sc_time_stamp();
    active_[gp] = &slot;

    tlm::tlm_phase phase = tlm::BEGIN_REQ;
    sc_time delay = SC_ZERO_TIME;
    const tlm::tlm_sync_enum status = socket->nb_transport_fw(*gp, phase, delay);
    if (status == tlm::TLM_UPDATED) {
        peq_.notify(*gp, phase, delay);  // END_REQ or BEGIN_RESP, at its annotated time
    } else if (status == tlm::TLM_COMPLETED) {
        slot.completed_by_return = true;
        peq_.notify(*gp, tlm::BEGIN_RESP, delay);
    }
    // TLM_ACCEPTED: END_REQ comes on the backward path.
}

TimedInitiator::Slot& TimedInitiator::slot_of(tlm::tlm_generic_payload& gp) {
    auto it = active_.find(&gp);
    if (it == active_.end()) {
        SC_REPORT_FATAL("mrca/protocol/timed_initiator", (std::string(name()) + ": unknown transaction").c_str());
    }
    return *it->second;
}

tlm::tlm_sync_enum TimedInitiator::nb_transport_bw(tlm::tlm_generic_payload& gp, tlm::tlm_phase& phase,
                                                   sc_time& delay) {
    if (phase != tlm::END_REQ && phase != tlm::BEGIN_RESP) {
        SC_REPORT_ERROR("mrca/protocol/timed_initiator",
                        (std::string(name()) + ": illegal phase on the backward path: " + phase.get_name()).c_str());
        return tlm::TLM_COMPLETED;
    }
    // Handle every phase at its annotated time, outside the caller's call.
    peq_.notify(gp, phase, delay);
    if (phase == tlm::BEGIN_RESP && complete_on_begin_resp_) {
        slot_of(gp).completed_by_return = true;
        return tlm::TLM_COMPLETED;
    }
    return tlm::TLM_ACCEPTED;
}

void TimedInitiator::peq_callback(tlm::tlm_generic_payload& gp, const tlm::tlm_phase& phase) {
    Slot& slot = slot_of(gp);
    if (phase == tlm::END_REQ) {
        end_request(slot);
    } else if (phase == tlm::BEGIN_RESP) {
        begin_response(slot);
    }
}

void TimedInitiator::end_request(Slot& slot) {
    if (slot.request_done) return;
    slot.request_done = true;
    request_busy_ = false;
    last_end_request_ = sc_core::sc_time_stamp();
    changed_.notify();
}

void TimedInitiator::begin_response(Slot& slot) {
    end_request(slot);  // BEGIN_RESP implies END_REQ
    tlm::tlm_generic_payload& gp = *slot.gp;
    const std::size_t n = gp.get_data_length() - slot.request_bytes;
    slot.out->assign(gp.get_data_ptr() + slot.request_bytes, gp.get_data_ptr() + slot.request_bytes + n);

    const sc_time latency = sc_core::sc_time_stamp() - slot.issued;
    ++stats_.transactions;
    stats_.total_latency += latency;
    stats_.max_latency = std::max(stats_.max_latency, latency);
    const bool ok = gp.is_response_ok();
    const std::string status = gp.get_response_string();
    if (!ok) ++stats_.errors;

    active_.erase(&gp);
    if (!slot.completed_by_return) {
        tlm::tlm_phase phase = tlm::END_RESP;
        sc_time delay = end_resp_delay_;
        socket->nb_transport_fw(gp, phase, delay);  // the target answers TLM_COMPLETED
    }
    gp.release();
    slot.gp = nullptr;
    slot.response_done = true;
    changed_.notify();
    if (!ok) {
        last_error_ = status;
        if (errors_are_fatal_)
            SC_REPORT_ERROR("mrca/protocol/timed_initiator",
                            (std::string(name()) + ": transaction failed: " + status).c_str());
    }
}

}  // namespace mrca::protocol
