// One unit of a pool behind a small common interface, so that a pool holds
// the TLM block (blocks::UpdateUnit, blocks::CollisionUnit, a channel of
// blocks::Cordic, all protocol::TimedTarget; blocks::VelocitySelector as a
// SelectorUnit) or its RTL twin
// (rtl::RtlUnit, rtl/bridge/rtl_swap.hpp) alike: the same socket, observer
// and stats (issue 5 item 3, docs/bridge.md "Swapping RTL into a run").
// SystemC only: no Verilator header reaches tlm/system.
#pragma once

#include <functional>
#include <memory>
#include <string>

#include <systemc>
#include <tlm>

#include "tlm/golden/robot_controller.hpp"
#include "tlm/protocol/timed_initiator.hpp"
#include "tlm/protocol/timed_target.hpp"
#include "tlm/system/architecture.hpp"
#include "tlm/system/control_plane.hpp"

namespace mrca::system {

class PoolUnit {
  public:
    virtual ~PoolUnit() = default;
    virtual const char* name() const = 0;
    virtual tlm::tlm_target_socket<>& socket() = 0;
    virtual protocol::UnitStats stats() const = 0;
    virtual void set_observer(protocol::TimedTarget::Observer observer) = 0;
    virtual std::string impl() const = 0;  // "tlm", or "rtl" and the Verilated variant
};

// PoolUnit over a module T with socket, set_observer(), and Stats(T&)
// giving its protocol::UnitStats.
template <class T, class Stats>
class PoolUnitOf final : public PoolUnit {
  public:
    PoolUnitOf(std::unique_ptr<T> unit, std::string impl, Stats stats)
        : unit_(std::move(unit)), impl_(std::move(impl)), stats_(std::move(stats)) {}
    const char* name() const override { return unit_->name(); }
    tlm::tlm_target_socket<>& socket() override { return unit_->socket; }
    protocol::UnitStats stats() const override { return stats_(*unit_); }
    void set_observer(protocol::TimedTarget::Observer o) override { unit_->set_observer(std::move(o)); }
    std::string impl() const override { return impl_; }
    T& unit() { return *unit_; }

  private:
    std::unique_ptr<T> unit_;
    std::string impl_;
    Stats stats_;
};

template <class T, class Stats>
std::unique_ptr<PoolUnit> make_pool_unit(std::unique_ptr<T> unit, std::string impl, Stats stats) {
    return std::make_unique<PoolUnitOf<T, Stats>>(std::move(unit), std::move(impl), std::move(stats));
}

enum class PoolBlock { update_unit, collision_unit, cordic_translate, cordic_rotate, velocity_selector };

// A velocity selector of a pool. The TLM block is a CORDIC client itself
// (its initiators join the robot's CORDIC pool); the RTL twin holds its own
// CORDIC cores and has none.
class SelectorUnit : public PoolUnit {
  public:
    virtual uint64_t cordic_calls() const = 0;  // CORDIC operations of its selections so far
    virtual protocol::TimedInitiator* translate_client() = 0;  // nullptr: own cores
    virtual protocol::TimedInitiator* rotate_client() = 0;
};

// Builds one unit of a pool: its instance name, the accelerator clock, the
// architecture's unit entry and the (normalised) controller parameters.
using UnitFactory = std::function<std::unique_ptr<PoolUnit>(PoolBlock block, const char* name, const sc_core::sc_time& clock,
                                                            const UnitConfig& unit, const golden::ControllerParams& params)>;

// Builds one velocity selector: its instance name, the clock, the
// architecture's velocity_selector and cordic entries, the parameters.
using SelectorFactory = std::function<std::unique_ptr<SelectorUnit>(
    const char* name, const sc_core::sc_time& clock, const UnitConfig& selector, const UnitConfig& cordic,
    const golden::ControllerParams& params)>;

// Per pool: empty -> the TLM block. `cordic` builds one channel (block
// cordic_translate or cordic_rotate) of a CORDIC unit.
struct UnitFactories {
    UnitFactory update_unit, collision_unit, cordic;
    SelectorFactory velocity_selector;
    ControlFactory control;  // the scheduler and the controllers
};

}  // namespace mrca::system
