#include "tlm/blocks/velocity_selector.hpp"


#include "tlm/protocol/axis_extension.hpp"
#include "tlm/protocol/axis_fields.hpp"

namespace mrca::blocks {

class VelocitySelector::Cordic final : public golden::CordicPort {
  public:
    Cordic(VelocitySelector& vs, uint16_t tuser) : vs_(vs), tuser_(tuser) {}
    golden::CordicTranslateOut translate(fixed::Fix16_14 x, fixed::Fix16_14 y) override {
        ++vs_.cordic_calls_;
        return vs_.translate.call(axis::CordicTranslateIn{x, y}, tuser_);
    }
    golden::CordicRotateOut rotate(fixed::Fix16_14 x, fixed::Fix16_14 y, fixed::Fix16_13 phase) override {
        ++vs_.cordic_calls_;
        return vs_.rotate.call(axis::CordicRotateIn{x, y, phase}, tuser_);
    }

  private:
    VelocitySelector& vs_;
    uint16_t tuser_;
};

VelocitySelector::VelocitySelector(const sc_core::sc_module_name& name, const protocol::UnitTiming& timing,
                                   const golden::VelocitySelectorParams& params, protocol::MemoryManager* mm)
    : ThreadedTarget(name), translate("translate", mm), rotate("rotate", mm), timing_(timing), params_(params) {
    // The FSM takes a selection at an edge, the next from the cycle its
    // result is handed over (rtl/src/velocity_selector.v).
    set_clock(timing.clock_period, 1);
}

void VelocitySelector::serve(tlm::tlm_generic_payload& gp) {
    const std::size_t req = axis::request_bytes(axis::Unit::velocity_selector);
    const std::size_t resp = axis::response_bytes(axis::Unit::velocity_selector);
    wait(timing_.clock_period * timing_.latency);  // own arithmetic: subtract/compare, format conversion
    if (gp.get_data_length() != req + resp) {
        gp.set_response_status(tlm::TLM_BURST_ERROR_RESPONSE);
        return;
    }
    const protocol::AxisExtension* ext = protocol::axis_of(gp);
    Cordic cordic(*this, ext ? ext->tuser : 0);
    const golden::VelocitySelectorIn in = axis::unpack_velocity_selector_in(gp.get_data_ptr(), req);
    axis::pack_into(golden::velocity_selector(in, params_, cordic), gp.get_data_ptr() + req);
    gp.set_response_status(tlm::TLM_OK_RESPONSE);
}

}  // namespace mrca::blocks
