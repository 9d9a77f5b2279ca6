// Picks the Verilated variant for a block's parameters (no SystemC, no
// Verilator headers: the adapters do that).
#include <stdexcept>

#include "rtl/bridge/axis_pins.hpp"
#include "tlm/golden/robot_controller.hpp"

namespace mrca::rtl {

const char* to_string(RtlBlock block) {
    switch (block) {
        case RtlBlock::update_unit: return "update_unit";
        case RtlBlock::collision_unit: return "collision_unit";
        case RtlBlock::cordic_translate: return "cordic_translate";
        case RtlBlock::cordic_rotate: return "cordic_rotate";
        case RtlBlock::velocity_selector: break;
    }
    return "velocity_selector";
}

std::unique_ptr<AxisPins> make_pins(RtlBlock block, const std::string& micro_architecture,
                                    const golden::ControllerParams& params) {
    switch (block) {
        case RtlBlock::update_unit:
            return make_update_unit_pins(micro_architecture, params.um.t_frac_bits);
        case RtlBlock::collision_unit:
            return make_collision_unit_pins(micro_architecture, golden::to_string(params.cd.policy),
                                            params.cd.tau.raw());
        case RtlBlock::cordic_translate:
            return make_cordic_pins(false, micro_architecture, params.cordic);
        case RtlBlock::cordic_rotate:
            return make_cordic_pins(true, micro_architecture, params.cordic);
        case RtlBlock::velocity_selector:
            return make_velocity_selector_pins(micro_architecture, params.vs, params.cordic);
    }
    throw std::invalid_argument("no RTL for this block");
}

}  // namespace mrca::rtl
