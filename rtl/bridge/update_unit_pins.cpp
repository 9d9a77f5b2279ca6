// update_unit adapter: the Verilated variants of rtl/src/update_unit.v
// (rtl/variants.cmake lists them) behind AxisPins. No SystemC here.
#include <stdexcept>

#include "mrca_rtl_variants_update_unit.hpp"
#include "rtl/bridge/verilated_pins.hpp"
#include "tlm/protocol/axis_fields.hpp"

namespace mrca::rtl {

namespace {
MRCA_AXIS_PORTS(UpdateUnitPorts, s_axis_state, m_axis_prediction);

template <class Model, class Root>
std::unique_ptr<AxisPins> make(const std::string& variant) {
    return std::make_unique<detail::VerilatedPins<Model, Root, UpdateUnitPorts>>(
        "update_unit " + variant, axis::request_bytes(axis::Unit::update_unit),
        axis::response_bytes(axis::Unit::update_unit));
}
}  // namespace

std::unique_ptr<AxisPins> make_update_unit_pins(const std::string& micro_architecture, unsigned t_frac_bits) {
    const int pipelined = micro_architecture == "pipelined" ? 1 : micro_architecture == "iterative" ? 0 : -1;
#define MRCA_PICK(Model, Root, params, Pipelined, TFracBits)                           \
    if (pipelined == (Pipelined) && t_frac_bits == static_cast<unsigned>(TFracBits)) \
        return make<Model, Root>(micro_architecture + " TFracBits=" + std::to_string(TFracBits));
    MRCA_RTL_VARIANTS_update_unit(MRCA_PICK)
#undef MRCA_PICK
    throw std::invalid_argument("update_unit RTL: no Verilated model for micro-architecture '" + micro_architecture +
                                "' with t_frac_bits " + std::to_string(t_frac_bits) +
                                " (built: " MRCA_RTL_VARIANTS_update_unit_BUILT ")");
}

}  // namespace mrca::rtl
