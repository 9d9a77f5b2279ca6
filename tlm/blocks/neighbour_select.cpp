#include "tlm/blocks/neighbour_select.hpp"

#include <stdexcept>
#include <vector>

#include "tlm/golden/neighbour_select.hpp"
#include "tlm/protocol/axis_fields.hpp"

namespace mrca::blocks {

namespace {

std::size_t at_least_one(std::size_t robots) {
    if (robots == 0) throw std::invalid_argument("neighbour_select: a step needs at least one robot");
    return robots;
}

}  // namespace

protocol::UnitTiming NeighbourSelect::timing_for(std::size_t robots, const sc_core::sc_time& clock_period) {
    const std::size_t n = at_least_one(robots);
    // n beats in, n^2 pairs, three pipeline stages (docs/rtl_neighbour_select.md).
    return protocol::UnitTiming{clock_period, static_cast<unsigned>(n * n + n + 2), static_cast<unsigned>(n * n + n + 4)};
}

NeighbourSelect::NeighbourSelect(const sc_core::sc_module_name& name, const sc_core::sc_time& clock_period,
                                 std::size_t robots)
    : TimedTarget(name, timing_for(robots, clock_period),
                  at_least_one(robots) * axis::request_bytes(axis::Unit::neighbour_select),
                  robots * axis::response_bytes(axis::Unit::neighbour_select),
                  [robots](const uint8_t* in, std::size_t n, std::vector<uint8_t>& out) {
                      const std::size_t beat = axis::request_bytes(axis::Unit::neighbour_select);
                      if (n != robots * beat) throw std::invalid_argument("neighbour_select: wrong request size");
                      std::vector<golden::NeighbourPosition> pos;
                      golden::NeighbourSelectParams params;
                      for (std::size_t r = 0; r < robots; ++r) {
                          const axis::NeighbourSelectRobotIn b = axis::unpack_neighbour_select_in(in + r * beat, beat);
                          if (r == 0) params = b.params;
                          pos.push_back(b.position);
                      }
                      out.clear();
                      for (const golden::NeighbourList& l : golden::neighbour_select_all(pos, params)) {
                          const axis::Bytes b = axis::pack(l);  // throws past the 8 slots
                          out.insert(out.end(), b.begin(), b.end());
                      }
                  }),
      robots_(robots) {}

}  // namespace mrca::blocks
