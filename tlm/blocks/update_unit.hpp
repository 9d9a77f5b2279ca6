// The update unit as an approximately-timed TLM-2.0 target (docs/design.md,
// Interfaces). Computes through golden::update_unit on the packed TDATA of
// axis::Unit::update_unit; timing (clock, latency, II) from its
// micro-architecture (tlm/system/architecture.hpp: iterative 8/8, pipelined 4/1).
#pragma once

#include "tlm/golden/update_unit.hpp"
#include "tlm/protocol/timed_target.hpp"

namespace mrca::blocks {

class UpdateUnit : public protocol::TimedTarget {
  public:
    UpdateUnit(const sc_core::sc_module_name& name, const protocol::UnitTiming& timing,
               const golden::UpdateUnitParams& params);
};

}  // namespace mrca::blocks
