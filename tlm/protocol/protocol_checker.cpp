#include "tlm/protocol/protocol_checker.hpp"

#include "tlm/protocol/axis_extension.hpp"

namespace mrca::protocol {

using sc_core::sc_time;

ProtocolChecker::ProtocolChecker(const sc_core::sc_module_name& name)
    : sc_core::sc_module(name), target_socket("target_socket"), initiator_socket("initiator_socket") {
    target_socket.register_nb_transport_fw(this, &ProtocolChecker::nb_transport_fw);
    target_socket.register_b_transport(this, &ProtocolChecker::b_transport);
    target_socket.register_transport_dbg(this, &ProtocolChecker::transport_dbg);
    initiator_socket.register_nb_transport_bw(this, &ProtocolChecker::nb_transport_bw);
}

std::vector<sc_time> ProtocolChecker::times(const tlm::tlm_phase& phase) const {
    std::vector<sc_time> t(next_txn_, sc_core::SC_ZERO_TIME);
    for (const Record& r : log_) {
        if (r.phase == phase) t[r.txn] = r.time;
    }
    return t;
}

void ProtocolChecker::violation(const std::string& what) {
    const std::string msg = std::string(name()) + " @ " + sc_core::sc_time_stamp().to_string() + ": " + what;
    violations_.push_back(msg);
    if (fatal_) SC_REPORT_ERROR("mrca/protocol/checker", msg.c_str());
}

void ProtocolChecker::observe(Payload& gp, const tlm::tlm_phase& phase, const sc_time& delay) {
    const sc_time t = sc_core::sc_time_stamp() + delay;
    if (phase == tlm::BEGIN_REQ) {
        if (request_ != nullptr) violation("BEGIN_REQ before END_REQ of the previous request");
        if (open_.count(&gp) != 0) violation("BEGIN_REQ of a transaction already in progress");
        const AxisExtension* ext = axis_of(gp);
        if (ext == nullptr) {
            violation("beat without AxisExtension (TUSER/TLAST)");
        } else if (!ext->tlast) {
            violation("beat with TLAST clear");
        }
        open_[&gp] = Open{next_txn_++, ext != nullptr ? ext->tuser : uint16_t{0}, t};
        request_ = &gp;
    }
    auto it = open_.find(&gp);
    if (it == open_.end()) {
        violation(std::string(phase.get_name()) + " of a transaction that was never requested");
        return;
    }
    Open& o = it->second;
    if (t < o.last) violation(std::string(phase.get_name()) + " earlier than the transaction's previous phase");
    o.last = t;
    log_.push_back(Record{o.txn, o.tuser, phase, t});

    if (phase == tlm::END_REQ) {
        if (request_ != &gp) violation("END_REQ for a transaction that is not the open request");
        request_ = nullptr;
    } else if (phase == tlm::BEGIN_RESP) {
        if (request_ == &gp) request_ = nullptr;  // BEGIN_RESP implies END_REQ
        if (response_ != nullptr) violation("BEGIN_RESP before END_RESP of the previous response");
        response_ = &gp;
    } else if (phase == tlm::END_RESP) {
        if (response_ != &gp) violation("END_RESP for a transaction whose response is not open");
        response_ = nullptr;
        open_.erase(&gp);
    }
}

void ProtocolChecker::completed(Payload& gp) {
    // TLM_COMPLETED ends the transaction whatever its phase.
    if (request_ == &gp) request_ = nullptr;
    if (response_ == &gp) response_ = nullptr;
    open_.erase(&gp);
}

tlm::tlm_sync_enum ProtocolChecker::nb_transport_fw(Payload& gp, tlm::tlm_phase& phase, sc_time& delay) {
    observe(gp, phase, delay);
    const tlm::tlm_sync_enum status = initiator_socket->nb_transport_fw(gp, phase, delay);
    if (status == tlm::TLM_UPDATED) observe(gp, phase, delay);
    if (status == tlm::TLM_COMPLETED) completed(gp);
    return status;
}

tlm::tlm_sync_enum ProtocolChecker::nb_transport_bw(Payload& gp, tlm::tlm_phase& phase, sc_time& delay) {
    observe(gp, phase, delay);
    const tlm::tlm_sync_enum status = target_socket->nb_transport_bw(gp, phase, delay);
    if (status == tlm::TLM_UPDATED) observe(gp, phase, delay);
    if (status == tlm::TLM_COMPLETED) completed(gp);
    return status;
}

void ProtocolChecker::b_transport(Payload& gp, sc_time& delay) { initiator_socket->b_transport(gp, delay); }

unsigned ProtocolChecker::transport_dbg(Payload& gp) { return initiator_socket->transport_dbg(gp); }

}  // namespace mrca::protocol
