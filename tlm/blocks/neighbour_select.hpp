// Neighbour selection (nbr) as an approximately-timed TLM-2.0 target for a
// step of `robots` robots. One transaction is the whole packet: the request
// holds one s_axis_robot beat per robot (9 bytes each, axis_fields.hpp; the
// parameters are the first beat's, as in the RTL), the response one
// m_axis_neighbours beat per robot (18 bytes each). Computes through
// golden::neighbour_select_all; a list longer than the 8 slots of the field
// tables is an error response, as the RTL cannot hold it.
//
// Timing is the RTL's (docs/rtl_neighbour_select.md) for a consumer that
// takes every result at once, in cycles of n = robots: END_REQ at the first
// beat's edge, the result at the last robot's TVALID:
//   latency n^2 + n + 2, II n^2 + n + 4 (the next packet's first beat).
#pragma once

#include <cstddef>

#include "tlm/protocol/timed_target.hpp"

namespace mrca::blocks {

class NeighbourSelect : public protocol::TimedTarget {
  public:
    NeighbourSelect(const sc_core::sc_module_name& name, const sc_core::sc_time& clock_period, std::size_t robots);

    // The timing above for n robots (n >= 1).
    static protocol::UnitTiming timing_for(std::size_t robots, const sc_core::sc_time& clock_period);

    std::size_t robots() const { return robots_; }

  private:
    std::size_t robots_;
};

}  // namespace mrca::blocks
