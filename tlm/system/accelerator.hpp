// The whole accelerator (docs/design.md, docs/timing.md): the robot
// controllers (one per robot, or the architecture's shared "controllers"),
// the scheduler with the port towards the world, and the unit pools the
// architecture asks for, each pool behind a round-robin arbiter:
//   per_robot: each controller (and its selectors) owns `count` units;
//   shared:    one pool of `count` units serves every controller.
// CORDIC channels serve the controllers' path planners and the velocity
// selectors; per_robot CORDIC needs per_robot selectors (each robot's
// selectors use that robot's CORDIC pool).
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>
#include <systemc>

#include "tlm/blocks/collision_unit.hpp"
#include "tlm/blocks/cordic.hpp"
#include "tlm/blocks/update_unit.hpp"
#include "tlm/blocks/velocity_selector.hpp"
#include "tlm/golden/robot_controller.hpp"
#include "tlm/protocol/axis_fields.hpp"
#include "tlm/protocol/direct_pool.hpp"
#include "tlm/protocol/memory_manager.hpp"
#include "tlm/protocol/round_robin_arbiter.hpp"
#include "tlm/protocol/unit_target.hpp"
#include "tlm/system/architecture.hpp"
#include "tlm/system/pool_unit.hpp"
#include "tlm/system/control_plane.hpp"
#include "tlm/system/trace_recorder.hpp"

namespace mrca::system {

// One arbiter and the units behind it. A CORDIC pool has two, one per
// function (its unit j is unit j of both).
struct PoolChannel {
    axis::Unit unit;
    std::unique_ptr<protocol::RoundRobinArbiter> arbiter;
    std::vector<std::unique_ptr<protocol::UnitTarget>> units;
    // The closed form of a private pool (its one client times its beats
    // through it), or nullptr: beat by beat.
    std::unique_ptr<protocol::DirectPool> direct;
};
struct UnitPool {
    const char* kind;  // "update_unit", "collision_unit", "velocity_selector", "cordic" (trace process names)
    std::vector<PoolChannel> channels;
};

class Accelerator : public sc_core::sc_module {
  public:
    // trace may be nullptr (no transaction trace). units: per pool, a factory
    // for its units (e.g. the RTL twins, rtl/bridge/rtl_swap.hpp); empty: TLM.
    Accelerator(const sc_core::sc_module_name& name, std::size_t robots, const golden::ControllerParams& params,
                const ArchitectureConfig& arch, TraceRecorder* trace = nullptr, const UnitFactories& units = {});
    ~Accelerator() override;

    // The port towards the world: one step per transaction (step_payload.hpp).
    tlm_utils::simple_target_socket<protocol::UnitTarget>& socket() { return control_->target().socket; }

    std::size_t robots() const { return robots_; }
    // Channels timed in closed form (PoolChannel::direct), of all channels.
    std::size_t direct_channels() const;
    // The scheduler and the controllers: step records, watchdog.
    const ControlPlane& control() const { return *control_; }
    const ArchitectureConfig& architecture() const { return arch_; }
    // What a unit kind runs as: "tlm", or "rtl" and the Verilated variant
    // (UnitTarget::impl of its first unit).
    std::string impl(axis::Unit unit) const;
    // Per block of the accelerator, "tlm" or "rtl" (summary.json's and
    // report.json's "impl").
    nlohmann::ordered_json impl_summary() const;
    sc_core::sc_time clock() const { return clock_; }
    // Every pool: update units, collision units, velocity selectors, CORDIC
    // (a shared CORDIC's selectors' own units last), in that order.
    const std::vector<UnitPool>& pools() const { return pools_; }

  private:
    // One pool: per channel an arbiter (clients[c] on its client side,
    // contested: several controllers) and k units, named base + j + suffix.
    struct ChannelSpec {
        axis::Unit unit;
        const char* suffix;
        std::vector<tlm::tlm_initiator_socket<>*> clients;
    };
    UnitPool& add_pool(const char* kind, const std::string& base, std::vector<ChannelSpec> channels, std::size_t k,
                       bool contested);
    std::unique_ptr<protocol::UnitTarget> make_unit(axis::Unit unit, const char* name);
    void build_pools();
    void try_direct(PoolChannel& channel, tlm::tlm_initiator_socket<>* client);

    golden::ControllerParams params_;
    ArchitectureConfig arch_;
    sc_core::sc_time clock_;
    TraceRecorder* trace_;
    UnitFactories factories_;
    protocol::MemoryManager mm_;
    std::size_t robots_;
    std::unique_ptr<ControlPlane> control_;
    std::vector<UnitPool> pools_;
};

}  // namespace mrca::system
