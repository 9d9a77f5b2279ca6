// The closed loop (docs/closed_loop.md, docs/design.md "The robot world"): the
// robot world (ODE or kinematic discs, env/world/physics.hpp) as a SystemC
// module, stepped every 1 ms of simulated time inside the kernel, talking to
// the timed accelerator through its world port, or to a software policy
// (software_policy.hpp) that answers at the sample instant. Robot
// time and accelerator time are one clock: a slow accelerator configuration
// delays commands exactly as hardware would.
//
// Two threads in the world module:
//   physics: every 1 ms: (at a control-period boundary: sample every robot,
//            quantise, hand the step to the port thread) -> install a command
//            that arrived strictly before now -> drive every robot (ODE: its
//            wheel controller) -> one physics step -> separation, path
//            length, arrival.
//   port:    sends each step through a protocol::TimedInitiator bound to the
//            accelerator's socket and blocks until the response; physics keeps
//            stepping meanwhile. A response at or after the next period
//            boundary is a deadline miss; a period boundary that finds the
//            previous step still in flight sends nothing (skipped period).
//
// Deterministic: the same scenario and parameters give bit-identical results
// (the world is, the accelerator is, and SystemC schedules the two threads
// the same way every run; nothing reads the wall clock except the progress
// callback).
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <systemc>

#include "env/control/wheel_controller.hpp"
#include "env/scenario/scenario.hpp"
#include "env/cosim/software_policy.hpp"
#include "env/world/contact_log.hpp"
#include "env/world/pair_list.hpp"
#include "env/world/physics.hpp"
#include "tlm/golden/robot_controller.hpp"
#include "tlm/protocol/timed_initiator.hpp"
#include "tlm/system/accelerator.hpp"
#include "tlm/system/architecture.hpp"
#include "tlm/system/trace_recorder.hpp"

namespace mrca::cosim {

struct LoopProgress {
    double t_s = 0, duration_s = 0;  // robot time now, and the limit
    std::size_t arrived = 0, robots = 0;
    uint64_t steps = 0;              // accelerator steps answered
};

struct LoopConfig {
    scenario::Scenario scenario;  // validated (scenario::validate)
    golden::ControllerParams params;
    system::ArchitectureConfig arch;
    // Arrival: within tolerance_m of the target (default: the accelerator's
    // target_tolerance), or within stopped_factor x that while the
    // accelerator's latest command for the robot is "reached" (stop).
    std::optional<double> tolerance_m;
    double stopped_factor = 2.0;
    // The transaction trace records the first trace_steps steps only (0: none),
    // and stops after the step in which it reaches trace_max_events
    // transactions (0: no cap), so that a large scene's default trace stays
    // about 100 MB.
    std::size_t trace_steps = 100;
    std::size_t trace_max_events = 1'000'000;
    // Called at every control-period boundary (for a progress line).
    std::function<void(const LoopProgress&)> progress;
    // The update_unit / collision_unit pools' units (empty: TLM; the RTL
    // twins: rtl::rtl_unit_factories, rtl/bridge/rtl_swap.hpp).
    system::UnitFactories units;
    // The world the robots live in.
    world::WorldKind world = world::WorldKind::ode;
    // A software policy ("orca", "direct") instead of the accelerator; empty:
    // the accelerator. Its parameters come from `params` (software_params()).
    std::string software_policy;
    // The accelerator's commands from the golden model (golden::accelerator_step)
    // at the sample instant instead of the timed model: no cycles, no
    // architecture; the same robot motion whenever the timed answers come
    // within one physics step (docs/closed_loop.md "The golden accelerator").
    bool golden_accelerator = false;
    // orca's symmetry breaking; `noise` draws from the scenario's seed (0 if none).
    OrcaSymmetry orca_symmetry = OrcaSymmetry::turn;
    // The acceleration sent without a scenario `accel`: the velocity change
    // over the last period (false) or 0 (true). A world whose robots hold
    // their velocity between commands always sends 0 (docs/closed_loop.md
    // "Sampling").
    bool zero_acceleration = false;
};

// The software policy's settings for a run: ORCA's time step is the control
// period, its radius the footprint radius, its speed the planner's v_max.
SoftwarePolicyParams software_params(const LoopConfig& config);

// One robot at one control-period boundary (a row of trajectories.csv).
struct TrajectoryRow {
    double t_s = 0;
    int index = 0, id = 0;  // world index, scenario id
    double x = 0, y = 0, heading_rad = 0, vx = 0, vy = 0;
    double ax = 0, ay = 0;  // the acceleration sent (estimated or the scenario's)
    bool sent = false;      // this sample went to the accelerator
    golden::RobotState q;   // what the accelerator saw (when sent)
    bool quantised = false;  // q holds the Q5.11 state (accelerator runs; software policies see doubles)
    bool answered = false;  // its command came back before the end of the run
    double answered_s = 0;  // when the response arrived
    golden::RobotCommand command;  // the answer's flags (a software policy sets reached and avoided)
    double cmd_vx = 0, cmd_vy = 0;  // the answer's velocity, m/s (the accelerator's: its Q5.11 value)
};

struct RobotResult {
    int index = 0, id = 0;
    double start_x = 0, start_y = 0, target_x = 0, target_y = 0;
    double final_x = 0, final_y = 0, final_heading_rad = 0;
    bool reached = false;               // the arrival rule holds at the end of the run
    std::optional<double> arrival_s;    // first physics step at which it held
    bool left_after_arrival = false;    // it held once but not at the end
    double final_distance_m = 0;
    double path_length_m = 0;           // sum of the 1 ms displacements
    double straight_line_m = 0;         // |target - start|
    double min_separation_m = 0;        // to the nearest other robot, whole run (inf: alone)
    bool left_floor = false;
};

struct ContactRecord {
    world::ContactEvent event;
    double x = 0, y = 0;  // midpoint of the pair's pose points when it began
};

struct LoopResult {
    std::vector<TrajectoryRow> rows;  // ordered by time, then robot index
    std::vector<RobotResult> robots;
    std::vector<ContactRecord> contacts;  // the world's contact events
    uint64_t robot_contact_joints = 0;
    double contact_max_depth_m = 0;
    double min_separation_m = 0;          // centre distance, all pairs, every 1 ms (inf: one robot)
    int min_separation_a = -1, min_separation_b = -1;  // world indices
    double min_separation_s = 0;
    double end_s = 0;                     // robot time simulated
    bool stopped_early = false;           // every robot arrived and was stopped
    double tolerance_m = 0, stopped_tolerance_m = 0;
    // accelerator side
    uint64_t steps_sent = 0, steps_answered = 0, failed_steps = 0;
    uint64_t deadline_misses = 0;   // responses at or after the next period boundary
    uint64_t skipped_periods = 0;   // boundaries that found the previous step in flight
    bool in_flight_at_end = false;
    std::vector<uint64_t> latency_cycles;  // per answered step, the scheduler's measure
    std::vector<double> response_s;        // per answered step, port round trip (s)
    golden::StepCounters counters;         // summed over the steps
    uint64_t watchdog_trips = 0;
    // world side
    uint64_t quantisation_saturations = 0;
    uint64_t wheel_clips = 0;          // commands faster than the wheels (clipped by the wheel controller)
    uint64_t wheel_clipped_updates = 0;  // 1 ms controller updates that clipped
    uint64_t motor_clips = 0;          // world::set_wheel_speeds calls that clipped (should be 0)
    uint64_t physics_steps = 0;
    std::size_t separation_rebuilds = 0;  // rebuilds of the separation pair list (diagnostics)
    bool software_policy = false;         // the commands came from a software policy, not the accelerator
    bool golden_accelerator = false;      // the accelerator's commands, from the golden model (no timing)
    std::size_t trace_steps_recorded = 0;
    nlohmann::ordered_json accelerator_report;  // system::latency_report()
    // What each block ran as, "tlm" or "rtl" (system::Accelerator::impl_summary).
    nlohmann::ordered_json impl;
};

// The robot world as a SystemC module. Construct, bind `port()->socket` to
// the accelerator's socket, run the kernel (sc_start()): it stops the kernel
// itself at the end (sc_stop()). Without an accelerator (a software policy in
// the config) there is no port.
class RobotWorld : public sc_core::sc_module {
  public:
    RobotWorld(const sc_core::sc_module_name& name, const LoopConfig& config, const system::Accelerator* accelerator,
               system::TraceRecorder* trace);
    ~RobotWorld() override;

    protocol::TimedInitiator* port() { return port_.get(); }

    bool finished() const { return finished_; }
    // The result, complete once finished().
    LoopResult& result() { return result_; }

  private:
    void physics();
    void port_thread();
    void sample(int64_t period, bool end);
    // A command as the robot gets it, whoever computed it.
    struct Command {
        double vx = 0, vy = 0;
        bool reached = false;
        uint16_t free_steps = 0;
    };
    void install(const std::vector<Command>& commands);
    void answer_in_software(std::size_t row_base, const std::vector<PolicyInput>& in);
    void answer_in_golden(std::size_t row_base, const std::vector<golden::RobotState>& states);
    void add_counters(const golden::StepCounters& k);
    void deliver_now(std::size_t row_base, std::vector<Command> commands);
    std::vector<Command> record_commands(std::size_t row_base, const std::vector<golden::RobotCommand>& commands,
                                         double answered_s);
    void after_step();
    bool everyone_home() const;
    void finish();

    LoopConfig cfg_;
    const system::Accelerator* accelerator_;  // null with a software policy
    system::TraceRecorder* trace_;
    uint64_t traced_steps_ = 0;  // steps answered when the trace stopped recording
    std::unique_ptr<protocol::TimedInitiator> port_;
    std::unique_ptr<SoftwarePolicy> policy_;
    std::unique_ptr<world::Physics> world_;
    std::size_t n_;
    double period_s_;
    int64_t steps_per_period_, periods_;
    double top_speed_;

    // What the loop keeps per robot between physics steps and periods.
    struct RobotTrack {
        bool applied_reached = false;  // the command in force is "reached" (stop)
        bool have_command = false;     // a response has been applied (else: initial velocity)
        double cmd_vx = 0, cmd_vy = 0;  // the velocity the wheels are asked for, m/s
        uint16_t free_steps = 0;        // the applied command's free steps (quantise() sends them back)
        double prev_vx = 0, prev_vy = 0;  // velocity at the previous period boundary (acceleration estimate)
        double last_x = 0, last_y = 0;    // position at the previous physics step (path length)
        double min_d2 = std::numeric_limits<double>::infinity();  // squared distance to the nearest other robot so far
        bool arrived_now = false;         // the arrival rule holds at the latest physics step
    };
    std::vector<RobotTrack> track_;
    // Separation: every pair at t = 0, then the pairs that can still beat a
    // robot's nearest distance so far (env/world/pair_list.hpp).
    world::PairList separation_pairs_;
    std::vector<double> xs_, ys_, reach_;
    bool separation_started_ = false;
    double far2_ = 0;  // squared distance beyond which no arrival tolerance can hold

    // the port
    bool request_pending_ = false, in_flight_ = false;
    std::vector<uint8_t> request_;
    std::size_t request_rows_ = 0;  // index of the request's first row
    sc_core::sc_time request_deadline_;
    sc_core::sc_event go_;
    bool inbox_full_ = false;
    sc_core::sc_time inbox_time_;
    std::vector<Command> inbox_;
    std::size_t inbox_rows_ = 0;
    std::size_t accelerator_steps_before_ = 0;

    bool holds_velocity_ = false;  // acceleration 0: the robots hold their velocity between commands, or zero_acceleration
    bool finished_ = false;
    LoopResult result_;
};

// Elaborates an accelerator sized for the scenario (none for a software
// policy) and the world, runs the kernel to the end of the run, returns the
// result. SystemC elaborates once per process: call this once. Throws
// PolicyUnavailable for orca in a build without RVO2.
LoopResult run_closed_loop(const LoopConfig& config, system::TraceRecorder* trace);

}  // namespace mrca::cosim
