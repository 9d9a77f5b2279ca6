#include "tlm/golden/robot_controller.hpp"

#include <algorithm>

namespace mrca::golden {

using fixed::Fix16_13;
using fixed::Fix16_14;
using fixed::Overflow;
using fixed::Q10_22;
using fixed::Q5_11;

ControllerParams default_params(Policy policy) {
    ControllerParams p;
    p.policy = policy;
    if (policy == Policy::thesis) {
        p.t = 1;  // thesis: raw 1 = 1 s, no fractional bits
        p.um.t_frac_bits = 0;
        p.r2 = Q10_22::from_raw(0x318FC);  // R = 0.22 m
        p.r2_reached = p.r2;               // the thesis has one radius
        p.r2_levels.clear();
        p.right_hand_rule = false;
    }
    p.normalise();
    return p;
}

// ---------------------------------------------------------------- datapath

GoldenDatapath::GoldenDatapath(const ControllerParams& p) : p_(p), cordic_(p.cordic) { p_.normalise(); }

void GoldenDatapath::update_units(const UpdateUnitIn* in, UpdateUnitOut* out, std::size_t n) {
    for (std::size_t k = 0; k < n; ++k) out[k] = update_unit(in[k], p_.um);
    counts_.um_ops += n;
}

void GoldenDatapath::collision_units(const CollisionUnitIn* in, CollisionUnitOut* out, std::size_t n) {
    for (std::size_t k = 0; k < n; ++k) out[k] = collision_unit(in[k], p_.cd);
    counts_.cd_ops += n;
}

void GoldenDatapath::velocity_selectors(const VelocitySelectorIn* in, VelocitySelectorOut* out,
                                        std::size_t n) {
    for (std::size_t k = 0; k < n; ++k) out[k] = velocity_selector(in[k], p_.vs, *this);
    counts_.vs_ops += n;
}

CordicTranslateOut GoldenDatapath::translate(Fix16_14 x, Fix16_14 y) {
    ++counts_.cordic_ops;
    return cordic_.translate(x, y);
}

CordicRotateOut GoldenDatapath::rotate(Fix16_14 x, Fix16_14 y, Fix16_13 phase) {
    ++counts_.cordic_ops;
    return cordic_.rotate(x, y, phase);
}

void GoldenDatapath::drain_counts(StepCounters& c) {
    c.um_ops += counts_.um_ops;
    c.cd_ops += counts_.cd_ops;
    c.vs_ops += counts_.vs_ops;
    c.cordic_ops += counts_.cordic_ops;
    counts_ = {};
}

// --------------------------------------------------------------- scheduler

std::vector<bool> check_targets(const std::vector<RobotState>& robots, const ControllerParams& p) {
    std::vector<bool> reached(robots.size());
    for (std::size_t i = 0; i < robots.size(); ++i) {
        const RobotState& r = robots[i];
        reached[i] = target_reached(r.x, r.y, r.tx, r.ty, p.target_tolerance);
    }
    return reached;
}

std::vector<UpdateUnitIn> prediction_inputs(const std::vector<RobotState>& robots,
                                            const std::vector<bool>& reached, const ControllerParams& p) {
    std::vector<UpdateUnitIn> in(robots.size());
    for (std::size_t i = 0; i < robots.size(); ++i) {
        const RobotState& r = robots[i];
        in[i] = {r.x, r.y, r.vx, r.vy, r.ax, r.ay, p.t};
        if (reached[i]) in[i].vx = in[i].vy = in[i].ax = in[i].ay = Q5_11{};  // it will stand still
    }
    return in;
}

// ---------------------------------------------------------------- controller

namespace {

struct Velocity {
    Q5_11 vx, vy;
};

// Does robot `me`'s controller run the path planner this step (rvo always,
// thesis after K collision-free steps)? For a robot that has not reached.
bool planner_runs(const RobotState& me, const ControllerParams& p) {
    return p.policy == Policy::rvo || me.free_steps >= p.free_steps_k;
}

// rvo detour: has robot `me` waited wait_steps steps (or is it on its way round)?
bool detouring(const RobotState& me, const ControllerParams& p) {
    return p.policy == Policy::rvo && p.wait_steps != 0 && me.free_steps >= p.wait_steps;
}

bool make_way_runs(const ControllerParams& p, std::size_t robots) {
    return p.policy == Policy::rvo && p.make_way.enabled && robots > 1;
}

bool right_hand_rule_runs(const ControllerParams& p, std::size_t robots) {
    return p.policy == Policy::rvo && p.right_hand_rule && robots > 1;
}

// Right-hand rule: is another robot within near_r2 and ahead along the
// bearing to my target? The collision unit answers it: robot j as robot 1
// moving at -direction, me as robot 2 standing still, r2 = near^2; then
// overlap = close and approaching = (r_j - r_i) . direction > 0. Needs only
// the planner's offset (d.dir_x, d.dir_y), not its translate.
std::vector<CollisionUnitIn> right_hand_rule_pairs(std::size_t i, const std::vector<RobotState>& robots,
                                                   const PlannerDirection& d, const ControllerParams& p) {
    const RobotState& me = robots[i];
    const Q5_11 ux = Q5_11::from_raw(static_cast<int16_t>(-d.dir_x));
    const Q5_11 uy = Q5_11::from_raw(static_cast<int16_t>(-d.dir_y));
    std::vector<CollisionUnitIn> in;
    for (std::size_t j = 0; j < robots.size(); ++j) {  // every robot: the rule senses, it does not avoid
        if (j == i) continue;
        const RobotState& r = robots[j];
        in.push_back({r.x, r.y, ux, uy, me.x, me.y, Q5_11{}, Q5_11{}, p.near_r2});
    }
    return in;
}

// One robot's controller for one step: holds what every candidate check needs.
class Controller {
  public:
    Controller(std::size_t i, const std::vector<RobotState>& robots,
               const std::vector<UpdateUnitOut>& predicted, const std::vector<bool>& reached,
               const ControllerParams& p, Datapath& dp)
        : i_(i), me_(robots[i]), robots_(robots), predicted_(predicted), reached_(reached), p_(p), dp_(dp) {
        for (std::size_t j = 0; j < robots.size(); ++j)
            if (j != i) all_others_.push_back(j);
        if (selects_all(p.nbr)) {
            others_ = all_others_;
        } else {
            std::vector<NeighbourPosition> pos;
            pos.reserve(robots.size());
            for (const RobotState& r : robots) pos.push_back({r.x, r.y});
            const NeighbourList near = neighbour_select(i, pos, p.nbr);
            // The set matters, not its order (any collision rejects); id
            // order keeps the CD transactions in the order they have without
            // selection.
            others_.assign(near.ids.begin(), near.ids.end());
            std::sort(others_.begin(), others_.end());
        }
    }

    RobotCommand run() {
        if (p_.policy == Policy::thesis) run_thesis();
        else if (reached_[i_]) run_make_way();
        else run_rvo();
        cmd_.overflow = ovf_.raised();
        return cmd_;
    }

  private:
    // Checks candidates together (one batch of UM, then one batch of CD);
    // returns the index of the first that collides with nobody, or n.
    // level[k]: candidate k's speed level (rvo; nullptr: r2 unchanged).
    std::size_t first_free(const Velocity* cand, std::size_t n, const uint16_t* level = nullptr) {
        std::vector<UpdateUnitIn> um_in(n);
        std::vector<UpdateUnitOut> um_out(n);
        for (std::size_t k = 0; k < n; ++k) um_in[k] = {me_.x, me_.y, cand[k].vx, cand[k].vy, me_.ax, me_.ay, p_.t};
        dp_.update_units(um_in.data(), um_out.data(), n);
        if (others_.empty()) return 0;
        dp_.before_pair_checks();

        const std::size_t m = others_.size();
        std::vector<CollisionUnitIn> cd_in(n * m);
        std::vector<CollisionUnitOut> cd_out(n * m);
        for (std::size_t k = 0; k < n; ++k) {
            if (um_out[k].overflow) ovf_.raise();
            for (std::size_t o = 0; o < m; ++o) {
                CollisionUnitIn& in = cd_in[k * m + o];
                in = pair_input(um_out[k], others_[o]);
                if (level != nullptr && level[k] < p_.r2_levels.size())
                    in.r2 = Q10_22::from_raw(std::min(in.r2.raw(), p_.r2_levels[level[k]].raw()));
            }
        }
        dp_.collision_units(cd_in.data(), cd_out.data(), n * m);
        for (std::size_t k = 0; k < n; ++k) {
            const bool hit = std::any_of(cd_out.begin() + static_cast<long>(k * m),
                                         cd_out.begin() + static_cast<long>((k + 1) * m),
                                         [](const CollisionUnitOut& o) { return o.collision; });
            if (!hit) return k;
        }
        return n;
    }

    // The collision unit's input for my candidate state against robot j.
    CollisionUnitIn pair_input(const UpdateUnitOut& mine, std::size_t j) {
        const UpdateUnitOut& other = predicted_[j];
        CollisionUnitIn in{mine.xnew, mine.ynew, mine.vxnew, mine.vynew,
                           other.xnew, other.ynew, other.vxnew, other.vynew,
                           reached_[j] ? p_.r2_reached : p_.r2};
        if (p_.policy == Policy::rvo && !reached_[j]) {
            // Reciprocal: the CD sees 2 v' - v_i as robot i's velocity, so its
            // relative velocity is 2 v' - v_i - v_j. A robot at its target
            // will not take its half, so against it the plain v' stays.
            const UpdateUnitOut& now = predicted_[i_];
            in.vx1 = Q5_11::saturate(2 * int64_t{mine.vxnew.raw()} - now.vxnew.raw(), ovf_);
            in.vy1 = Q5_11::saturate(2 * int64_t{mine.vynew.raw()} - now.vynew.raw(), ovf_);
        }
        return in;
    }

    void commit(Velocity v, bool preferred_collided) {
        cmd_.vx = v.vx;
        cmd_.vy = v.vy;
        cmd_.avoided = preferred_collided;
        const uint32_t base = preferred_collided ? 0u : me_.free_steps;
        cmd_.free_steps = static_cast<uint16_t>(std::min<uint32_t>(base + 1, UINT16_MAX));
    }

    void fall_back() {
        cmd_.vx = cmd_.vy = Q5_11{};
        cmd_.fallback = true;
        cmd_.free_steps = 0;
    }

    PlannerVelocity plan(Fix16_13 bias) {
        const PlannerVelocity v = path_planner_velocity(direction(), bias, p_.planner, dp_);
        if (v.overflow) ovf_.raise();
        return v;
    }

    const PlannerDirection& direction() {
        if (!have_direction_) {
            direction_ = path_planner_direction(me_.x, me_.y, me_.tx, me_.ty, dp_);
            if (direction_.overflow) ovf_.raise();
            have_direction_ = true;
        }
        return direction_;
    }

    // Right-hand rule (right_hand_rule_pairs): someone close ahead?
    bool someone_close_ahead() {
        if (!right_hand_rule_runs(p_, robots_.size())) return false;
        const PlannerDirection& d = direction();
        const std::vector<CollisionUnitIn> in = right_hand_rule_pairs(i_, robots_, d, p_);
        std::vector<CollisionUnitOut> out(in.size());
        dp_.collision_units(in.data(), out.data(), in.size());
        return std::any_of(out.begin(), out.end(),
                           [](const CollisionUnitOut& o) { return o.overlap && o.approaching; });
    }

    void run_thesis() {
        Velocity cand{me_.vx, me_.vy};
        if (planner_runs(me_, p_)) {
            const PlannerVelocity v = plan(Fix16_13{});
            cand = {v.vx, v.vy};
        }
        bool collided = false;
        for (;;) {
            if (first_free(&cand, 1) == 0) return commit(cand, collided);
            collided = true;
            if (cmd_.iterations >= p_.max_iterations) return fall_back();
            VelocitySelectorIn in;
            in.vx = cand.vx;
            in.vy = cand.vy;
            VelocitySelectorOut out;
            dp_.velocity_selectors(&in, &out, 1);
            ++cmd_.iterations;
            if (out.overflow) ovf_.raise();
            cand = {out.vx, out.vy};
        }
    }

    // rvo with a detour: the count this command carries (RobotState::
    // free_steps). A detour counts on and ends after detour_steps; otherwise
    // stopping counts (saturating) and moving clears it. (wait_steps 0: the
    // collision-free count of commit() and fall_back(), as thesis keeps it.)
    uint16_t waited(bool stopped) const {
        const uint32_t next = uint32_t{me_.free_steps} + 1;
        if (detouring(me_, p_))
            return next >= uint32_t{p_.wait_steps} + p_.detour_steps ? 0 : static_cast<uint16_t>(next);
        return stopped ? static_cast<uint16_t>(std::min<uint32_t>(next, UINT16_MAX)) : 0;
    }

    void run_rvo() {
        // The right-hand rule senses on a detour too (same calls, same order).
        cmd_.biased = someone_close_ahead();
        const Fix16_13 bias = detouring(me_, p_) ? p_.planner.detour_bias
                              : cmd_.biased      ? p_.planner.bias
                                                 : Fix16_13{};
        const std::size_t hit = search(plan(bias));
        if (p_.wait_steps != 0)
            cmd_.free_steps =
                waited(hit == kNone || stop_candidate(hit) || (p_.make_way.enabled && backing_candidate(hit)));
    }

    // rvo make way (robot_controller.hpp): I have reached my target.
    void run_make_way() {
        cmd_.reached = true;
        cmd_.free_steps = me_.free_steps;
        const std::size_t j = in_whose_way();
        if (j == kNone) return;  // the idle command
        const RobotState& r = robots_[j];
        const PlannerDirection line = path_planner_offset(r.x, r.y, r.tx, r.ty);
        // j moving at its offset turned 90 degrees left: approaching = I am on its left.
        const CollisionUnitIn side_in{r.x, r.y, Q5_11::from_raw(static_cast<int16_t>(-line.dir_y)),
                                      Q5_11::from_raw(line.dir_x), me_.x, me_.y, Q5_11{}, Q5_11{},
                                      p_.make_way.line_r2};
        CollisionUnitOut side;
        dp_.collision_units(&side_in, &side, 1);
        const CordicTranslateOut polar =
            dp_.translate(planner_translate_input(line.dir_x), planner_translate_input(line.dir_y));
        if (polar.overflow) ovf_.raise();
        // A point `offset` aside, square to j's line on my side: the planner
        // sees it at that distance, bearing j's heading turned 90 degrees
        // (the bias is subtracted, to the right).
        PlannerDirection aside;
        aside.distance = Fix16_14::from_raw(static_cast<int16_t>(p_.make_way.offset.raw() * 8));
        aside.bearing = polar.phase;
        const Fix16_13 quarter = Fix16_13::from_raw(side.approaching ? -fixed::kQuarterTurnRaw : fixed::kQuarterTurnRaw);
        const PlannerVelocity v = path_planner_velocity(aside, quarter, p_.planner, dp_);
        if (v.overflow) ovf_.raise();
        cmd_.reached = false;
        cmd_.made_way = true;
        search(v);
        cmd_.free_steps = me_.free_steps;  // a robot making way never starts a detour of its own
    }

    // The first robot (increasing id) on a detour whose way I stand in, or kNone.
    std::size_t in_whose_way() {
        std::vector<CollisionUnitIn> in;
        in.reserve(robots_.size());
        for (std::size_t j : all_others_) {  // every robot: the batch senses, as the right-hand rule's
            const RobotState& r = robots_[j];
            const PlannerDirection line = path_planner_offset(r.x, r.y, r.tx, r.ty);
            in.push_back({r.x, r.y, Q5_11::from_raw(line.dir_x), Q5_11::from_raw(line.dir_y), me_.x, me_.y,
                          Q5_11{}, Q5_11{}, p_.make_way.line_r2});
        }
        std::vector<CollisionUnitOut> out(in.size());
        if (!in.empty()) dp_.collision_units(in.data(), out.data(), in.size());
        for (std::size_t k = 0; k < all_others_.size(); ++k) {
            const std::size_t j = all_others_[k];
            const CollisionUnitOut& o = out[k];
            if (!reached_[j] && detouring(robots_[j], p_) && o.approaching && o.in_cone &&
                o.r_sq < int64_t{p_.make_way.reach_r2.raw()})
                return j;
        }
        return kNone;
    }

    bool stop_candidate(std::size_t k) const { return k > 0 && rvo_candidate_rom(p_.vs.rvo)[k].speed_num == 0; }
    // Make way's count: a candidate a quarter turn or more off the preferred heading.
    bool backing_candidate(std::size_t k) const { return k > 0 && rvo_candidate_rom(p_.vs.rvo)[k].backs_off(); }

    // The rvo candidate search from the preferred velocity: commits the
    // first free candidate and returns its index, or falls back and
    // returns kNone. Candidate 0 is the preferred velocity itself; the
    // selector's table gives the rest, nearest first. Up to max_iterations
    // selector calls.
    std::size_t search(const PlannerVelocity& pref) {
        const std::vector<RvoCandidate>& rom = rvo_candidate_rom(p_.vs.rvo);
        const std::size_t table = rom.size();
        const std::size_t limit = std::min<std::size_t>(table, std::size_t{p_.max_iterations} + 1);
        const std::size_t batch = std::max<std::size_t>(1, p_.candidates_per_batch);
        for (std::size_t first = 0; first < limit; first += batch) {
            const std::size_t n = std::min(batch, limit - first);
            std::vector<Velocity> cand(n);
            std::vector<VelocitySelectorIn> vs_in;
            for (std::size_t k = 0; k < n; ++k) {
                if (first + k == 0) { cand[0] = {pref.vx, pref.vy}; continue; }
                VelocitySelectorIn in;
                in.speed = pref.speed;
                in.phase = pref.phase;
                in.index = static_cast<uint16_t>(first + k);
                vs_in.push_back(in);
            }
            std::vector<VelocitySelectorOut> vs_out(vs_in.size());
            if (!vs_in.empty()) dp_.velocity_selectors(vs_in.data(), vs_out.data(), vs_in.size());
            for (std::size_t k = 0, v = 0; k < n; ++k) {
                if (first + k == 0) continue;
                if (vs_out[v].overflow) ovf_.raise();
                cand[k] = {vs_out[v].vx, vs_out[v].vy};
                ++v;
            }
            std::vector<uint16_t> level(n);
            for (std::size_t k = 0; k < n; ++k)
                level[k] = first + k == 0 ? static_cast<uint16_t>(p_.vs.rvo.speeds) : rom[first + k].speed_num;
            const std::size_t hit = first_free(cand.data(), n, level.data());
            if (hit < n) {
                cmd_.iterations = static_cast<uint16_t>(first + hit);
                commit(cand[hit], first + hit > 0);
                return first + hit;
            }
        }
        cmd_.iterations = static_cast<uint16_t>(limit - 1);
        fall_back();
        return kNone;
    }

    static constexpr std::size_t kNone = SIZE_MAX;

    std::size_t i_;
    const RobotState& me_;
    const std::vector<RobotState>& robots_;
    const std::vector<UpdateUnitOut>& predicted_;
    const std::vector<bool>& reached_;
    const ControllerParams& p_;
    Datapath& dp_;
    std::vector<std::size_t> others_;      // the robots candidates are checked against
    std::vector<std::size_t> all_others_;  // every robot but me
    RobotCommand cmd_;
    Overflow ovf_;
    PlannerDirection direction_;
    bool have_direction_ = false;
};

}  // namespace

RobotCommand robot_controller(std::size_t i, const std::vector<RobotState>& robots,
                              const std::vector<UpdateUnitOut>& predicted,
                              const std::vector<bool>& reached, const ControllerParams& p, Datapath& dp) {
    if (reached[i] && !make_way_runs(p, robots.size())) {
        RobotCommand idle;  // target checker: zero velocity, controller idles
        idle.reached = true;
        idle.free_steps = robots[i].free_steps;
        return idle;
    }
    return Controller(i, robots, predicted, reached, p, dp).run();
}

PlannerPrefetch planner_prefetch(std::size_t i, const std::vector<RobotState>& robots,
                                 const std::vector<bool>& reached, const ControllerParams& p) {
    PlannerPrefetch f;
    const RobotState& me = robots[i];
    if (reached[i] || !planner_runs(me, p)) return f;
    const PlannerDirection d = path_planner_offset(me.x, me.y, me.tx, me.ty);
    f.translate = true;
    f.translate_x = planner_translate_input(d.dir_x);
    f.translate_y = planner_translate_input(d.dir_y);
    if (right_hand_rule_runs(p, robots.size())) f.right_hand = right_hand_rule_pairs(i, robots, d, p);
    return f;
}

StepResult accelerator_step(const std::vector<RobotState>& robots, const ControllerParams& p, Datapath& dp) {
    StepResult result;
    const std::vector<bool> reached = check_targets(robots, p);
    const std::vector<UpdateUnitIn> um_in = prediction_inputs(robots, reached, p);
    std::vector<UpdateUnitOut> predicted(robots.size());
    dp.update_units(um_in.data(), predicted.data(), um_in.size());
    for (const UpdateUnitOut& o : predicted) result.counters.overflows += o.overflow;

    for (std::size_t i = 0; i < robots.size(); ++i) {
        const RobotCommand c = robot_controller(i, robots, predicted, reached, p, dp);
        StepCounters& k = result.counters;
        k.iterations += c.iterations;
        k.fallbacks += c.fallback;
        k.overflows += c.overflow;
        k.reached += c.reached;
        k.avoided += c.avoided;
        result.commands.push_back(c);
    }
    return result;
}

StepResult accelerator_step(const std::vector<RobotState>& robots, const ControllerParams& p) {
    ControllerParams q = p;
    q.normalise();
    GoldenDatapath dp(q);
    StepResult r = accelerator_step(robots, q, dp);
    dp.drain_counts(r.counters);
    return r;
}

}  // namespace mrca::golden
