// The velocity selector as an AT target that is itself an initiator into two
// CORDIC channels (translate, rotate), like the thesis' Rect_to_polar and
// Polar_to_rect around its own arithmetic. One selection at a time (an FSM):
// a request is accepted (END_REQ) at a clock edge when the selector is idle
// (from the cycle after its previous response started, when the RTL hands
// the result over), then it spends
// `latency` cycles of its own plus whatever its CORDIC transactions take, and
// answers (BEGIN_RESP). The arithmetic is golden::velocity_selector, with the
// CORDIC port routed to the two initiators.
#pragma once

#include <systemc>

#include "tlm/golden/velocity_selector.hpp"
#include "tlm/protocol/threaded_target.hpp"
#include "tlm/protocol/timed_initiator.hpp"
#include "tlm/protocol/timed_target.hpp"

namespace mrca::blocks {

class VelocitySelector : public protocol::ThreadedTarget {
  public:
    protocol::TimedInitiator translate;  // to a cordic translate channel
    protocol::TimedInitiator rotate;     // to a cordic rotate channel

    VelocitySelector(const sc_core::sc_module_name& name, const protocol::UnitTiming& timing,
                     const golden::VelocitySelectorParams& params, protocol::MemoryManager* mm = nullptr);

    // Its CORDIC calls so far (through translate and rotate).
    uint64_t inner_operations() const override { return cordic_calls_; }
    const protocol::UnitTiming& timing() const { return timing_; }

  private:
    class Cordic;  // golden::CordicPort over the two initiators
    void serve(tlm::tlm_generic_payload& gp) override;

    protocol::UnitTiming timing_;
    golden::VelocitySelectorParams params_;
    uint64_t cordic_calls_ = 0;
};

}  // namespace mrca::blocks
