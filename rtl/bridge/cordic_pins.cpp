// cordic adapter: the Verilated variants of rtl/src/cordic.v (rtl/variants.cmake
// lists them) behind AxisPins, one per function, as the TLM Cordic has one
// channel per function. Rotate joins s_axis_cartesian and s_axis_phase (the
// request's phase bytes drive s_axis_phase). No SystemC here.
#include <stdexcept>

#include "mrca_rtl_variants_cordic.hpp"
#include "rtl/bridge/verilated_pins.hpp"
#include "tlm/protocol/axis_fields.hpp"

namespace mrca::rtl {

namespace {
MRCA_AXIS_PORTS(TranslatePorts, s_axis_cartesian, m_axis_dout);
MRCA_AXIS_JOIN_PORTS(RotatePorts, s_axis_cartesian, s_axis_phase, 2, m_axis_dout);

template <class Model, class Root, class Ports>
std::unique_ptr<AxisPins> make(axis::Unit unit, const std::string& variant) {
    return std::make_unique<detail::VerilatedPins<Model, Root, Ports>>("cordic " + variant, axis::request_bytes(unit),
                                                                       axis::response_bytes(unit));
}
}  // namespace

bool cordic_rtl_built(const golden::CordicParams& p) {
    const golden::CordicParams d;
    return p.iterations == d.iterations && p.guard_bits == d.guard_bits && p.coarse_rotation == d.coarse_rotation &&
           p.gain_compensation == d.gain_compensation;
}

std::unique_ptr<AxisPins> make_cordic_pins(bool rotate, const std::string& micro_architecture,
                                           const golden::CordicParams& p, unsigned rotations_per_stage) {
    const unsigned r = rotations_per_stage;
    if (cordic_rtl_built(p)) {
        const std::string v = std::string(rotate ? "rotate " : "translate ") + micro_architecture +
                              " Iterations=16 GuardBits=13" +
                              (r != 1 ? " RotationsPerStage=" + std::to_string(r) : std::string());
        using axis::Unit;
        const int serial = micro_architecture == "word_serial" ? 1 : micro_architecture == "parallel" ? 0 : -1;
        const int function = rotate ? 1 : 0;
        // A model's ports are its function's (Function is the table's constant).
#define MRCA_PICK(Model, Root, params, Function, Serial, PerStage)                           \
    if constexpr ((Function) == 0) {                                                       \
        if (function == 0 && serial == (Serial) && r == (PerStage))                        \
            return make<Model, Root, TranslatePorts>(Unit::cordic_translate, v);           \
    } else {                                                                               \
        if (function == 1 && serial == (Serial) && r == (PerStage))                        \
            return make<Model, Root, RotatePorts>(Unit::cordic_rotate, v);                 \
    }
        MRCA_RTL_VARIANTS_cordic(MRCA_PICK)
#undef MRCA_PICK
    }
    throw std::invalid_argument("cordic RTL: no Verilated model for micro-architecture '" + micro_architecture +
                                "', rotations_per_stage " + std::to_string(r) + ", iterations " +
                                std::to_string(p.iterations) + ", guard bits " + std::to_string(p.guard_bits) +
                                " (built: parallel with 1 or 4 rotations per stage and word_serial, at the "
                                "defaults: 16 iterations, 13 guard bits, coarse rotation and gain compensation on)");
}

}  // namespace mrca::rtl
