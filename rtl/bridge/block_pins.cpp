// Picks the Verilated variant for a block's parameters (no SystemC, no
// Verilator headers: the adapters do that).
#include <stdexcept>

#include "rtl/bridge/axis_pins.hpp"
#include "tlm/golden/robot_controller.hpp"

namespace mrca::rtl {

std::unique_ptr<AxisPins> make_pins(axis::Unit block, const std::string& micro_architecture,
                                    const golden::ControllerParams& params, unsigned cordic_rotations_per_stage,
                                    unsigned cd_stages) {
    switch (block) {
        case axis::Unit::update_unit:
            return make_update_unit_pins(micro_architecture, params.um.t_frac_bits);
        case axis::Unit::collision_unit:
            return make_collision_unit_pins(micro_architecture, golden::to_string(params.cd.policy),
                                            params.cd.tau.raw(), cd_stages);
        case axis::Unit::cordic_translate:
            return make_cordic_pins(false, micro_architecture, params.cordic, cordic_rotations_per_stage);
        case axis::Unit::cordic_rotate:
            return make_cordic_pins(true, micro_architecture, params.cordic, cordic_rotations_per_stage);
        case axis::Unit::velocity_selector:
            return make_velocity_selector_pins(micro_architecture, params.vs, params.cordic,
                                               cordic_rotations_per_stage);
        case axis::Unit::neighbour_select: break;  // no transactor yet
    }
    throw std::invalid_argument("no RTL for this block");
}

}  // namespace mrca::rtl
