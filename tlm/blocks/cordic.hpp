// The CORDIC as two AT channels, as PG105 configures one core per function:
// `translate` (s_axis_cartesian -> m_axis_dout: magnitude, phase) and
// `rotate` (s_axis_cartesian + s_axis_phase -> m_axis_dout: x, y). Each
// channel is its own engine with the unit's timing (parallel: latency
// iterations + 2, II 1; word-serial: latency iterations + 2, II iterations).
#pragma once

#include <memory>

#include <systemc>

#include "tlm/golden/cordic.hpp"
#include "tlm/protocol/timed_target.hpp"

namespace mrca::blocks {

class Cordic : public sc_core::sc_module {
  public:
    protocol::TimedTarget translate;
    protocol::TimedTarget rotate;

    Cordic(const sc_core::sc_module_name& name, const protocol::UnitTiming& timing,
           const golden::CordicParams& params);
};

// One channel on its own (rotate: true), as a pool of CORDIC channels holds
// them (tlm/system/accelerator.cpp), named like its RTL twin's.
std::unique_ptr<protocol::TimedTarget> make_cordic_channel(const sc_core::sc_module_name& name, bool rotate,
                                                           const protocol::UnitTiming& timing,
                                                           const golden::CordicParams& params);

}  // namespace mrca::blocks
