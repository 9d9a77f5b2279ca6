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
// With the architecture's controller_schedule "overlapped", the path
// planner's translate and the right-hand rule's batch (golden::
// planner_prefetch) go out beside the prediction, the candidate's UM waits
// only for the robot's own prediction and the pair checks for the barrier.
// Its cycles are those of rtl/src/robot_controller.v (docs/rtl_robot_controller.md).
//
// Shared controllers (the architecture's "controllers" C): controller c
// serves robots c, c + C, c + 2C, ... It reads their states from the
// scheduler's state memory (state_read_cycles before each read burst),
// predicts them all in one update-unit batch, waits for the barrier and then
// runs their control steps one after another (with controller_dispatch
// "next_free", each free controller is granted the next robot not yet taken,
// an edge after it asks). No RTL twin yet.
#pragma once

#include <cstddef>
#include <cstdint>
#include <utility>
#include <vector>

#include <systemc>

#include "tlm/golden/robot_controller.hpp"
#include "tlm/protocol/timed_initiator.hpp"
#include "tlm/system/architecture.hpp"
#include "tlm/system/control_plane.hpp"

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
    sc_core::sc_time all_predicted_at;  // the edge that took the last prediction
    sc_core::sc_event predicted_all;
    sc_core::sc_event all_done;
    // Shared controllers, "next_free" dispatch: the next robot to hand out,
    // the claims not yet granted (when, controller) and each controller's
    // grant (a robot, or kNoRobot).
    static constexpr std::size_t kNoRobot = static_cast<std::size_t>(-1);
    std::size_t next_robot = 0;
    std::vector<std::pair<sc_core::sc_time, std::size_t>> claims;
    std::vector<std::size_t> grant;
};

class RobotController : public sc_core::sc_module {
  public:
    protocol::TimedInitiator um;         // to update units
    protocol::TimedInitiator cd;         // to collision units
    protocol::TimedInitiator vs;         // to velocity selectors
    protocol::TimedInitiator translate;  // to CORDIC translate channels (path planner)
    protocol::TimedInitiator rotate;     // to CORDIC rotate channels (path planner)

    // index: this controller; controllers: how many there are (robots
    // index, index + controllers, ...). One per robot: controllers = n.
    RobotController(const sc_core::sc_module_name& name, std::size_t index, std::size_t controllers,
                    const golden::ControllerParams& params, const ArchitectureConfig& arch,
                    protocol::MemoryManager* mm);

    // Starts this controller on the step in ctx (the scheduler calls it).
    void start(StepContext& ctx);
    // Shared controllers: the robots it ran and its busy time (else zero).
    ControllerStats stats() const { return {name(), robots_run_, busy_}; }

  private:
    class TimedDatapath;
    void run();
    void run_overlapped(StepContext& s);
    void run_shared(StepContext& s);
    void predictor();    // overlapped: the robot's prediction
    void sensor();       // overlapped: the right-hand rule's batch
    void predicted(StepContext& s);  // counts this robot's prediction in
    void issue_wait();   // from a decision edge to the request's earliest handshake
    void result_wait();  // from BEGIN_RESP to the edge that takes and registers the result
    void await_own_prediction();  // overlapped: before the candidate's UM
    void await_barrier();         // before the controller (overlapped: before the candidate pair checks)
    void read_wait();             // shared controllers: a read burst's first word from the state memory
    std::size_t claim_robot(StepContext& s);  // next_free: this controller's next robot, or kNoRobot

    std::size_t index_;
    std::size_t stride_;  // the controllers: this one serves index_, index_ + stride_, ...
    golden::ControllerParams params_;
    sc_core::sc_time clock_;
    sc_core::sc_time issue_time_;  // controller_cycles
    bool overlapped_;
    bool shared_;              // states from the state memory (architecture "controllers")
    bool next_free_;           // controller_dispatch "next_free"
    sc_core::sc_time read_time_;  // state_read_cycles with shared controllers; zero: the states are wires
    StepContext* ctx_ = nullptr;
    sc_core::sc_event start_;
    // Overlapped schedule: the helpers' hand-offs.
    sc_core::sc_event predict_go_, sense_go_, own_predicted_, sensed_;
    bool own_predicted_done_ = false, sensed_done_ = false;
    sc_core::sc_time own_predicted_at_;
    const golden::PlannerPrefetch* prefetch_ = nullptr;
    std::vector<golden::CollisionUnitOut> right_hand_out_;
    uint64_t robots_run_ = 0;
    sc_core::sc_time busy_;
};

}  // namespace mrca::system
