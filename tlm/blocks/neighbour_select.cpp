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

// The packet's positions and its first beat's parameters.
void unpack_packet(const uint8_t* in, std::size_t bytes, std::vector<golden::NeighbourPosition>& pos,
                   golden::NeighbourSelectParams& params) {
    const std::size_t beat = axis::request_bytes(axis::Unit::neighbour_select);
    pos.clear();
    for (std::size_t r = 0; r * beat < bytes; ++r) {
        const axis::NeighbourSelectRobotIn b = axis::unpack_neighbour_select_in(in + r * beat, beat);
        if (r == 0) params = b.params;
        pos.push_back(b.position);
    }
}

// The grid's slowest packet: every robot in one cell, n + 1 cycles a row.
protocol::UnitTiming grid_worst_case(std::size_t robots, const sc_core::sc_time& clock_period) {
    const std::size_t n = at_least_one(robots);
    const std::size_t latency = (n - 1) + 3 + n * (n + 1);
    return protocol::UnitTiming{clock_period, static_cast<unsigned>(latency), static_cast<unsigned>(latency + 2)};
}

}  // namespace

std::pair<unsigned, unsigned> NeighbourSelect::grid_timing(const uint8_t* packet, std::size_t bytes,
                                                           unsigned grid_bits) {
    std::vector<golden::NeighbourPosition> pos;
    golden::NeighbourSelectParams params;
    unpack_packet(packet, bytes, pos, params);
    const std::size_t n = at_least_one(pos.size());
    // n beats in, then per row a start cycle and its cells' robots, three
    // pipeline stages (docs/rtl_neighbour_select.md "The spatial grid").
    std::size_t walk = 0;
    for (std::size_t c : golden::grid_row_pairs(pos, params, grid_bits)) walk += 1 + c;
    const std::size_t latency = (n - 1) + 3 + walk;
    return {static_cast<unsigned>(latency), static_cast<unsigned>(latency + 2)};
}

protocol::UnitTiming NeighbourSelect::timing_for(std::size_t robots, const sc_core::sc_time& clock_period,
                                                 unsigned lanes) {
    const std::size_t n = at_least_one(robots);
    if (lanes == 0) throw std::invalid_argument("neighbour_select: lanes must be at least 1");
    // n beats in, G rows of n pairs, three pipeline stages, then the last
    // group's lanes one a cycle (docs/rtl_neighbour_select.md).
    const std::size_t groups = (n + lanes - 1) / lanes;
    const std::size_t last_lane = n - 1 - (groups - 1) * lanes;
    const std::size_t latency = (n - 1) + 3 + groups * n + last_lane;
    return protocol::UnitTiming{clock_period, static_cast<unsigned>(latency), static_cast<unsigned>(latency + 2)};
}

NeighbourSelect::NeighbourSelect(const sc_core::sc_module_name& name, const sc_core::sc_time& clock_period,
                                 std::size_t robots, unsigned lanes, unsigned grid_bits)
    : TimedTarget(name,
                  grid_bits == 0 ? timing_for(robots, clock_period, lanes) : grid_worst_case(robots, clock_period),
                  at_least_one(robots) * axis::request_bytes(axis::Unit::neighbour_select),
                  robots * axis::response_bytes(axis::Unit::neighbour_select),
                  [robots](const uint8_t* in, std::size_t n, std::vector<uint8_t>& out) {
                      const std::size_t beat = axis::request_bytes(axis::Unit::neighbour_select);
                      if (n != robots * beat) throw std::invalid_argument("neighbour_select: wrong request size");
                      std::vector<golden::NeighbourPosition> pos;
                      golden::NeighbourSelectParams params;
                      unpack_packet(in, n, pos, params);
                      out.clear();
                      for (const golden::NeighbourList& l : golden::neighbour_select_all(pos, params)) {
                          const axis::Bytes b = axis::pack(l);  // throws past the 8 slots
                          out.insert(out.end(), b.begin(), b.end());
                      }
                  }),
      robots_(robots) {
    if (grid_bits != 0) {
        if (lanes != 1) throw std::invalid_argument("neighbour_select: the grid has one lane");
        golden::grid_cell_shift(golden::NeighbourSelectParams{}, grid_bits);  // throws on a bad grid_bits
        set_timing_of([grid_bits](const uint8_t* in, std::size_t n) { return grid_timing(in, n, grid_bits); });
    }
}

}  // namespace mrca::blocks
