// collision_unit adapter: the Verilated variants of rtl/src/collision_unit.v
// (rtl/CMakeLists.txt lists them) behind AxisPins. No SystemC here.
#include <stdexcept>

#include "Vcollision_unit_iter_rvo.h"
#include "Vcollision_unit_iter_rvo___024root.h"
#include "Vcollision_unit_iter_thesis.h"
#include "Vcollision_unit_iter_thesis___024root.h"
#include "Vcollision_unit_pipe_rvo.h"
#include "Vcollision_unit_pipe_rvo___024root.h"
#include "Vcollision_unit_pipe_thesis.h"
#include "Vcollision_unit_pipe_thesis___024root.h"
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
constexpr unsigned kBuiltTau = 1024;  // the default horizon, 4 s
}  // namespace

std::unique_ptr<AxisPins> make_collision_unit_pins(const std::string& micro_architecture, const std::string& policy,
                                                   unsigned tau_q8_8) {
    if (tau_q8_8 == kBuiltTau) {
        const std::string v = micro_architecture + " " + policy + " TauQ8_8=1024";
        if (micro_architecture == "iterative" && policy == "thesis")
            return make<Vcollision_unit_iter_thesis, Vcollision_unit_iter_thesis___024root>(v);
        if (micro_architecture == "iterative" && policy == "rvo")
            return make<Vcollision_unit_iter_rvo, Vcollision_unit_iter_rvo___024root>(v);
        if (micro_architecture == "pipelined" && policy == "thesis")
            return make<Vcollision_unit_pipe_thesis, Vcollision_unit_pipe_thesis___024root>(v);
        if (micro_architecture == "pipelined" && policy == "rvo")
            return make<Vcollision_unit_pipe_rvo, Vcollision_unit_pipe_rvo___024root>(v);
    }
    throw std::invalid_argument("collision_unit RTL: no Verilated model for micro-architecture '" +
                                micro_architecture + "', policy '" + policy + "', tau " + std::to_string(tau_q8_8) +
                                " (raw Q8.8; built: iterative and pipelined, thesis and rvo, tau 1024)");
}

}  // namespace mrca::rtl
