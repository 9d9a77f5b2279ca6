// update_unit adapter: the Verilated variants of rtl/src/update_unit.v
// (rtl/CMakeLists.txt lists them) behind AxisPins. No SystemC here.
#include <stdexcept>

#include "Vupdate_unit_iter.h"
#include "Vupdate_unit_iter___024root.h"
#include "Vupdate_unit_iter_f8.h"
#include "Vupdate_unit_iter_f8___024root.h"
#include "Vupdate_unit_pipe.h"
#include "Vupdate_unit_pipe___024root.h"
#include "Vupdate_unit_pipe_f8.h"
#include "Vupdate_unit_pipe_f8___024root.h"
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
    if (t_frac_bits == 0) {
        if (micro_architecture == "iterative")
            return make<Vupdate_unit_iter, Vupdate_unit_iter___024root>("iterative TFracBits=0");
        if (micro_architecture == "pipelined")
            return make<Vupdate_unit_pipe, Vupdate_unit_pipe___024root>("pipelined TFracBits=0");
    }
    if (t_frac_bits == 8) {
        if (micro_architecture == "iterative")
            return make<Vupdate_unit_iter_f8, Vupdate_unit_iter_f8___024root>("iterative TFracBits=8");
        if (micro_architecture == "pipelined")
            return make<Vupdate_unit_pipe_f8, Vupdate_unit_pipe_f8___024root>("pipelined TFracBits=8");
    }
    throw std::invalid_argument("update_unit RTL: no Verilated model for micro-architecture '" + micro_architecture +
                                "' with t_frac_bits " + std::to_string(t_frac_bits) +
                                " (built: iterative and pipelined, t_frac_bits 0 and 8)");
}

}  // namespace mrca::rtl
