#include "tlm/blocks/collision_unit.hpp"

#include "tlm/protocol/axis_fields.hpp"

namespace mrca::blocks {

CollisionUnit::CollisionUnit(const sc_core::sc_module_name& name, const protocol::UnitTiming& timing,
                             const golden::CollisionUnitParams& params)
    : TimedTarget(name, timing, axis::request_bytes(axis::Unit::collision_unit),
                  axis::response_bytes(axis::Unit::collision_unit),
                  [params, bytes = axis::response_bytes(axis::Unit::collision_unit)](const uint8_t* in, std::size_t n,
                                                                                     std::vector<uint8_t>& out) {
                      out.resize(bytes);  // the target's scratch keeps its capacity: no allocation
                      axis::pack_into(golden::collision_unit(axis::unpack_collision_unit_in(in, n), params), out.data());
                  }) {
    // Private pools' closed form computes the struct the controller holds.
    set_typed_compute<golden::CollisionUnitIn, golden::CollisionUnitOut>([params](const golden::CollisionUnitIn& in) { return golden::collision_unit(in, params); });
}

}  // namespace mrca::blocks
