// One robot's controller (the thesis' "integrator") as a SystemC module.
// Its thread runs golden::robot_controller, the same code as the golden
// model, against a Datapath whose unit operations are AT transactions on the
// initiators below; so the timed model cannot compute anything the golden
// model does not, and its timing is what the units and arbiters make of the
// controller's traffic.
//
// Per step: (1) the robot's own prediction on its update unit (the
// scheduler's "start the update units"), (2) wait for every robot's
// prediction, (3) unless the robot reached its target, the candidate loop.
// Its cycles are those of rtl/src/robot_controller.v (docs/rtl_robot_controller.md).
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include <systemc>

#include "tlm/golden/robot_controller.hpp"
#include "tlm/protocol/timed_initiator.hpp"
#include "tlm/system/architecture.hpp"

namespace mrca::system {

// What the scheduler and the controllers share during one step.
struct StepContext {
    std::vector<golden::RobotState> robots;
    std::vector<bool> reached;
    std::vector<golden::UpdateUnitIn> prediction_in;
    std::vector<golden::UpdateUnitOut> predicted;
    std::vector<golden::RobotCommand> commands;
    golden::StepCounters counters;  // unit operations, summed by the controllers
    std::size_t predictions_pending = 0;
    std::size_t controllers_pending = 0;
    sc_core::sc_event predicted_all;
    sc_core::sc_event all_done;
};

class RobotController : public sc_core::sc_module {
  public:
    protocol::TimedInitiator um;         // to update units
    protocol::TimedInitiator cd;         // to collision units
    protocol::TimedInitiator vs;         // to velocity selectors
    protocol::TimedInitiator translate;  // to CORDIC translate channels (path planner)
    protocol::TimedInitiator rotate;     // to CORDIC rotate channels (path planner)

    RobotController(const sc_core::sc_module_name& name, std::size_t index, const golden::ControllerParams& params,
                    const ArchitectureConfig& arch, protocol::MemoryManager* mm);

    // Starts this controller on the step in ctx (the scheduler calls it).
    void start(StepContext& ctx);

  private:
    class TimedDatapath;
    void run();
    void issue_wait();   // from a decision edge to the request's earliest handshake
    void result_wait();  // from BEGIN_RESP to the edge that takes and registers the result

    std::size_t index_;
    golden::ControllerParams params_;
    sc_core::sc_time clock_;
    sc_core::sc_time issue_time_;  // controller_cycles
    StepContext* ctx_ = nullptr;
    sc_core::sc_event start_;
};

}  // namespace mrca::system
