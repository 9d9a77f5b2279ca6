// Neighbour selection (nbr) as an approximately-timed TLM-2.0 target for a
// step of `robots` robots. One transaction is the whole packet: the request
// holds one s_axis_robot beat per robot (9 bytes each, axis_fields.hpp; the
// parameters are the first beat's, as in the RTL), the response one
// m_axis_neighbours beat per robot (18 bytes each). Computes through
// golden::neighbour_select_all; a list longer than the 8 slots of the field
// tables is an error response, as the RTL cannot hold it.
//
// Timing is the RTL's (docs/rtl_neighbour_select.md) for a consumer that
// takes every result at once, in cycles of n = robots and L distance lanes
// (G = ceil(n / L) groups of rows, the last robot in lane l = n - 1 - (G-1) L):
// END_REQ at the first beat's edge, the result at the last robot's TVALID:
//   latency (n - 1) + 3 + G n + l, II latency + 2 (the next packet's first
//   beat); one lane: n^2 + n + 2 and n^2 + n + 4.
// With the spatial grid (grid_bits > 0, one lane) the timing depends on the
// packet: latency (n - 1) + 3 + sum over robots of (1 + c_i), c_i the robots
// in robot i's 3 x 3 cells (golden::grid_row_pairs), II latency + 2; the
// fixed timing() is then the worst case, every robot in one cell.
#pragma once

#include <cstddef>
#include <cstdint>
#include <utility>

#include "tlm/protocol/timed_target.hpp"

namespace mrca::blocks {

class NeighbourSelect : public protocol::TimedTarget {
  public:
    NeighbourSelect(const sc_core::sc_module_name& name, const sc_core::sc_time& clock_period, std::size_t robots,
                    unsigned lanes = 1, unsigned grid_bits = 0);

    // The timing above for n robots (n >= 1) and L lanes (L >= 1).
    static protocol::UnitTiming timing_for(std::size_t robots, const sc_core::sc_time& clock_period,
                                           unsigned lanes = 1);
    // The grid's timing of one packet (its s_axis_robot beats), cycles:
    // {latency, ii}.
    static std::pair<unsigned, unsigned> grid_timing(const uint8_t* packet, std::size_t bytes, unsigned grid_bits);

    std::size_t robots() const { return robots_; }

  private:
    std::size_t robots_;
};

}  // namespace mrca::blocks
