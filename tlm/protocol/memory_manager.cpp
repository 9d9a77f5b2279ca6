#include "tlm/protocol/memory_manager.hpp"

#include <algorithm>

#include <systemc>

namespace mrca::protocol {

MemoryManager::~MemoryManager() {
    // Payloads still referenced elsewhere at teardown are destroyed with the
    // pool; the simulation is over by then.
    for (auto& p : all_) p->set_mm(nullptr);
}

tlm::tlm_generic_payload* MemoryManager::allocate(std::size_t data_bytes) {
    ++allocations_;
    Pooled* p = nullptr;
    if (!free_.empty()) {
        p = free_.back();
        free_.pop_back();
    } else {
        all_.push_back(std::make_unique<Pooled>(this));
        p = all_.back().get();
        p->axis = new AxisExtension();
        p->set_extension(p->axis);
    }
    p->idle = false;
    p->buffer.assign(data_bytes, 0);
    p->set_command(tlm::TLM_WRITE_COMMAND);
    p->set_address(0);
    p->set_data_ptr(p->buffer.data());
    p->set_data_length(static_cast<unsigned>(data_bytes));
    p->set_streaming_width(static_cast<unsigned>(data_bytes));
    p->set_byte_enable_ptr(nullptr);
    p->set_byte_enable_length(0);
    p->set_dmi_allowed(false);
    p->set_response_status(tlm::TLM_INCOMPLETE_RESPONSE);
    p->set_gp_option(tlm::TLM_MIN_PAYLOAD);
    p->axis->tuser = 0;
    p->axis->tlast = true;
    return p;
}

void MemoryManager::free(tlm::tlm_generic_payload* gp) {
    // O(1): a search of all_ was 4 % of a 64-robot run.
    Pooled* p = dynamic_cast<Pooled*>(gp);
    if (p == nullptr || p->owner != this) {
        SC_REPORT_ERROR("mrca/protocol/mm", "free() of a payload this pool did not make");
        return;
    }
    if (p->idle) {
        SC_REPORT_ERROR("mrca/protocol/mm", "payload freed twice");
        return;
    }
    p->reset();  // frees auto extensions others may have attached; ours stays
    p->idle = true;
    free_.push_back(p);
}

}  // namespace mrca::protocol
