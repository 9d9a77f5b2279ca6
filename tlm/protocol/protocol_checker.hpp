// A base-protocol checker that sits beside the model, never inside it
// (as libsystemctlm-soc's checkers): a pass-through
// between one initiator socket and one target socket that records every
// phase with its time and flags illegal sequences on that hop:
//   - BEGIN_REQ while an earlier request has no END_REQ yet;
//   - END_REQ for a transaction that is not the open request;
//   - BEGIN_RESP while an earlier response has no END_RESP yet, or for a
//     transaction that was never requested;
//   - END_RESP for a transaction whose response is not open;
//   - a phase earlier in time than the transaction's previous phase;
//   - an AXI4-Stream beat without an AxisExtension or with TLAST clear.
// A phase's time is sc_time_stamp() + its annotated delay. Tests read the log
// to compare END_REQ and BEGIN_RESP times with a unit's II and latency.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <unordered_map>
#include <vector>

#include <systemc>
#include <tlm>
#include <tlm_utils/simple_initiator_socket.h>
#include <tlm_utils/simple_target_socket.h>

namespace mrca::protocol {

class ProtocolChecker : public sc_core::sc_module {
  public:
    tlm_utils::simple_target_socket<ProtocolChecker> target_socket;        // bind the initiator here
    tlm_utils::simple_initiator_socket<ProtocolChecker> initiator_socket;  // bind to the target

    struct Record {
        uint64_t txn = 0;    // sequence number of the transaction on this hop, from 0
        uint16_t tuser = 0;  // its TUSER
        tlm::tlm_phase phase;
        sc_core::sc_time time;
    };

    explicit ProtocolChecker(const sc_core::sc_module_name& name);

    const std::vector<Record>& log() const { return log_; }
    const std::vector<std::string>& violations() const { return violations_; }
    // Times of one phase, indexed by transaction number (SC_ZERO_TIME if the
    // transaction never had that phase, e.g. END_RESP ended by a return).
    std::vector<sc_core::sc_time> times(const tlm::tlm_phase& phase) const;
    uint64_t transactions() const { return next_txn_; }
    // Report each violation as SC_ERROR as well (default: only record it).
    void set_fatal(bool on) { fatal_ = on; }

  private:
    struct Open {
        uint64_t txn = 0;
        uint16_t tuser = 0;
        sc_core::sc_time last;
    };
    using Payload = tlm::tlm_generic_payload;

    tlm::tlm_sync_enum nb_transport_fw(Payload& gp, tlm::tlm_phase& phase, sc_core::sc_time& delay);
    tlm::tlm_sync_enum nb_transport_bw(Payload& gp, tlm::tlm_phase& phase, sc_core::sc_time& delay);
    void b_transport(Payload& gp, sc_core::sc_time& delay);
    unsigned transport_dbg(Payload& gp);

    void observe(Payload& gp, const tlm::tlm_phase& phase, const sc_core::sc_time& delay);
    void completed(Payload& gp);
    void violation(const std::string& what);

    std::unordered_map<const Payload*, Open> open_;
    const Payload* request_ = nullptr;   // BEGIN_REQ seen, END_REQ not yet
    const Payload* response_ = nullptr;  // BEGIN_RESP seen, END_RESP not yet
    uint64_t next_txn_ = 0;
    std::vector<Record> log_;
    std::vector<std::string> violations_;
    bool fatal_ = false;
};

}  // namespace mrca::protocol
