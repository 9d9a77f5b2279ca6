#include "tlm/system/robot_controller.hpp"

#include <algorithm>
#include <stdexcept>

#include "tlm/protocol/axis_fields.hpp"

namespace mrca::system {

using sc_core::sc_time;

// golden::Datapath over the controller's initiators, timed as the RTL
// controller (docs/rtl_robot_controller.md): every decision is registered, so a
// request's handshake comes `controller_cycles` (1) after the edge at which
// the controller learned what it needs; a batch goes out one beat per clock
// on its channel (units behind the arbiter then work on it in parallel or
// pipelined, as the architecture allows); each result is taken at the edge
// after it is shown (END_RESP one clock after BEGIN_RESP) and registered
// there, which is when the controller knows it.
class RobotController::TimedDatapath final : public golden::Datapath {
  public:
    // robot: the robot whose step this is (its id is the requests' TUSER).
    TimedDatapath(RobotController& c, StepContext& ctx, std::size_t robot)
        : c_(c), ctx_(ctx), id_(static_cast<uint16_t>(robot)) {}

    // Overlapped schedule (the controller's own datapath): the prefetched
    // translate and right-hand-rule batch, already timed and counted, answer
    // the controller's first such calls; a candidate's UM waits for the
    // robot's own prediction, its pair checks for the barrier.
    void run_ahead(const golden::PlannerPrefetch& f, const golden::CordicTranslateOut& translated,
                   const std::vector<golden::CollisionUnitOut>& sensed) {
        ahead_ = true;
        prefetch_ = &f;
        translated_ = translated;
        sensed_ = &sensed;
        translate_left_ = f.translate;
        sense_left_ = !f.right_hand.empty();
    }

    void update_units(const golden::UpdateUnitIn* in, golden::UpdateUnitOut* out, std::size_t n) override {
        if (ahead_) c_.await_own_prediction();
        predict(in, out, n, nullptr);
    }
    // One update-unit batch; beat i's TUSER is ids[i] (a shared controller's
    // prediction of its robots), or this robot's with ids nullptr.
    void predict(const golden::UpdateUnitIn* in, golden::UpdateUnitOut* out, std::size_t n, const uint16_t* ids) {
        c_.issue_wait();
        if (ids != nullptr) c_.um.call_batch_tagged(in, out, n, ids);
        else c_.um.call_batch(in, out, n, id_);
        c_.result_wait();
        ctx_.counters.um_ops += n;
    }
    void collision_units(const golden::CollisionUnitIn* in, golden::CollisionUnitOut* out, std::size_t n) override {
        if (sense_left_) {
            sense_left_ = false;
            const std::vector<golden::CollisionUnitIn>& want = prefetch_->right_hand;
            if (n != want.size() || !std::equal(in, in + n, want.begin()))
                throw std::logic_error("overlapped controller: the right-hand rule's batch differs from its prefetch");
            std::copy(sensed_->begin(), sensed_->end(), out);
            return;
        }
        c_.read_wait();  // shared controllers: the other robots' words, one a clock after the first
        c_.issue_wait();
        c_.cd.call_batch(in, out, n, id_);
        c_.result_wait();  // the OR of the flags and the next state are decided at this edge
        ctx_.counters.cd_ops += n;
    }
    void velocity_selectors(const golden::VelocitySelectorIn* in, golden::VelocitySelectorOut* out,
                            std::size_t n) override {
        c_.issue_wait();
        c_.vs.call_batch(in, out, n, id_);
        c_.result_wait();
        ctx_.counters.vs_ops += n;
    }
    golden::CordicTranslateOut translate(fixed::Fix16_14 x, fixed::Fix16_14 y) override {
        if (translate_left_) {
            translate_left_ = false;
            if (x.raw() != prefetch_->translate_x.raw() || y.raw() != prefetch_->translate_y.raw())
                throw std::logic_error("overlapped controller: the planner's translate differs from its prefetch");
            return translated_;
        }
        ++ctx_.counters.cordic_ops;
        c_.issue_wait();
        const golden::CordicTranslateOut r = c_.translate.call(axis::CordicTranslateIn{x, y}, id_);
        c_.result_wait();
        return r;
    }
    golden::CordicRotateOut rotate(fixed::Fix16_14 x, fixed::Fix16_14 y, fixed::Fix16_13 phase) override {
        ++ctx_.counters.cordic_ops;
        c_.issue_wait();
        const golden::CordicRotateOut r = c_.rotate.call(axis::CordicRotateIn{x, y, phase}, id_);
        c_.result_wait();
        return r;
    }
    void before_pair_checks() override {
        if (ahead_) c_.await_barrier();
    }

  private:
    RobotController& c_;
    StepContext& ctx_;
    uint16_t id_;
    bool ahead_ = false;
    const golden::PlannerPrefetch* prefetch_ = nullptr;
    golden::CordicTranslateOut translated_;
    const std::vector<golden::CollisionUnitOut>* sensed_ = nullptr;
    bool translate_left_ = false, sense_left_ = false;
};

RobotController::RobotController(const sc_core::sc_module_name& name, std::size_t index, std::size_t controllers,
                                 const golden::ControllerParams& params, const ArchitectureConfig& arch,
                                 protocol::MemoryManager* mm)
    : sc_module(name),
      um("um", mm),
      cd("cd", mm),
      vs("vs", mm),
      translate("translate", mm),
      rotate("rotate", mm),
      index_(index),
      stride_(controllers),
      params_(params),
      clock_(arch.clock_ns, sc_core::SC_NS),
      issue_time_(clock_ * arch.controller_cycles),
      overlapped_(arch.overlapped_controller),
      shared_(arch.controllers != 0),
      next_free_(arch.dispatch_next_free),
      read_time_(shared_ ? clock_ * arch.state_read_cycles : sc_core::SC_ZERO_TIME) {
    if (stride_ == 0 || index_ >= stride_) throw std::invalid_argument("robot controller index out of range");
    params_.normalise();
    for (protocol::TimedInitiator* port : {&um, &cd, &vs, &translate, &rotate}) {
        port->set_beat_spacing(clock_);
        port->set_end_resp_delay(clock_);
    }
    SC_HAS_PROCESS(RobotController);
    SC_THREAD(run);
    if (overlapped_) {
        SC_THREAD(predictor);
        SC_THREAD(sensor);
    }
}

void RobotController::start(StepContext& ctx) {
    ctx_ = &ctx;
    start_.notify(sc_core::SC_ZERO_TIME);
}

void RobotController::predicted(StepContext& s) {
    if (--s.predictions_pending == 0) {
        s.all_predicted_at = sc_core::sc_time_stamp();
        s.predicted_all.notify(sc_core::SC_ZERO_TIME);
    }
}

void RobotController::run() {
    for (;;) {
        wait(start_);
        StepContext& s = *ctx_;
        const std::size_t i = index_;
        if (shared_) {
            run_shared(s);
        } else if (overlapped_) {
            run_overlapped(s);
        } else {
            TimedDatapath dp(*this, s, i);
            dp.update_units(&s.prediction_in[i], &s.predicted[i], 1);
            predicted(s);
            await_barrier();

            // A robot at its target idles: robot_controller returns at once.
            s.commands[i] = golden::robot_controller(i, s.robots, s.predicted, s.reached, params_, dp);
        }
        if (--s.controllers_pending == 0) s.all_done.notify(sc_core::SC_ZERO_TIME);
    }
}

// The prediction, the translate and the right-hand rule's batch leave at
// the same edge (three channels); the rotate follows the later of the two
// planner results, as the RTL's S_PLAN.
void RobotController::run_overlapped(StepContext& s) {
    const std::size_t i = index_;
    own_predicted_done_ = false;
    predict_go_.notify();
    if (s.reached[i]) {
        await_barrier();
        TimedDatapath dp(*this, s, i);
        s.commands[i] = golden::robot_controller(i, s.robots, s.predicted, s.reached, params_, dp);
        return;
    }
    const golden::PlannerPrefetch f = golden::planner_prefetch(i, s.robots, s.reached, params_);
    prefetch_ = &f;
    if (!f.right_hand.empty()) {
        sensed_done_ = false;
        sense_go_.notify();
    }
    golden::CordicTranslateOut translated;
    if (f.translate) {
        TimedDatapath plain(*this, s, i);
        translated = plain.translate(f.translate_x, f.translate_y);
    }
    while (!f.right_hand.empty() && !sensed_done_) wait(sensed_);
    TimedDatapath dp(*this, s, i);
    dp.run_ahead(f, translated, right_hand_out_);
    s.commands[i] = golden::robot_controller(i, s.robots, s.predicted, s.reached, params_, dp);
    prefetch_ = nullptr;
}

// A shared controller: its robots' states are read as one burst and
// predicted as one batch (a beat per robot, TUSER the robot); after the
// barrier each robot's step starts with the read of its state and its
// neighbours' words.
void RobotController::run_shared(StepContext& s) {
    std::vector<std::size_t> mine;
    for (std::size_t r = index_; r < s.robots.size(); r += stride_) mine.push_back(r);
    if (mine.empty()) return;
    std::vector<golden::UpdateUnitIn> in;
    std::vector<uint16_t> ids;
    for (std::size_t r : mine) {
        in.push_back(s.prediction_in[r]);
        ids.push_back(static_cast<uint16_t>(r));
    }
    std::vector<golden::UpdateUnitOut> out(mine.size());
    read_wait();
    TimedDatapath(*this, s, mine.front()).predict(in.data(), out.data(), in.size(), ids.data());
    for (std::size_t k = 0; k < mine.size(); ++k) s.predicted[mine[k]] = out[k];
    s.predictions_pending -= mine.size() - 1;
    predicted(s);
    await_barrier();
    const sc_time from = sc_core::sc_time_stamp();
    sc_time last = from;  // its last command
    auto step_robot = [&](std::size_t r) {
        read_wait();
        TimedDatapath dp(*this, s, r);
        s.commands[r] = golden::robot_controller(r, s.robots, s.predicted, s.reached, params_, dp);
        ++robots_run_;
        last = sc_core::sc_time_stamp();
    };
    if (!next_free_) {
        for (std::size_t r : mine) step_robot(r);
    } else {
        for (std::size_t r = claim_robot(s); r != StepContext::kNoRobot; r = claim_robot(s)) step_robot(r);
    }
    busy_ += last - from;
}

// The dispatcher registers its grants: a claim made at edge E is answered at
// E + 1, in the order of the claims' edges, then of the controllers. The
// first controller to wake at E + 1 settles every claim made before it, so
// the order in which the simulator runs the claimants does not matter.
std::size_t RobotController::claim_robot(StepContext& s) {
    s.claims.emplace_back(sc_core::sc_time_stamp(), index_);
    wait(clock_);
    const sc_time now = sc_core::sc_time_stamp();
    auto settled = std::stable_partition(s.claims.begin(), s.claims.end(),
                                         [&now](const auto& c) { return c.first < now; });
    std::sort(s.claims.begin(), settled);
    for (auto c = s.claims.begin(); c != settled; ++c)
        s.grant[c->second] = s.next_robot < s.robots.size() ? s.next_robot++ : StepContext::kNoRobot;
    s.claims.erase(s.claims.begin(), settled);
    return s.grant[index_];
}

void RobotController::predictor() {
    for (;;) {
        wait(predict_go_);
        StepContext& s = *ctx_;
        TimedDatapath dp(*this, s, index_);
        dp.update_units(&s.prediction_in[index_], &s.predicted[index_], 1);
        own_predicted_at_ = sc_core::sc_time_stamp();
        own_predicted_done_ = true;
        own_predicted_.notify();
        predicted(s);
    }
}

void RobotController::sensor() {
    for (;;) {
        wait(sense_go_);
        const std::vector<golden::CollisionUnitIn>& in = prefetch_->right_hand;
        right_hand_out_.assign(in.size(), golden::CollisionUnitOut{});
        TimedDatapath dp(*this, *ctx_, index_);
        dp.collision_units(in.data(), right_hand_out_.data(), in.size());
        sensed_done_ = true;
        sensed_.notify();
    }
}

// A done flag registered at edge E is seen from edge E + 1 on.
void RobotController::await_own_prediction() {
    while (!own_predicted_done_) wait(own_predicted_);
    const sc_time ready = own_predicted_at_ + clock_;
    if (sc_core::sc_time_stamp() < ready) wait(ready - sc_core::sc_time_stamp());
}

// The barrier (AND of the registered done flags) is sampled at the edge
// after the last prediction's.
void RobotController::await_barrier() {
    while (ctx_->predictions_pending > 0) wait(ctx_->predicted_all);
    const sc_time ready = ctx_->all_predicted_at + clock_;
    if (sc_core::sc_time_stamp() < ready) wait(ready - sc_core::sc_time_stamp());
}

void RobotController::issue_wait() { wait(issue_time_); }
void RobotController::read_wait() {
    if (read_time_ != sc_core::SC_ZERO_TIME) wait(read_time_);
}
void RobotController::result_wait() { wait(clock_); }

}  // namespace mrca::system
