#include "tlm/blocks/cordic.hpp"

#include "tlm/protocol/axis_fields.hpp"

namespace mrca::blocks {

using axis::Unit;

namespace {

std::size_t request_bytes(bool rotate) { return axis::request_bytes(rotate ? Unit::cordic_rotate : Unit::cordic_translate); }
std::size_t response_bytes(bool rotate) { return axis::response_bytes(rotate ? Unit::cordic_rotate : Unit::cordic_translate); }

protocol::TimedTarget::Compute compute(bool rotate, const golden::CordicParams& params) {
    // out: the target's scratch, which keeps its capacity (no allocation).
    const std::size_t bytes = response_bytes(rotate);
    if (rotate)
        return [params, bytes](const uint8_t* in, std::size_t n, std::vector<uint8_t>& out) {
            const axis::CordicRotateIn v = axis::unpack_cordic_rotate_in(in, n);
            out.resize(bytes);
            axis::pack_into(golden::cordic_rotate(v.x, v.y, v.phase, params), out.data());
        };
    return [params, bytes](const uint8_t* in, std::size_t n, std::vector<uint8_t>& out) {
        const axis::CordicTranslateIn v = axis::unpack_cordic_translate_in(in, n);
        out.resize(bytes);
        axis::pack_into(golden::cordic_translate(v.x, v.y, params), out.data());
    };
}

}  // namespace

Cordic::Cordic(const sc_core::sc_module_name& name, const protocol::UnitTiming& timing,
               const golden::CordicParams& params)
    : sc_module(name),
      translate("translate", timing, request_bytes(false), response_bytes(false), compute(false, params)),
      rotate("rotate", timing, request_bytes(true), response_bytes(true), compute(true, params)) {}

std::unique_ptr<protocol::TimedTarget> make_cordic_channel(const sc_core::sc_module_name& name, bool rotate,
                                                           const protocol::UnitTiming& timing,
                                                           const golden::CordicParams& params) {
    return std::make_unique<protocol::TimedTarget>(name, timing, request_bytes(rotate), response_bytes(rotate),
                                                   compute(rotate, params));
}

}  // namespace mrca::blocks
