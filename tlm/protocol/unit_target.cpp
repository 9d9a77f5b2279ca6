#include "tlm/protocol/unit_target.hpp"

#include <algorithm>

namespace mrca::protocol {

using sc_core::sc_time;

UnitTarget::UnitTarget(const sc_core::sc_module_name& name, const char* report_id, const sc_time& period,
                       std::size_t request_bytes, std::size_t response_bytes)
    : sc_core::sc_module(name),
      socket("socket"),
      request_bytes_(request_bytes),
      response_bytes_(response_bytes),
      report_id_(report_id),
      period_(period) {
    socket.register_nb_transport_fw(this, &UnitTarget::nb_transport_fw);
    socket.register_b_transport(this, &UnitTarget::b_transport_entry);
    socket.register_transport_dbg(this, &UnitTarget::transport_dbg_entry);
}

void UnitTarget::report(const std::string& what) const {
    SC_REPORT_ERROR(report_id_, (describe() + ": " + what).c_str());
}

tlm::tlm_sync_enum UnitTarget::nb_transport_fw(tlm::tlm_generic_payload& gp, tlm::tlm_phase& phase, sc_time& delay) {
    if (phase == tlm::BEGIN_REQ) {
        // The target keeps the payload past this call: take a reference (TLM-2.0 rule).
        if (gp.has_mm()) gp.acquire();
        begin_request(gp, sc_core::sc_time_stamp() + delay);
        return tlm::TLM_ACCEPTED;
    }
    if (phase == tlm::END_RESP) {
        end_response(gp, delay);
        return tlm::TLM_COMPLETED;
    }
    report(std::string("illegal phase on the forward path: ") + phase.get_name());
    return tlm::TLM_COMPLETED;
}

void UnitTarget::b_transport(tlm::tlm_generic_payload& gp, sc_time&) {
    report("no blocking transport: use the 4-phase non-blocking protocol");
    gp.set_response_status(tlm::TLM_GENERIC_ERROR_RESPONSE);
}

unsigned UnitTarget::transport_dbg(tlm::tlm_generic_payload&) { return 0; }

bool UnitTarget::check_payload(tlm::tlm_generic_payload& gp) const {
    if (gp.get_command() != tlm::TLM_WRITE_COMMAND) {
        gp.set_response_status(tlm::TLM_COMMAND_ERROR_RESPONSE);
    } else if (gp.get_byte_enable_ptr() != nullptr) {
        gp.set_response_status(tlm::TLM_BYTE_ENABLE_ERROR_RESPONSE);
    } else if (gp.get_data_ptr() == nullptr || gp.get_data_length() != request_bytes_ + response_bytes_ ||
               gp.get_streaming_width() < gp.get_data_length()) {
        gp.set_response_status(tlm::TLM_BURST_ERROR_RESPONSE);
    } else {
        return true;
    }
    return false;
}

void UnitTarget::account_wait(const sc_time& arrival, const sc_time& accept) {
    const sc_time wait = accept - arrival;
    stats_.total_wait += wait;
    stats_.max_wait = std::max(stats_.max_wait, wait);
}

void UnitTarget::account_busy(const sc_time& accept, const sc_time& end) {
    // Acceptances come in order, so one running end suffices for the union.
    if (accept >= busy_until_) {
        busy_time_ += end - accept;
    } else if (end > busy_until_) {
        busy_time_ += end - busy_until_;
    }
    busy_until_ = std::max(busy_until_, end);
}

UnitStats UnitTarget::base_stats() const {
    UnitStats s = stats_;
    s.busy_cycles = period_ == sc_core::SC_ZERO_TIME ? 0 : cycles(busy_time_);
    return s;
}

}  // namespace mrca::protocol
