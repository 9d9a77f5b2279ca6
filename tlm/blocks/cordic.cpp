#include "tlm/blocks/cordic.hpp"

#include "tlm/protocol/axis_fields.hpp"

namespace mrca::blocks {

using axis::Unit;

Cordic::Cordic(const sc_core::sc_module_name& name, const protocol::UnitTiming& timing,
               const golden::CordicParams& params)
    : sc_module(name),
      translate("translate", timing, axis::request_bytes(Unit::cordic_translate),
                axis::response_bytes(Unit::cordic_translate),
                [params](const uint8_t* in, std::size_t n, std::vector<uint8_t>& out) {
                    const axis::CordicTranslateIn v = axis::unpack_cordic_translate_in(in, n);
                    out = axis::pack(golden::cordic_translate(v.x, v.y, params));
                }),
      rotate("rotate", timing, axis::request_bytes(Unit::cordic_rotate), axis::response_bytes(Unit::cordic_rotate),
             [params](const uint8_t* in, std::size_t n, std::vector<uint8_t>& out) {
                 const axis::CordicRotateIn v = axis::unpack_cordic_rotate_in(in, n);
                 out = axis::pack(golden::cordic_rotate(v.x, v.y, v.phase, params));
             }) {}

}  // namespace mrca::blocks
