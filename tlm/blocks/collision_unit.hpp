// The collision unit as an approximately-timed TLM-2.0 target. Computes
// through golden::collision_unit (policy and tau are configuration); timing
// from its micro-architecture (iterative 10/10, pipelined 6/1).
#pragma once

#include "tlm/golden/collision_unit.hpp"
#include "tlm/protocol/timed_target.hpp"

namespace mrca::blocks {

class CollisionUnit : public protocol::TimedTarget {
  public:
    CollisionUnit(const sc_core::sc_module_name& name, const protocol::UnitTiming& timing,
                  const golden::CollisionUnitParams& params);
};

}  // namespace mrca::blocks
