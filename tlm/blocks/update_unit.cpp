#include "tlm/blocks/update_unit.hpp"

#include "tlm/protocol/axis_fields.hpp"

namespace mrca::blocks {

UpdateUnit::UpdateUnit(const sc_core::sc_module_name& name, const protocol::UnitTiming& timing,
                       const golden::UpdateUnitParams& params)
    : TimedTarget(name, timing, axis::request_bytes(axis::Unit::update_unit),
                  axis::response_bytes(axis::Unit::update_unit),
                  [params, bytes = axis::response_bytes(axis::Unit::update_unit)](const uint8_t* in, std::size_t n,
                                                                                     std::vector<uint8_t>& out) {
                      out.resize(bytes);  // the target's scratch keeps its capacity: no allocation
                      axis::pack_into(golden::update_unit(axis::unpack_update_unit_in(in, n), params), out.data());
                  }) {
    // Private pools' closed form computes the struct the controller holds.
    set_typed_compute<golden::UpdateUnitIn, golden::UpdateUnitOut>([params](const golden::UpdateUnitIn& in) { return golden::update_unit(in, params); });
}

}  // namespace mrca::blocks
