#include "tlm/system/robot_controller.hpp"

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
    TimedDatapath(RobotController& c, StepContext& ctx) : c_(c), ctx_(ctx), id_(static_cast<uint16_t>(c.index_)) {}

    void update_units(const golden::UpdateUnitIn* in, golden::UpdateUnitOut* out, std::size_t n) override {
        c_.issue_wait();
        c_.um.call_batch(in, out, n, id_);
        c_.result_wait();
        ctx_.counters.um_ops += n;
    }
    void collision_units(const golden::CollisionUnitIn* in, golden::CollisionUnitOut* out, std::size_t n) override {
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

  private:
    RobotController& c_;
    StepContext& ctx_;
    uint16_t id_;
};

RobotController::RobotController(const sc_core::sc_module_name& name, std::size_t index,
                                 const golden::ControllerParams& params, const ArchitectureConfig& arch,
                                 protocol::MemoryManager* mm)
    : sc_module(name),
      um("um", mm),
      cd("cd", mm),
      vs("vs", mm),
      translate("translate", mm),
      rotate("rotate", mm),
      index_(index),
      params_(params),
      clock_(arch.clock_ns, sc_core::SC_NS),
      issue_time_(clock_ * arch.controller_cycles) {
    params_.normalise();
    for (protocol::TimedInitiator* port : {&um, &cd, &vs, &translate, &rotate}) {
        port->set_beat_spacing(clock_);
        port->set_end_resp_delay(clock_);
    }
    SC_HAS_PROCESS(RobotController);
    SC_THREAD(run);
}

void RobotController::start(StepContext& ctx) {
    ctx_ = &ctx;
    start_.notify(sc_core::SC_ZERO_TIME);
}

void RobotController::run() {
    for (;;) {
        wait(start_);
        StepContext& s = *ctx_;
        const std::size_t i = index_;
        TimedDatapath dp(*this, s);

        dp.update_units(&s.prediction_in[i], &s.predicted[i], 1);
        if (--s.predictions_pending == 0) s.predicted_all.notify(sc_core::SC_ZERO_TIME);
        while (s.predictions_pending > 0) wait(s.predicted_all);
        wait(clock_);  // the barrier (AND of the registered done flags) is sampled at the next edge

        // A robot at its target idles: robot_controller returns at once.
        s.commands[i] = golden::robot_controller(i, s.robots, s.predicted, s.reached, params_, dp);
        if (--s.controllers_pending == 0) s.all_done.notify(sc_core::SC_ZERO_TIME);
    }
}

void RobotController::issue_wait() { wait(issue_time_); }
void RobotController::result_wait() { wait(clock_); }

}  // namespace mrca::system
