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

// The slot of an issued payload rides on the payload itself, so that each
// phase finds it without a hash-map lookup (one per phase was a few % of a
// 64-robot run). Not an auto extension: it stays with a pooled payload
// through MemoryManager::free's reset() and is deleted with the payload.
// It describes that payload object only: a copy of the payload is in
// flight nowhere, so clone() gives a blank one and copy_from keeps ours.
class TimedInitiator::SlotExtension final : public tlm::tlm_extension<SlotExtension> {
  public:
    const TimedInitiator* owner = nullptr;
    Slot* slot = nullptr;  // nullptr: not in flight
    tlm::tlm_extension_base* clone() const override { return new SlotExtension; }
    void copy_from(const tlm::tlm_extension_base&) override {}
};

// The untyped calls: requests and responses as byte vectors.
class TimedInitiator::BytesIo final : public BatchIo {
  public:
    BytesIo(const std::vector<AxisRequest>& requests, std::vector<axis::Bytes>& results)
        : requests_(requests), results_(results) {}
    std::size_t request_bytes(std::size_t i) const override { return requests_[i].tdata.size(); }
    void write_request(std::size_t i, uint8_t* out) const override {
        std::memcpy(out, requests_[i].tdata.data(), requests_[i].tdata.size());
    }
    uint16_t tuser(std::size_t i) const override { return requests_[i].tuser; }
    void read_response(std::size_t i, const uint8_t* in, std::size_t n) override { results_[i].assign(in, in + n); }

  private:
    const std::vector<AxisRequest>& requests_;
    std::vector<axis::Bytes>& results_;
};

axis::Bytes TimedInitiator::transport(const axis::Bytes& request, std::size_t response_bytes, uint16_t tuser) {
    std::vector<axis::Bytes> r = transport_batch({AxisRequest{request, tuser}}, response_bytes);
    return std::move(r.front());
}

std::vector<axis::Bytes> TimedInitiator::transport_batch(const std::vector<AxisRequest>& requests,
                                                         std::size_t response_bytes) {
    std::vector<axis::Bytes> results(requests.size());
    BytesIo io(requests, results);
    run_batch(requests.size(), response_bytes, io);
    return results;
}

bool TimedInitiator::set_direct_pool(DirectPool* pool) {
    if (pool != nullptr && (beat_spacing_ < pool->clock() || end_resp_delay_ > pool->clock())) return false;
    direct_ = pool;
    return true;
}

void TimedInitiator::run_batch(std::size_t n, std::size_t response_bytes, BatchIo& io) {
    if (direct_ != nullptr) {
        run_direct(n, response_bytes, io);
        return;
    }
    // Slots are sized once (the payloads point at them); a single call, the
    // most common, keeps its slot on the stack.
    if (n == 1) {
        Slot slot;
        run_slots(&slot, 1, response_bytes, io);
    } else {
        std::vector<Slot> slots(n);
        run_slots(slots.data(), n, response_bytes, io);
    }
}

void TimedInitiator::run_slots(Slot* slots, std::size_t n, std::size_t response_bytes, BatchIo& io) {
    std::size_t outstanding = n;
    for (std::size_t i = 0; i < n; ++i) {
        // One request in flight per socket (base protocol): wait for the
        // previous END_REQ, ours or another thread's.
        while (request_busy_) sc_core::wait(changed_);
        if (i > 0 && beat_spacing_ != SC_ZERO_TIME) {
            const sc_time earliest = last_end_request_ + beat_spacing_;
            if (sc_core::sc_time_stamp() < earliest) sc_core::wait(earliest - sc_core::sc_time_stamp());
        }
        slots[i].io = &io;
        slots[i].index = i;
        slots[i].outstanding = &outstanding;
        issue(slots[i], response_bytes);
        while (!slots[i].request_done) sc_core::wait(changed_);
    }
    for (std::size_t i = 0; i < n; ++i) {
        while (!slots[i].response_done) sc_core::wait(changed_);
    }
}

// The beats of a batch through the pool's closed form: each arrives a beat
// spacing after the previous one's END_REQ, as run_slots issues them; the
// thread then waits once, until the last result is shown.
void TimedInitiator::run_direct(std::size_t n, std::size_t response_bytes, BatchIo& io) {
    if (direct_busy_)
        SC_REPORT_FATAL("mrca/protocol/timed_initiator",
                        (std::string(name()) + ": two threads at once on a directly timed initiator").c_str());
    if (response_bytes != direct_->response_bytes())
        SC_REPORT_FATAL("mrca/protocol/timed_initiator",
                        (std::string(name()) + ": the response size differs from the pool's units").c_str());
    if (n == 0) return;
    direct_busy_ = true;
    const sc_time start = sc_core::sc_time_stamp();
    sc_time arrival = start, done = start;
    uint64_t failed = 0;
    // Typed when the units compute the caller's struct (no pack, no unpack).
    const bool typed = direct_->typed(io.request_type());
    for (std::size_t i = 0; i < n; ++i) {
        DirectPool::Beat b;
        if (typed) {
            b = direct_->issue_typed(arrival, io.typed_request(i), io.typed_response(i), io.tuser(i));
        } else {
            const std::size_t request_bytes = io.request_bytes(i);
            if (request_bytes != direct_->request_bytes())
                SC_REPORT_FATAL("mrca/protocol/timed_initiator",
                                (std::string(name()) + ": the request size differs from the pool's units").c_str());
            scratch_.resize(request_bytes + response_bytes);
            io.write_request(i, scratch_.data());
            b = direct_->issue(arrival, scratch_.data(), scratch_.data() + request_bytes, io.tuser(i));
            io.read_response(i, scratch_.data() + request_bytes, response_bytes);
        }
        count_round_trip(b.ready - arrival);
        if (!b.ok) ++failed;
        done = b.ready;
        last_end_request_ = b.accept;
        arrival = b.accept + beat_spacing_;
    }
    sc_core::wait(done - start);
    direct_busy_ = false;
    if (failed > 0) {
        stats_.errors += failed;
        last_error_ = "TLM_GENERIC_ERROR_RESPONSE";
        if (errors_are_fatal_)
            SC_REPORT_ERROR("mrca/protocol/timed_initiator",
                            (std::string(name()) + ": transaction failed: " + last_error_).c_str());
    }
}

void TimedInitiator::issue(Slot& slot, std::size_t response_bytes) {
    request_busy_ = true;
    const std::size_t request_bytes = slot.io->request_bytes(slot.index);
    tlm::tlm_generic_payload* gp = mm_->allocate(request_bytes + response_bytes);
    gp->acquire();
    slot.io->write_request(slot.index, gp->get_data_ptr());
    AxisExtension* ext = gp->get_extension<AxisExtension>();
    ext->tuser = slot.io->tuser(slot.index);
    ext->tlast = true;
    slot.gp = gp;
    slot.request_bytes = request_bytes;
    slot.issued = sc_core::sc_time_stamp();
    SlotExtension* route = gp->get_extension<SlotExtension>();
    if (route == nullptr) {
        route = new SlotExtension;
        gp->set_extension(route);
    }
    route->owner = this;
    route->slot = &slot;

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
    const SlotExtension* route = gp.get_extension<SlotExtension>();
    if (route == nullptr || route->owner != this || route->slot == nullptr) {
        SC_REPORT_FATAL("mrca/protocol/timed_initiator", (std::string(name()) + ": unknown transaction").c_str());
    }
    return *route->slot;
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

void TimedInitiator::count_round_trip(const sc_time& latency) {
    ++stats_.transactions;
    stats_.total_latency += latency;
    stats_.max_latency = std::max(stats_.max_latency, latency);
}

void TimedInitiator::begin_response(Slot& slot) {
    end_request(slot);  // BEGIN_RESP implies END_REQ
    tlm::tlm_generic_payload& gp = *slot.gp;
    const std::size_t n = gp.get_data_length() - slot.request_bytes;
    slot.io->read_response(slot.index, gp.get_data_ptr() + slot.request_bytes, n);

    count_round_trip(sc_core::sc_time_stamp() - slot.issued);
    const bool ok = gp.is_response_ok();
    const std::string status = ok ? std::string() : gp.get_response_string();  // a string only when needed
    if (!ok) ++stats_.errors;

    gp.get_extension<SlotExtension>()->slot = nullptr;
    if (!slot.completed_by_return) {
        tlm::tlm_phase phase = tlm::END_RESP;
        sc_time delay = end_resp_delay_;
        socket->nb_transport_fw(gp, phase, delay);  // the target answers TLM_COMPLETED
    }
    gp.release();
    slot.gp = nullptr;
    slot.response_done = true;
    // Only the batch's last response wakes its thread (it waits for them all,
    // after its last END_REQ, which notified on its own): waking it for every
    // response made it run and wait again up to once per beat, for nothing.
    if (--*slot.outstanding == 0) changed_.notify();
    if (!ok) {
        last_error_ = status;
        if (errors_are_fatal_)
            SC_REPORT_ERROR("mrca/protocol/timed_initiator",
                            (std::string(name()) + ": transaction failed: " + status).c_str());
    }
}

}  // namespace mrca::protocol
