#include "tlm/system/robot_controller.hpp"

#include "tlm/protocol/axis_fields.hpp"

namespace mrca::system {

using sc_core::sc_time;

// golden::Datapath over the controller's initiators. A batch goes out
// back-to-back on one socket, so units behind the arbiter work on it in
// parallel or pipelined, as the architecture allows.
class RobotController::TimedDatapath final : public golden::Datapath {
  public:
    TimedDatapath(RobotController& c, StepContext& ctx) : c_(c), ctx_(ctx), id_(static_cast<uint16_t>(c.index_)) {}

    void update_units(const golden::UpdateUnitIn* in, golden::UpdateUnitOut* out, std::size_t n) override {
        c_.um.call_batch(in, out, n, id_);
        ctx_.counters.um_ops += n;
    }
    void collision_units(const golden::CollisionUnitIn* in, golden::CollisionUnitOut* out, std::size_t n) override {
        c_.cd.call_batch(in, out, n, id_);
        ctx_.counters.cd_ops += n;
        sc_core::wait(c_.decision_time_);  // OR the flags, decide
    }
    void velocity_selectors(const golden::VelocitySelectorIn* in, golden::VelocitySelectorOut* out,
                            std::size_t n) override {
        c_.vs.call_batch(in, out, n, id_);
        ctx_.counters.vs_ops += n;
    }
    golden::CordicTranslateOut translate(fixed::Fix16_14 x, fixed::Fix16_14 y) override {
        ++ctx_.counters.cordic_ops;
        return c_.translate.call(axis::CordicTranslateIn{x, y}, id_);
    }
    golden::CordicRotateOut rotate(fixed::Fix16_14 x, fixed::Fix16_14 y, fixed::Fix16_13 phase) override {
        ++ctx_.counters.cordic_ops;
        return c_.rotate.call(axis::CordicRotateIn{x, y, phase}, id_);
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
      decision_time_(sc_time(arch.clock_ns, sc_core::SC_NS) * arch.controller_cycles) {
    params_.normalise();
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

        // A robot at its target idles: robot_controller returns at once.
        s.commands[i] = golden::robot_controller(i, s.robots, s.predicted, s.reached, params_, dp);
        if (--s.controllers_pending == 0) s.all_done.notify(sc_core::SC_ZERO_TIME);
    }
}

}  // namespace mrca::system
