// Every Verilated unit variant a build may hold, as (unit, micro-architecture,
// policy): the bridge tests and benches that sweep them all. make_pins()
// throws std::invalid_argument for one that this build did not Verilate.
#pragma once

#include <memory>
#include <vector>

#include "rtl/bridge/axis_pins.hpp"
#include "tlm/golden/robot_controller.hpp"
#include "tlm/protocol/axis_fields.hpp"

namespace mrca::test {

struct RtlVariant {
    axis::Unit unit;
    const char* micro_architecture;  // the selector: its CORDIC's
    golden::Policy policy;
};

inline std::vector<RtlVariant> rtl_variants() {
    std::vector<RtlVariant> v;
    for (golden::Policy p : {golden::Policy::thesis, golden::Policy::rvo}) {
        for (const char* m : {"iterative", "pipelined"}) {
            v.push_back({axis::Unit::update_unit, m, p});
            v.push_back({axis::Unit::collision_unit, m, p});
        }
        for (const char* m : {"parallel", "word_serial"}) {
            if (p == golden::Policy::thesis) {  // the CORDIC does not depend on the policy
                v.push_back({axis::Unit::cordic_translate, m, p});
                v.push_back({axis::Unit::cordic_rotate, m, p});
            }
            v.push_back({axis::Unit::velocity_selector, m, p});
        }
    }
    return v;
}

// The pins of a variant with its policy's default parameters.
inline std::unique_ptr<rtl::AxisPins> make_variant_pins(const RtlVariant& v) {
    golden::ControllerParams p = golden::default_params(v.policy);
    p.normalise();
    return rtl::make_pins(v.unit, v.micro_architecture, p);
}

}  // namespace mrca::test
