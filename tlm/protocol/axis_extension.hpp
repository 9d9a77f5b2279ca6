// AXI4-Stream sideband (TUSER, TLAST) as a TLM-2.0 extension, and how one
// stream transfer maps onto a tlm_generic_payload (docs/interfaces.md).
//
// Payload convention, shared by every initiator, interconnect and target:
//   command        TLM_WRITE_COMMAND (the request beats are written to the unit)
//   address        0: a stream has no address; routing is by socket
//   data array     [request bytes][response bytes]: the initiator writes the
//                  input beats (axis::pack of the request struct) at offset 0;
//                  the target writes the output beats right after them.
//                  data_length = request + response bytes (the target checks it
//                  against its field table: a unit bound to the wrong block
//                  answers TLM_BURST_ERROR_RESPONSE), streaming width =
//                  data_length, no byte enables.
//   response       TLM_OK_RESPONSE once the output beats are written.
//   AxisExtension  TUSER and TLAST of the beat; always present (the memory
//                  manager attaches one to every payload it makes).
#pragma once

#include <cstdint>

#include <tlm>

namespace mrca::protocol {

class AxisExtension final : public tlm::tlm_extension<AxisExtension> {
  public:
    // TUSER: id of the robot the beat belongs to (lets a shared unit's trace
    // and the arbiter's statistics name the client).
    uint16_t tuser = 0;
    // TLAST: every beat is a whole packet, so it is set on every beat.
    bool tlast = true;

    AxisExtension() = default;
    AxisExtension(uint16_t user, bool last) : tuser(user), tlast(last) {}

    tlm::tlm_extension_base* clone() const override { return new AxisExtension(tuser, tlast); }
    void copy_from(const tlm::tlm_extension_base& other) override {
        const auto& o = static_cast<const AxisExtension&>(other);
        tuser = o.tuser;
        tlast = o.tlast;
    }
};

// The extension of a payload, or nullptr if it has none.
inline const AxisExtension* axis_of(const tlm::tlm_generic_payload& gp) {
    return gp.get_extension<AxisExtension>();
}

}  // namespace mrca::protocol
