// collision_unit adapter: the Verilated variants of rtl/src/collision_unit.v
// (rtl/variants.cmake lists them) behind AxisPins. No SystemC here.
#include <stdexcept>

#include "mrca_rtl_variants_collision_unit.hpp"
#include "rtl/bridge/verilated_pins.hpp"
#include "tlm/protocol/axis_fields.hpp"

namespace mrca::rtl {

namespace {
MRCA_AXIS_PORTS(CollisionUnitPorts, s_axis_pair, m_axis_result);

template <class Model, class Root>
std::unique_ptr<AxisPins> make(const std::string& variant) {
    return std::make_unique<detail::VerilatedPins<Model, Root, CollisionUnitPorts>>(
        "collision_unit " + variant, axis::request_bytes(axis::Unit::collision_unit),
        axis::response_bytes(axis::Unit::collision_unit));
}
}  // namespace

std::unique_ptr<AxisPins> make_collision_unit_pins(const std::string& micro_architecture, const std::string& policy,
                                                   unsigned tau_q8_8, unsigned stages) {
    const int pipelined = micro_architecture == "pipelined" ? 1 : micro_architecture == "iterative" ? 0 : -1;
    const int rvo = policy == "rvo" ? 1 : policy == "thesis" ? 0 : -1;
    // The iterative unit has no stages (its variants are built with the default).
    const unsigned want_stages = pipelined == 1 ? stages : 6;
#define MRCA_PICK(Model, Root, params, Pipelined, Policy, TauQ8_8, Stages)                              \
    if (pipelined == (Pipelined) && rvo == (Policy) && tau_q8_8 == static_cast<unsigned>(TauQ8_8) &&   \
        want_stages == static_cast<unsigned>(Stages))                                                 \
        return make<Model, Root>(micro_architecture + " " + policy + " TauQ8_8=" + std::to_string(TauQ8_8) + \
                                 (pipelined == 1 ? " Stages=" + std::to_string(Stages) : std::string()));
    MRCA_RTL_VARIANTS_collision_unit(MRCA_PICK)
#undef MRCA_PICK
    throw std::invalid_argument("collision_unit RTL: no Verilated model for micro-architecture '" +
                                micro_architecture + "', policy '" + policy + "', tau " + std::to_string(tau_q8_8) +
                                " (raw Q8.8)" + (pipelined == 1 ? ", stages " + std::to_string(stages) : std::string()) +
                                " (built: " MRCA_RTL_VARIANTS_collision_unit_BUILT ")");
}

}  // namespace mrca::rtl
