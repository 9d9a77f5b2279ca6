// The whole control step: avoidance, steering, bounds, and invariance to the
// batch size. Several tests close the loop kinematically (a robot moves at
// exactly its command for one 0.1 s period), which is the cheapest check that
// the commands really keep robots apart and bring them home.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <set>

#include "tlm/golden/robot_controller.hpp"

using namespace mrca::golden;
using mrca::fixed::Overflow;
using mrca::fixed::Q5_11;

namespace {

Q5_11 q(int v) { return Q5_11::from_raw(static_cast<int16_t>(v)); }
Q5_11 m(double metres) { Overflow o; return mrca::fixed::metres(metres, o); }

struct Body {
    double x, y, tx, ty, vx = 0, vy = 0;
};

struct LoopResult {
    double min_separation = 1e9;
    bool all_reached = false;
    int steps = 0;
    uint64_t fallbacks = 0;
};

// Kinematic closed loop: sample, quantise, step the accelerator, move.
LoopResult run_loop(std::vector<Body> bodies, const ControllerParams& p, int max_steps) {
    LoopResult r;
    std::vector<uint16_t> free_steps(bodies.size(), 0);
    for (r.steps = 0; r.steps < max_steps; ++r.steps) {
        std::vector<RobotState> s;
        for (std::size_t i = 0; i < bodies.size(); ++i) {
            const Body& b = bodies[i];
            s.push_back({m(b.x), m(b.y), m(b.vx), m(b.vy), q(0), q(0), m(b.tx), m(b.ty), free_steps[i]});
        }
        const StepResult out = accelerator_step(s, p);
        r.fallbacks += out.counters.fallbacks;
        if (out.counters.reached == bodies.size()) { r.all_reached = true; break; }
        for (std::size_t i = 0; i < bodies.size(); ++i) {
            Body& b = bodies[i];
            b.vx = out.commands[i].vx.raw() / 2048.0;
            b.vy = out.commands[i].vy.raw() / 2048.0;
            b.x += b.vx * 0.1;
            b.y += b.vy * 0.1;
            free_steps[i] = out.commands[i].free_steps;
        }
        for (std::size_t i = 0; i < bodies.size(); ++i)
            for (std::size_t j = i + 1; j < bodies.size(); ++j)
                r.min_separation = std::min(r.min_separation, std::hypot(bodies[i].x - bodies[j].x, bodies[i].y - bodies[j].y));
    }
    return r;
}

RobotState at(double x, double y, double vx, double vy, double tx, double ty) {
    return {m(x), m(y), m(vx), m(vy), q(0), q(0), m(tx), m(ty), 0};
}

double bearing_deg(double x, double y) { return std::atan2(y, x) * 180.0 / M_PI; }

}  // namespace

TEST(RobotController, HeadOnRvoPairAvoidsAtTheFirstStep) {
    const ControllerParams p = default_params(Policy::rvo);
    const std::vector<RobotState> s = {at(-1, 0, 0.4, 0, 2, 0), at(1, 0, -0.4, 0, -2, 0)};
    const StepResult r = accelerator_step(s, p);
    for (const RobotCommand& c : r.commands) {
        EXPECT_TRUE(c.avoided) << "driving straight at each other must be rejected";
        EXPECT_FALSE(c.fallback);
    }
    // Both turn the same way (right), so their paths separate.
    EXPECT_LT(r.commands[0].vy.raw(), 0);
    EXPECT_GT(r.commands[1].vy.raw(), 0);
}

TEST(RobotController, HeadOnRvoPairPassesWithoutContactAndBothArrive) {
    const LoopResult r = run_loop({{-2, 0, 2, 0}, {2, 0, -2, 0}}, default_params(Policy::rvo), 400);
    EXPECT_TRUE(r.all_reached) << "after " << r.steps << " steps";
    EXPECT_GT(r.min_separation, 0.22) << "closer than the sum of the robots' radii";
}

TEST(RobotController, FourCrossingRobotsUnderRvoKeepApartAndArrive) {
    const LoopResult r = run_loop({{-2, 0, 2, 0}, {2, 0, -2, 0}, {0, -2, 0, 2}, {0, 2, 0, -2}},
                                  default_params(Policy::rvo), 600);
    EXPECT_TRUE(r.all_reached) << "after " << r.steps << " steps";
    EXPECT_GT(r.min_separation, 0.22);
}

TEST(RobotController, EightRobotsSwappingOnACircleUnderRvoKeepApartAndArrive) {
    std::vector<Body> ring;
    for (int k = 0; k < 8; ++k) {
        const double a = k * M_PI / 4;
        ring.push_back({3 * std::cos(a), 3 * std::sin(a), -3 * std::cos(a), -3 * std::sin(a)});
    }
    const LoopResult r = run_loop(ring, default_params(Policy::rvo), 1200);
    EXPECT_TRUE(r.all_reached) << "after " << r.steps << " steps";
    EXPECT_GT(r.min_separation, 0.22);
}

TEST(RobotController, FarApartRobotsAreCommandedStraightAtTheirTargets) {
    // The thesis' cone reaches to infinity and ignores direction, so for it the
    // robots must also move in parallel; rvo needs only distance.
    const std::vector<RobotState> crossing = {at(-8, -8, 0, 0, -3, -5), at(8, 8, 0, 0, 2, 8), at(8, -8, 0, 0, 8, -14)};
    const std::vector<RobotState> parallel = {at(-8, -8, 0, 0, -5, -7), at(8, 8, 0, 0, 11, 9), at(8, -8, 0, 0, 11, -7)};
    for (Policy policy : {Policy::rvo, Policy::thesis}) {
        ControllerParams p = default_params(policy);
        std::vector<RobotState> s = policy == Policy::rvo ? crossing : parallel;
        // thesis: planner active (rvo's free_steps count waits: 0, no detour)
        if (policy == Policy::thesis)
            for (RobotState& r : s) r.free_steps = p.free_steps_k;
        const StepResult out = accelerator_step(s, p);
        for (std::size_t i = 0; i < s.size(); ++i) {
            const RobotCommand& c = out.commands[i];
            const double want = bearing_deg(s[i].tx.raw() - s[i].x.raw(), s[i].ty.raw() - s[i].y.raw());
            EXPECT_NEAR(bearing_deg(c.vx.raw(), c.vy.raw()), want, 0.5) << to_string(policy) << " robot " << i;
            EXPECT_NEAR(std::hypot(c.vx.raw(), c.vy.raw()), p.planner.v_max.raw(), 3.0) << "far away: top speed";
            EXPECT_FALSE(c.avoided);
            EXPECT_EQ(c.iterations, 0);
        }
    }
}

TEST(RobotController, PlannerSlowsDownNearTheTarget) {
    const ControllerParams p = default_params(Policy::rvo);
    const StepResult out = accelerator_step({at(0, 0, 0, 0, 0.2, 0)}, p);
    // speed = gain * distance = 1/s * 0.2 m.
    EXPECT_NEAR(out.commands[0].vx.raw() / 2048.0, 0.2, 0.003);
    EXPECT_NEAR(out.commands[0].vy.raw() / 2048.0, 0.0, 0.003);
}

TEST(RobotController, RobotAtItsTargetIsCommandedToStop) {
    for (Policy policy : {Policy::rvo, Policy::thesis}) {
        const ControllerParams p = default_params(policy);
        const StepResult out = accelerator_step({at(1, 1, 0.3, 0.1, 1.02, 1.03), at(5, 5, 0, 0, 1, 1)}, p);
        EXPECT_TRUE(out.commands[0].reached);
        EXPECT_EQ(out.commands[0].vx.raw(), 0);
        EXPECT_EQ(out.commands[0].vy.raw(), 0);
        EXPECT_FALSE(out.commands[1].reached);
        EXPECT_EQ(out.counters.reached, 1u);
    }
}

// Two robots 0.62 m apart, robot 0 heading for the middle of the gap (0.31 m
// from each): (0.32 m)^2 against a moving robot does not fit, (0.29 m)^2
// against a parked one (at its target) does.
TEST(RobotController, RvoPassesBetweenParkedRobotsWithR2ReachedButNotBetweenStandingOnes) {
    const ControllerParams p = default_params(Policy::rvo);
    const std::vector<RobotState> parked = {at(-1.5, 0.31, 0, 0, 2, 0.31), at(0, 0, 0, 0, 0, 0),
                                            at(0, 0.62, 0, 0, 0, 0.62)};
    const StepResult through = accelerator_step(parked, p);
    EXPECT_TRUE(through.commands[1].reached);
    EXPECT_TRUE(through.commands[2].reached);
    EXPECT_FALSE(through.commands[0].avoided);
    EXPECT_FALSE(through.commands[0].biased);
    EXPECT_EQ(through.commands[0].vx.raw(), p.planner.v_max.raw());  // straight on at top speed
    EXPECT_EQ(through.commands[0].vy.raw(), 0);

    ControllerParams one_radius = p;
    one_radius.r2_reached = p.r2;
    EXPECT_TRUE(accelerator_step(parked, one_radius).commands[0].avoided);

    // The same two robots standing still but not at their targets: r2.
    std::vector<RobotState> standing = parked;
    standing[1].tx = standing[2].tx = m(5);
    const StepResult around = accelerator_step(standing, p);
    EXPECT_FALSE(around.commands[1].reached);
    EXPECT_TRUE(around.commands[0].avoided);
}

TEST(RobotController, ThesisSelectorLoopStopsAtTheIterationBoundAndFallsBackToStop) {
    // Overlapping robots always "collide" under the thesis policy: no candidate can be free.
    ControllerParams p = default_params(Policy::thesis);
    p.max_iterations = 5;
    const StepResult out = accelerator_step({at(0, 0, 0.2, 0, 5, 0), at(0.1, 0, 0, 0, -5, 0)}, p);
    for (const RobotCommand& c : out.commands) {
        EXPECT_TRUE(c.fallback);
        EXPECT_EQ(c.iterations, 5);
        EXPECT_EQ(c.vx.raw(), 0);
        EXPECT_EQ(c.vy.raw(), 0);
        EXPECT_EQ(c.free_steps, 0);
    }
    EXPECT_EQ(out.counters.fallbacks, 2u);
    EXPECT_EQ(out.counters.vs_ops, 10u);
}

TEST(RobotController, RvoWithoutSelectorBudgetFallsBackWhenThePreferredVelocityCollides) {
    ControllerParams p = default_params(Policy::rvo);
    p.max_iterations = 0;
    const StepResult out = accelerator_step({at(-1, 0, 0.4, 0, 2, 0), at(1, 0, -0.4, 0, -2, 0)}, p);
    EXPECT_TRUE(out.commands[0].fallback);
    EXPECT_EQ(out.commands[0].iterations, 0);
    EXPECT_EQ(out.counters.vs_ops, 0u);
}

TEST(RobotController, ThesisCountsCollisionFreeStepsAndSteersAfterK) {
    ControllerParams p = default_params(Policy::thesis);
    // Moving away from its target, alone: keeps its velocity until K free steps.
    RobotState s = at(0, 0, -0.2, 0, 3, 0);
    s.free_steps = static_cast<uint16_t>(p.free_steps_k - 1);
    StepResult out = accelerator_step({s}, p);
    EXPECT_EQ(out.commands[0].vx.raw(), s.vx.raw()) << "before K: current velocity kept";
    EXPECT_EQ(out.commands[0].free_steps, p.free_steps_k);
    s.free_steps = out.commands[0].free_steps;
    out = accelerator_step({s}, p);
    EXPECT_GT(out.commands[0].vx.raw(), 0) << "after K: steered back towards the target";
}

TEST(RobotController, RightHandRuleBiasesOnlyWhenSomeoneIsCloseAhead) {
    const ControllerParams p = default_params(Policy::rvo);
    // Robot 1 is 0.8 m ahead of robot 0 on its way; robot 2 is 0.8 m behind robot 3.
    const StepResult ahead = accelerator_step({at(0, 0, 0, 0, 5, 0), at(0.8, 0.3, 0, 0, 0.8, 0.3)}, p);
    EXPECT_TRUE(ahead.commands[0].biased);
    const StepResult behind = accelerator_step({at(0, 0, 0, 0, 5, 0), at(-0.8, 0, 0, 0, -0.8, 0)}, p);
    EXPECT_FALSE(behind.commands[0].biased);
    const StepResult far = accelerator_step({at(0, 0, 0, 0, 5, 0), at(1.5, 0, 0, 0, 1.5, 0)}, p);
    EXPECT_FALSE(far.commands[0].biased);
}

TEST(RobotController, CandidatesPerBatchChangesNoCommand) {
    std::mt19937 rng(21);
    std::uniform_real_distribution<double> pos(-3, 3), vel(-0.4, 0.4);
    ControllerParams p1 = default_params(Policy::rvo);
    for (int n = 0; n < 300; ++n) {
        std::vector<RobotState> s;
        for (int i = 0; i < 5; ++i) s.push_back(at(pos(rng), pos(rng), vel(rng), vel(rng), pos(rng), pos(rng)));
        const StepResult a = accelerator_step(s, p1);
        for (uint16_t batch : {2, 7, 65}) {
            ControllerParams pb = p1;
            pb.candidates_per_batch = batch;
            const StepResult b = accelerator_step(s, pb);
            for (std::size_t i = 0; i < s.size(); ++i) {
                ASSERT_EQ(a.commands[i].vx.raw(), b.commands[i].vx.raw()) << "seed 21 state " << n << " batch " << batch;
                ASSERT_EQ(a.commands[i].vy.raw(), b.commands[i].vy.raw());
                ASSERT_EQ(a.commands[i].iterations, b.commands[i].iterations);
            }
            EXPECT_GE(b.counters.vs_ops, a.counters.vs_ops) << "bigger batches may only do more selector work";
        }
    }
}

TEST(RobotController, StepIsDeterministic) {
    std::mt19937 rng(5);
    std::uniform_real_distribution<double> pos(-3, 3), vel(-0.4, 0.4);
    for (Policy policy : {Policy::rvo, Policy::thesis}) {
        std::vector<RobotState> s;
        for (int i = 0; i < 8; ++i) s.push_back(at(pos(rng), pos(rng), vel(rng), vel(rng), pos(rng), pos(rng)));
        const StepResult a = accelerator_step(s, default_params(policy));
        const StepResult b = accelerator_step(s, default_params(policy));
        for (std::size_t i = 0; i < s.size(); ++i) {
            EXPECT_EQ(a.commands[i].vx.raw(), b.commands[i].vx.raw());
            EXPECT_EQ(a.commands[i].vy.raw(), b.commands[i].vy.raw());
        }
        EXPECT_EQ(a.counters.cd_ops, b.counters.cd_ops);
    }
}

namespace {

// Records the calls a controller makes, answering them as the golden
// datapath does.
class RecordingDatapath final : public Datapath {
  public:
    explicit RecordingDatapath(const ControllerParams& p) : golden_(p) {}
    enum Kind { um, cd, vs, translate_call, rotate_call, pair_barrier };
    std::vector<Kind> calls;
    std::vector<std::vector<CollisionUnitIn>> cd_batches;
    std::vector<std::pair<int16_t, int16_t>> translates;

    void update_units(const UpdateUnitIn* in, UpdateUnitOut* out, std::size_t n) override {
        calls.push_back(um);
        golden_.update_units(in, out, n);
    }
    void collision_units(const CollisionUnitIn* in, CollisionUnitOut* out, std::size_t n) override {
        calls.push_back(cd);
        cd_batches.emplace_back(in, in + n);
        golden_.collision_units(in, out, n);
    }
    void velocity_selectors(const VelocitySelectorIn* in, VelocitySelectorOut* out, std::size_t n) override {
        calls.push_back(vs);
        golden_.velocity_selectors(in, out, n);
    }
    CordicTranslateOut translate(mrca::fixed::Fix16_14 x, mrca::fixed::Fix16_14 y) override {
        calls.push_back(translate_call);
        translates.emplace_back(x.raw(), y.raw());
        return golden_.translate(x, y);
    }
    CordicRotateOut rotate(mrca::fixed::Fix16_14 x, mrca::fixed::Fix16_14 y, mrca::fixed::Fix16_13 phase) override {
        calls.push_back(rotate_call);
        return golden_.rotate(x, y, phase);
    }
    void before_pair_checks() override { calls.push_back(pair_barrier); }

  private:
    GoldenDatapath golden_;
};

}  // namespace

// What an overlapped controller schedule issues beside the prediction
// (planner_prefetch) is exactly the controller's own first calls: the
// translate, then the right-hand rule's batch, before any candidate; and
// every candidate pair batch comes after before_pair_checks(), the point
// at which such a controller waits for the prediction barrier.
TEST(RobotController, PlannerPrefetchIsTheControllersFirstCallsAndPairChecksWaitForTheBarrierHook) {
    std::mt19937 rng(33);
    std::uniform_real_distribution<double> pos(-3, 3), vel(-0.4, 0.4);
    std::uniform_int_distribution<int> fs(0, 12);
    int with_rh = 0, thesis_planner = 0, thesis_plain = 0;
    for (Policy policy : {Policy::rvo, Policy::thesis}) {
        const ControllerParams p = default_params(policy);
        for (int n = 0; n < 200; ++n) {
            const std::size_t robots = 1 + n % 6;
            std::vector<RobotState> s;
            for (std::size_t i = 0; i < robots; ++i) {
                s.push_back(at(pos(rng), pos(rng), vel(rng), vel(rng), pos(rng), pos(rng)));
                s.back().free_steps = static_cast<uint16_t>(fs(rng));
            }
            const std::vector<bool> reached = check_targets(s, p);
            const std::vector<UpdateUnitIn> um_in = prediction_inputs(s, reached, p);
            std::vector<UpdateUnitOut> predicted(s.size());
            GoldenDatapath g(p);
            g.update_units(um_in.data(), predicted.data(), um_in.size());
            for (std::size_t i = 0; i < robots; ++i) {
                const PlannerPrefetch f = planner_prefetch(i, s, reached, p);
                RecordingDatapath dp(p);
                robot_controller(i, s, predicted, reached, p, dp);
                std::size_t k = 0;
                const std::string where = std::string(to_string(policy)) + " state " + std::to_string(n) + " robot " +
                                          std::to_string(i);
                if (f.translate) {
                    ASSERT_GT(dp.calls.size(), k) << where;
                    EXPECT_EQ(dp.calls[k++], RecordingDatapath::translate_call) << where;
                    EXPECT_EQ(dp.translates[0].first, f.translate_x.raw()) << where;
                    EXPECT_EQ(dp.translates[0].second, f.translate_y.raw()) << where;
                    if (policy == Policy::thesis) ++thesis_planner;
                } else if (!reached[i] && policy == Policy::thesis) {
                    ++thesis_plain;
                }
                if (!f.right_hand.empty()) {
                    ++with_rh;
                    ASSERT_GT(dp.calls.size(), k) << where;
                    EXPECT_EQ(dp.calls[k++], RecordingDatapath::cd) << where;
                    ASSERT_EQ(dp.cd_batches[0].size(), f.right_hand.size()) << where;
                    for (std::size_t b = 0; b < f.right_hand.size(); ++b)
                        EXPECT_TRUE(dp.cd_batches[0][b] == f.right_hand[b]) << where << " pair " << b;
                }
                // Nothing else of the prefetch's kinds before the first candidate's UM.
                if (k < dp.calls.size()) {
                    EXPECT_NE(dp.calls[k], RecordingDatapath::translate_call) << where;
                }
                bool barrier = false;
                for (std::size_t c = k; c < dp.calls.size(); ++c) {
                    if (dp.calls[c] == RecordingDatapath::pair_barrier) barrier = true;
                    if (dp.calls[c] == RecordingDatapath::cd) {
                        EXPECT_TRUE(barrier) << where << ": a pair batch before before_pair_checks()";
                        EXPECT_EQ(dp.calls[c - 1], RecordingDatapath::pair_barrier) << where;
                    }
                }
            }
        }
    }
    EXPECT_GT(with_rh, 100);
    EXPECT_GT(thesis_planner, 20);
    EXPECT_GT(thesis_plain, 20);
}

// Two robots standing 0.58 m apart (not at their targets), 1.5 m ahead of
// robot 0, which heads for the middle of the gap. Straight on, its line
// passes 0.29 m from each; 22.5 degrees to the right it passes 0.307 m from
// the right one. At full speed (r2, 0.32 m) nothing near the preferred
// velocity fits; at three quarters (r2_levels[3], 0.295 m) the turn to the
// right does, and it is the nearest free candidate. With one radius for
// every speed robot 0 has to go further down the table.
TEST(RobotController, RvoSlowerCandidateFitsAGapThatTheFullSpeedRadiusDoesNot) {
    const ControllerParams p = default_params(Policy::rvo);
    const std::vector<RobotState> gap = {at(-1.0, 0, 0, 0, 3, 0), at(0.5, 0.29, 0, 0, 0.5, 5),
                                         at(0.5, -0.29, 0, 0, 0.5, -5)};
    const RobotCommand c = accelerator_step(gap, p).commands[0];
    EXPECT_TRUE(c.avoided);
    EXPECT_FALSE(c.biased);
    // Three quarters of the top speed, 22.5 degrees to the right.
    EXPECT_NEAR(std::hypot(c.vx.raw(), c.vy.raw()), 0.75 * p.planner.v_max.raw(), 2.0);
    EXPECT_NEAR(std::atan2(c.vy.raw(), c.vx.raw()), -M_PI / 8, 0.005);

    ControllerParams one_radius = p;
    one_radius.r2_levels.clear();
    const RobotCommand turned = accelerator_step(gap, one_radius).commands[0];
    EXPECT_GT(turned.iterations, c.iterations);
    EXPECT_GT(std::abs(std::atan2(turned.vy.raw(), turned.vx.raw())), M_PI / 8 + 0.1);  // turned further
}

// Every candidate pair check takes min(r2 or r2_reached, r2_levels[k]), k the
// candidate's speed level in the selector's table (the preferred velocity:
// no limit), as rtl/src/robot_controller.v does from its ROM.
TEST(RobotController, RvoPairRadiusIsTheSmallerOfTheRobotsAndTheCandidatesSpeedLevel) {
    const ControllerParams p = default_params(Policy::rvo);
    // A crowd around robot 0 (two of them parked) so that it tries many candidates.
    const std::vector<RobotState> crowd = {at(0, 0, 0, 0, 3, 0),        at(0.34, 0.05, 0, 0, -3, 0),
                                           at(-0.1, 0.33, 0, 0, -0.1, 0.33), at(-0.1, -0.33, 0, 0, 0, -3),
                                           at(-0.36, 0, 0, 0, -0.36, 0)};
    struct Logging final : Datapath {
        explicit Logging(const ControllerParams& p) : golden(p) {}
        GoldenDatapath golden;
        std::vector<int> level_of_batch;  // speed level of each CD batch's candidate, -1: preferred / sensing
        std::vector<std::vector<uint32_t>> r2_of_batch;
        int next_level = -1;
        void update_units(const UpdateUnitIn* in, UpdateUnitOut* out, std::size_t n) override {
            golden.update_units(in, out, n);
        }
        void velocity_selectors(const VelocitySelectorIn* in, VelocitySelectorOut* out, std::size_t n) override {
            next_level = rvo_candidate_rom(RvoCandidateParams{})[in[n - 1].index].speed_num;
            golden.velocity_selectors(in, out, n);
        }
        void collision_units(const CollisionUnitIn* in, CollisionUnitOut* out, std::size_t n) override {
            level_of_batch.push_back(next_level);
            r2_of_batch.emplace_back();
            for (std::size_t k = 0; k < n; ++k) r2_of_batch.back().push_back(in[k].r2.raw());
            golden.collision_units(in, out, n);
        }
        CordicTranslateOut translate(mrca::fixed::Fix16_14 x, mrca::fixed::Fix16_14 y) override {
            return golden.translate(x, y);
        }
        CordicRotateOut rotate(mrca::fixed::Fix16_14 x, mrca::fixed::Fix16_14 y, mrca::fixed::Fix16_13 ph) override {
            return golden.rotate(x, y, ph);
        }
    };
    ControllerParams q = p;
    q.normalise();
    Logging dp(q);
    const std::vector<bool> reached = check_targets(crowd, q);
    ASSERT_TRUE(reached[2] && reached[4] && !reached[1] && !reached[3]);
    std::vector<UpdateUnitIn> pin = prediction_inputs(crowd, reached, q);
    std::vector<UpdateUnitOut> predicted(crowd.size());
    dp.update_units(pin.data(), predicted.data(), pin.size());
    dp.level_of_batch.clear();
    dp.r2_of_batch.clear();
    const RobotCommand c = robot_controller(0, crowd, predicted, reached, q, dp);
    ASSERT_GT(c.iterations, 8);
    std::set<int> levels_seen;
    // Batch 0 is the right-hand rule's sensing (near_r2); then one batch per candidate.
    for (std::size_t b = 1; b < dp.r2_of_batch.size(); ++b) {
        const int level = dp.level_of_batch[b];
        levels_seen.insert(level);
        for (std::size_t o = 0; o < 4; ++o) {
            const uint32_t base = reached[o + 1] ? q.r2_reached.raw() : q.r2.raw();
            const uint32_t want = level >= 0 && level < 4 ? std::min(base, q.r2_levels[level].raw()) : base;
            EXPECT_EQ(dp.r2_of_batch[b][o], want) << "batch " << b << " robot " << o + 1 << " level " << level;
        }
    }
    EXPECT_GE(levels_seen.size(), 4u);  // the preferred (-1) and several levels below it
}

// rvo detour: after wait_steps steps stopped short of its target a robot
// heads detour_bias (90 degrees) right of it for detour_steps steps; the
// count travels in free_steps and wraps to 0 when the detour ends.
TEST(RobotController, RvoRobotThatWaitedWaitStepsHeadsRightOfItsTargetUntilTheDetourEnds) {
    const ControllerParams p = default_params(Policy::rvo);
    ASSERT_EQ(p.wait_steps, 5);
    ASSERT_EQ(p.detour_steps, 10);
    auto alone = [&](uint16_t count, const ControllerParams& q) {
        RobotState r = at(0, 0, 0, 0, 3, 0);
        r.free_steps = count;
        return accelerator_step({r}, q).commands[0];
    };
    const double v = p.planner.v_max.raw();
    const RobotCommand before = alone(4, p);  // not yet: straight at the target, and moving clears the count
    EXPECT_NEAR(before.vx.raw(), v, 2.0);
    EXPECT_NEAR(before.vy.raw(), 0, 2.0);
    EXPECT_EQ(before.free_steps, 0);
    for (uint16_t count : {5, 9, 13}) {
        const RobotCommand d = alone(count, p);
        EXPECT_NEAR(d.vx.raw(), 0, 2.0) << count;
        EXPECT_NEAR(d.vy.raw(), -v, 2.0) << count;  // 90 degrees to the right
        EXPECT_FALSE(d.avoided) << count;            // the detour heading is the preferred velocity
        EXPECT_EQ(d.free_steps, count + 1) << count;
    }
    const RobotCommand last = alone(14, p);  // the detour's tenth step
    EXPECT_NEAR(last.vy.raw(), -v, 2.0);
    EXPECT_EQ(last.free_steps, 0);
    ControllerParams never = p;
    never.wait_steps = 0;
    const RobotCommand off = alone(9, never);
    EXPECT_NEAR(off.vx.raw(), v, 2.0);
    EXPECT_EQ(off.free_steps, 10);  // no detour: the collision-free count, as before it existed
}

// A robot whose every candidate ahead runs into a robot standing 0.26 m in
// front of it stops (the stop comes before the sideways candidates), and
// the stop counts; the detour then leads it sideways past. (Without the
// right-hand rule: its 20 degrees would already let the robot slide by.)
TEST(RobotController, RvoBlockedRobotCountsItsStopsAndDetoursAfterWaitSteps) {
    ControllerParams p = default_params(Policy::rvo);
    p.right_hand_rule = false;
    auto blocked = [&](uint16_t count) {
        std::vector<RobotState> s = {at(0, 0, 0, 0, 3, 0), at(0.26, 0, 0, 0, 0.26, 4)};
        s[0].free_steps = count;
        return accelerator_step(s, p).commands[0];
    };
    for (uint16_t count : {0, 3, 4}) {
        const RobotCommand c = blocked(count);
        EXPECT_TRUE(c.avoided) << count;
        EXPECT_FALSE(c.fallback) << count;
        EXPECT_EQ(c.vx.raw(), 0) << count;
        EXPECT_EQ(c.vy.raw(), 0) << count;
        EXPECT_EQ(c.free_steps, count + 1) << count;
    }
    const RobotCommand d = blocked(5);
    EXPECT_LT(d.vy.raw(), -100);  // on its way round, to the right
    EXPECT_LE(d.vx.raw(), 0);     // not into robot 1
    EXPECT_EQ(d.free_steps, 6);

    ControllerParams thesis = default_params(Policy::thesis);  // thesis: free_steps still counts free steps
    std::vector<RobotState> s = {at(0, 0, 0, 0, 3, 0)};
    s[0].free_steps = 5;
    EXPECT_EQ(accelerator_step(s, thesis).commands[0].free_steps, 6);
}

namespace {

// Robot 0 on a detour (free_steps = wait_steps) towards (3, 0); robot 1
// parked where it stands.
StepResult detour_past_parked(double px, double py, uint16_t count, const ControllerParams& p) {
    std::vector<RobotState> s = {at(0, 0, 0, 0, 3, 0), at(px, py, 0, 0, px, py)};
    s[0].free_steps = count;
    s[1].free_steps = 7;
    return accelerator_step(s, p);
}

ControllerParams make_way_on() {
    ControllerParams p = default_params(Policy::rvo);
    p.make_way.enabled = true;
    return p;
}

}  // namespace

TEST(RobotController, MakeWayParkedRobotStepsAsideSquareToTheDetouringRobotsLineOnItsOwnSide) {
    const ControllerParams p = make_way_on();
    for (double side : {1.0, -1.0}) {
        const RobotCommand c = detour_past_parked(0.4, 0.1 * side, p.wait_steps, p).commands[1];
        EXPECT_TRUE(c.made_way) << side;
        EXPECT_FALSE(c.reached) << side;  // it is moving, not stopped at its target
        EXPECT_EQ(c.free_steps, 7) << side;  // never starts a detour of its own
        // 0.2 m aside at gain 1/s: 0.2 m/s square to robot 0's line (+x), away from it.
        EXPECT_NEAR(c.vy.raw() * side, 410, 8) << side;
        EXPECT_NEAR(c.vx.raw(), 0, 8) << side;
    }
}

TEST(RobotController, MakeWayParkedRobotStaysPutUnlessItStandsCloseAheadOnTheLineOfADetouringRobot) {
    const ControllerParams p = make_way_on();
    struct Case {
        const char* why;
        double x, y;
        uint16_t count;
    };
    for (const Case& k : {Case{"robot 0 is not on a detour", 0.4, 0.1, 0},
                          Case{"behind robot 0", -0.4, 0.1, 5},
                          Case{"beyond reach (0.6 m)", 0.65, 0.1, 5},
                          Case{"off its line (0.35 m)", 0.3, 0.4, 5}}) {
        const StepResult r = detour_past_parked(k.x, k.y, k.count, p);
        const RobotCommand& c = r.commands[1];
        EXPECT_FALSE(c.made_way) << k.why;
        EXPECT_TRUE(c.reached) << k.why;
        EXPECT_EQ(c.vx.raw(), 0) << k.why;
        EXPECT_EQ(c.vy.raw(), 0) << k.why;
        EXPECT_EQ(c.free_steps, 7) << k.why;
    }
}

TEST(RobotController, MakeWayOffLeavesEveryCommandAndUnitCallAsBefore) {
    ControllerParams off = default_params(Policy::rvo);
    const StepResult a = detour_past_parked(0.4, 0.1, off.wait_steps, off);
    EXPECT_TRUE(a.commands[1].reached);
    EXPECT_FALSE(a.commands[1].made_way);
    // On, the parked robot's calls come on top: the sensing batch (one
    // robot here), the side, the translate, the rotate, then its candidates.
    const StepResult b = detour_past_parked(0.4, 0.1, off.wait_steps, make_way_on());
    EXPECT_EQ(b.commands[0].vx.raw(), a.commands[0].vx.raw());
    EXPECT_EQ(b.commands[0].vy.raw(), a.commands[0].vy.raw());
    EXPECT_EQ(b.counters.cd_ops, a.counters.cd_ops + 2 + (b.commands[1].iterations + 1));
    EXPECT_EQ(b.counters.cordic_ops, a.counters.cordic_ops + 2 + b.commands[1].iterations);
    // Nobody on a detour: only the sensing batch.
    const StepResult c = detour_past_parked(0.4, 0.1, 0, make_way_on());
    const StepResult d = detour_past_parked(0.4, 0.1, 0, off);
    EXPECT_EQ(c.counters.cd_ops, d.counters.cd_ops + 1);
    EXPECT_EQ(c.counters.cordic_ops, d.counters.cordic_ops);
}

// Robot 1 comes head-on at 0.3 m/s, 0.35 m ahead, robots 2 and 3 beside
// it 0.3 m to either side: the stop and every candidate ahead or abeam
// collide, and robot 0 backs off. With make way
// that step counts as waited, as a stop does (so one that shuttles to and
// fro in front of a parked robot starts its detour and gets made way for);
// without, moving clears the count.
TEST(RobotController, MakeWayCountsABackingOffStepAsWaitedAndOffClearsIt) {
    auto backing = [](uint16_t count, const ControllerParams& p) {
        std::vector<RobotState> s = {at(0, 0, 0, 0, 3, 0), at(0.35, 0, -0.3, 0, -3, 0), at(0.05, 0.3, -0.3, 0, -3, 0.3),
                                     at(0.05, -0.3, -0.3, 0, -3, -0.3)};
        s[0].free_steps = count;
        return accelerator_step(s, p).commands[0];
    };
    const ControllerParams on = make_way_on();
    for (uint16_t count : {0, 2, 4}) {
        const RobotCommand c = backing(count, on);
        ASSERT_TRUE(c.avoided) << count;
        ASSERT_FALSE(c.fallback) << count;
        ASSERT_TRUE(rvo_candidate_rom(on.vs.rvo)[c.iterations].backs_off()) << count << ": the candidate it takes";
        EXPECT_LT(c.vx.raw(), 0) << count;
        EXPECT_EQ(c.free_steps, count + 1) << count;
        EXPECT_EQ(backing(count, default_params(Policy::rvo)).free_steps, 0) << count;
    }
}

// A target inside a ring of five parked robots 0.45 m from it: the gaps
// are wider than a robot (0.31 m against 0.22 m) but narrower than the
// policy's margin against parked robots (r2_reached: 0.29 m from each
// centre). Without make way the robot never gets in; with it the ring
// opens and everyone is home again, without contact.
TEST(RobotController, MakeWayOpensARingOfParkedRobotsSoTheRobotOutsideArrivesWithoutContact) {
    std::vector<Body> bodies = {{-1.5, 0.02, 0, 0}};
    for (int k = 0; k < 5; ++k) {
        const double a = k * 2 * M_PI / 5;
        bodies.push_back({0.45 * std::cos(a), 0.45 * std::sin(a), 0.45 * std::cos(a), 0.45 * std::sin(a)});
    }
    const LoopResult off = run_loop(bodies, default_params(Policy::rvo), 1500);
    EXPECT_FALSE(off.all_reached);
    const LoopResult on = run_loop(bodies, make_way_on(), 1500);
    EXPECT_TRUE(on.all_reached);
    EXPECT_LE(on.steps, 200);  // 14.3 s
    EXPECT_GE(on.min_separation, 0.22);
    EXPECT_EQ(on.fallbacks, 0u);
}
