// One control step of the whole accelerator, for N robots (thesis 3.2.4-3.2.7).
//
// scheduler: target checker for every robot; update units predict every
//            robot's state with its current velocity (zero once it reached);
//            then one robot controller per robot that has not reached.
// robot controller (the thesis "integrator"), robot i:
//   preferred velocity
//     thesis: the current velocity, or the path planner's after K
//             collision-free steps;
//     rvo:    the path planner's, biased right while another robot is close
//             ahead (sensed by the collision unit: overlap with r2 = near^2
//             and approaching along the bearing to the target).
//   candidate loop, at most max_iterations selector calls:
//     UM(candidate) -> CD against every other robot -> collision? -> VS -> ...
//     thesis: the CD sees robot i's predicted candidate state against robot
//             j's prediction;
//     rvo:    reciprocal: relative velocity 2 v' - v_i - v_j (v_i, v_j the
//             predictions with current velocities); against a robot that has
//             reached its target (it will not move) the plain v' - v_j.
//     the CD's r2 is r2, or r2_reached against a robot that has reached its
//     target (rvo: a smaller margin, so robots pass between parked ones);
//     rvo: at most r2_levels[k] for a candidate at speed level k < speeds.
//   no candidate free within the bound: safe fallback, stop (counted).
//   rvo detour: a robot that has stopped short of its target (the stop
//     candidate or the fallback) for wait_steps steps in a row heads
//     detour_bias right of its target (instead of the right-hand rule's
//     bias) for the next detour_steps steps, then aims at its target again.
//     A crowd in which every robot waits for the others turns into a
//     roundabout. The count travels in free_steps (rvo: steps waited).
//   rvo make way (make_way.enabled; off by default): a robot at its target
//     steps aside for a robot on a detour whose way it stands in, instead of
//     idling. One CD batch senses every other robot j: j as robot 1 at its
//     sampled position moving along its planner offset (its line to its
//     target), me as robot 2 standing still, r2 = make_way.line_r2; j is in
//     my way when j has not reached and is detouring, and the unit answers
//     approaching (I am ahead of j), in_cone (j's line passes within
//     line_r2 of me) and r_sq < make_way.reach_r2 (within reach). For the
//     first such j (increasing j): one CD call with j moving at its offset
//     turned 90 degrees left (approaching: I am left of its line); the
//     translate of j's offset (its bearing); then the ordinary rvo step
//     towards a point make_way.offset metres aside, square to j's line on
//     my side: the planner's rotate with distance `offset` and the bearing
//     turned 90 degrees, and the candidate search. Its command has
//     made_way set, reached clear, free_steps unchanged; the scheduler still
//     predicts it as standing still. No j in the way: the idle command.
//     With make way, a robot that backs off (its candidate heads a quarter
//     turn or more from its preferred velocity) counts that step as waited,
//     as it counts a stop: one that shuttles to and fro in front of a parked
//     robot then starts its detour, and the parked robot makes way.
//   neighbours: the CD checks candidates against robot i's neighbours only
//     (neighbour_select.hpp: the k nearest within a radius, from the sampled
//     positions), in id order; the defaults select every other robot.
//
// The algorithm is written once, against the Datapath interface: the golden
// Datapath evaluates each unit at once; the timed model's issues transactions.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "tlm/fixed/formats.hpp"
#include "tlm/golden/collision_unit.hpp"
#include "tlm/golden/cordic.hpp"
#include "tlm/golden/neighbour_select.hpp"
#include "tlm/golden/path_planner.hpp"
#include "tlm/golden/update_unit.hpp"
#include "tlm/golden/velocity_selector.hpp"

namespace mrca::golden {

// The rvo default of ControllerParams::r2_levels (4 speed levels).
inline std::vector<fixed::Q10_22> rvo_r2_levels() {
    return {fixed::Q10_22::from_raw(241592), fixed::Q10_22::from_raw(251761), fixed::Q10_22::from_raw(305765),
            fixed::Q10_22::from_raw(365009)};
}

// rvo make way (see above). Defaults: within 0.6 m ahead of a detouring
// robot and within 0.35 m of its line; step 0.2 m aside (at the planner's
// gain of 1/s, 0.2 m/s).
struct MakeWayParams {
    bool enabled = false;
    fixed::Q10_22 reach_r2 = fixed::Q10_22::from_raw(1509949);  // (0.6 m)^2
    fixed::Q10_22 line_r2 = fixed::Q10_22::from_raw(513802);    // (0.35 m)^2
    fixed::Q5_11 offset = fixed::Q5_11::from_raw(410);          // 0.2 m; raw [1, 4095] (times 8 fits Fix16_14)
};

struct ControllerParams {
    Policy policy = Policy::rvo;
    uint16_t t = 26;                   // UM prediction time (raw)
    UpdateUnitParams um{8};            // t_frac_bits: rvo default 26/256 s = one 0.1 s period
    fixed::Q10_22 r2 = fixed::Q10_22::from_raw(429496);  // (0.32 m)^2: 0.22 m + margin
    // Against a robot that has reached its target: it stands still, so only
    // my own latency and tracking error need a margin. (0.29 m)^2.
    fixed::Q10_22 r2_reached = fixed::Q10_22::from_raw(352741);
    // rvo: the radius^2 against a candidate slower than the preferred speed.
    // Entry k is speed level k of vs.rvo.speeds (0: the stop; k: k/speeds of
    // the preferred speed), k < speeds; the preferred speed has r2. A slow
    // candidate needs less of the margin, which covers the distance the
    // wheels lag behind a command and grows with speed. Each pair takes the
    // smaller of its level's and r2 (r2_reached against a parked robot).
    // Empty: r2 at every speed. Defaults: 0.24 m stopping, then 0.245,
    // 0.27 and 0.295 m at a quarter, a half and three quarters.
    std::vector<fixed::Q10_22> r2_levels = rvo_r2_levels();
    CollisionUnitParams cd;            // policy copied from `policy` by normalise()
    CordicParams cordic;
    VelocitySelectorParams vs;         // policy copied from `policy` by normalise()
    PathPlannerParams planner;
    fixed::Q5_11 target_tolerance = fixed::Q5_11::from_raw(102);  // 5 cm
    uint16_t free_steps_k = 8;         // thesis: path planner after K collision-free steps
    uint16_t max_iterations = 80;      // selector calls per robot per step
    uint16_t candidates_per_batch = 1; // rvo candidates checked together (timing only)
    bool right_hand_rule = true;       // rvo only
    uint16_t wait_steps = 5;           // rvo: steps stopped before a detour (0: never, free_steps as thesis)
    uint16_t detour_steps = 10;        // rvo: steps of a detour (heading planner.detour_bias)
    fixed::Q10_22 near_r2 = fixed::Q10_22::from_raw(1u << 22);  // (1 m)^2, right-hand rule range
    NeighbourSelectParams nbr;         // candidates checked against these robots (default: all)
    MakeWayParams make_way;            // rvo: a robot at its target steps aside (default off)

    // Copies `policy` into the sub-blocks' parameters.
    void normalise() {
        cd.policy = policy;
        vs.policy = policy;
    }
};

// Defaults of each policy: thesis = the thesis' constants (t = 1 s, R = 0.22 m,
// K = 8); rvo = ours.
ControllerParams default_params(Policy policy);

struct RobotState {
    fixed::Q5_11 x, y, vx, vy, ax, ay;  // sampled state
    fixed::Q5_11 tx, ty;                // target
    // thesis: collision-free steps so far (path planner after K);
    // rvo: steps waited (stopped short of the target) in a row, then
    // wait_steps .. wait_steps + detour_steps - 1 during a detour
    // (wait_steps 0: no detour, and the collision-free count as thesis).
    uint16_t free_steps = 0;
};

struct RobotCommand {
    fixed::Q5_11 vx, vy;     // commanded velocity, m/s
    bool reached = false;    // target checker: robot stopped at its target
    bool avoided = false;    // the preferred velocity collided; the selector found another
    bool fallback = false;   // no free candidate within the bound: stop
    bool biased = false;     // rvo right-hand rule applied
    bool overflow = false;   // some result saturated while computing this command
    bool made_way = false;   // rvo make way: a robot at its target stepping aside
    uint16_t iterations = 0; // selector calls
    uint16_t free_steps = 0; // the updated count (RobotState::free_steps)
};

struct StepCounters {
    uint64_t iterations = 0;  // selector calls, all robots
    uint64_t fallbacks = 0;
    uint64_t overflows = 0;   // commands or predictions with a saturated result
    uint64_t reached = 0;
    uint64_t avoided = 0;
    uint64_t um_ops = 0, cd_ops = 0, vs_ops = 0, cordic_ops = 0;  // unit transactions
};

struct StepResult {
    std::vector<RobotCommand> commands;
    StepCounters counters;
};

// The units the controllers run on. A batch call holds independent
// operations that hardware may run concurrently; results come back in order.
class Datapath : public CordicPort {
  public:
    virtual void update_units(const UpdateUnitIn* in, UpdateUnitOut* out, std::size_t n) = 0;
    virtual void collision_units(const CollisionUnitIn* in, CollisionUnitOut* out, std::size_t n) = 0;
    virtual void velocity_selectors(const VelocitySelectorIn* in, VelocitySelectorOut* out,
                                    std::size_t n) = 0;
    // Called before each batch of candidate pair checks, the first calls that
    // read the other robots' predictions (a controller that runs ahead of
    // the prediction barrier waits here); a no-op by default.
    virtual void before_pair_checks() {}
};

// The calls robot i's controller makes before it reads any prediction, in
// its order: the path planner's translate (when the planner runs) and the
// rvo right-hand rule's batch (every other robot's sampled state against
// mine). A robot at its target prefetches nothing (make way runs after the
// barrier). An overlapped controller schedule (docs/timing.md) issues them
// beside the prediction; robot_controller() makes exactly these calls.
struct PlannerPrefetch {
    bool translate = false;
    fixed::Fix16_14 translate_x, translate_y;
    std::vector<CollisionUnitIn> right_hand;  // empty: no right-hand-rule batch
};
PlannerPrefetch planner_prefetch(std::size_t i, const std::vector<RobotState>& robots,
                                 const std::vector<bool>& reached, const ControllerParams& p);

// The golden datapath: each unit's golden function, called at once, counted.
class GoldenDatapath final : public Datapath {
  public:
    explicit GoldenDatapath(const ControllerParams& p);
    void update_units(const UpdateUnitIn* in, UpdateUnitOut* out, std::size_t n) override;
    void collision_units(const CollisionUnitIn* in, CollisionUnitOut* out, std::size_t n) override;
    void velocity_selectors(const VelocitySelectorIn* in, VelocitySelectorOut* out,
                            std::size_t n) override;
    CordicTranslateOut translate(fixed::Fix16_14 x, fixed::Fix16_14 y) override;
    CordicRotateOut rotate(fixed::Fix16_14 x, fixed::Fix16_14 y, fixed::Fix16_13 phase) override;

    // Adds this datapath's operation counts to c and clears them.
    void drain_counts(StepCounters& c);

  private:
    ControllerParams p_;
    GoldenCordic cordic_;
    StepCounters counts_;
};

// --- the scheduler's pieces, used by the golden step and the timed model ---

// Target checker for every robot.
std::vector<bool> check_targets(const std::vector<RobotState>& robots, const ControllerParams& p);

// The update-unit inputs of the scheduler's prediction (current velocity; zero
// velocity and acceleration for a robot that reached its target).
std::vector<UpdateUnitIn> prediction_inputs(const std::vector<RobotState>& robots,
                                            const std::vector<bool>& reached, const ControllerParams& p);

// Robot i's controller, given every robot's state, prediction and reached flag.
RobotCommand robot_controller(std::size_t i, const std::vector<RobotState>& robots,
                              const std::vector<UpdateUnitOut>& predicted,
                              const std::vector<bool>& reached, const ControllerParams& p, Datapath& dp);

// The whole step (scheduler + all controllers) on one datapath.
StepResult accelerator_step(const std::vector<RobotState>& robots, const ControllerParams& p, Datapath& dp);
// Convenience: the whole step on the golden datapath.
StepResult accelerator_step(const std::vector<RobotState>& robots, const ControllerParams& p);

}  // namespace mrca::golden
