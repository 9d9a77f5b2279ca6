// How an accelerator's unit pools get their units: per unit kind, a factory
// that builds a protocol::UnitTarget, the TLM block (the default) or its RTL
// twin (rtl::RtlUnit, rtl/bridge/rtl_swap.hpp); the pool binds and observes
// either alike (docs/bridge.md "Swapping RTL into a run"). SystemC only: no
// Verilator header reaches tlm/system.
#pragma once

#include <functional>
#include <memory>

#include <systemc>

#include "tlm/golden/robot_controller.hpp"
#include "tlm/protocol/axis_fields.hpp"
#include "tlm/protocol/unit_target.hpp"
#include "tlm/system/architecture.hpp"
#include "tlm/system/control_plane.hpp"

namespace mrca::system {

// Builds one unit of a pool: its kind (for a CORDIC unit, the channel:
// cordic_translate or cordic_rotate), its instance name, the accelerator
// clock, the architecture (the unit's entry; a velocity selector's RTL also
// depends on the cordic entry) and the normalised controller parameters.
using UnitFactory = std::function<std::unique_ptr<protocol::UnitTarget>(
    axis::Unit kind, const char* name, const sc_core::sc_time& clock, const ArchitectureConfig& arch,
    const golden::ControllerParams& params)>;

// Per unit kind: empty -> the TLM block.
struct UnitFactories {
    UnitFactory update_unit, collision_unit, cordic, velocity_selector;
    ControlFactory control;  // the scheduler and the controllers
    // true: every beat of every pool goes through the 4-phase protocol. By
    // default a pool with one client, a TLM controller's initiator, and TLM
    // units of fixed timing is timed in closed form (protocol/direct_pool.hpp):
    // the same cycles, values and statistics, without an event per phase.
    bool beat_level = false;
};

}  // namespace mrca::system
