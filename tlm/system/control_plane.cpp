#include "tlm/system/control_plane.hpp"

#include "tlm/system/robot_controller.hpp"
#include "tlm/system/scheduler.hpp"
#include "tlm/system/step_payload.hpp"

namespace mrca::system {

const char* to_string(ControlChannel c) {
    switch (c) {
        case ControlChannel::um: return "um";
        case ControlChannel::cd: return "cd";
        case ControlChannel::vs: return "vs";
        case ControlChannel::translate: return "translate";
        case ControlChannel::rotate: return "rotate";
    }
    return "?";
}

bool refuse_step(const char* who, tlm::tlm_generic_payload& gp, std::size_t robots, uint64_t watchdog_trips) {
    if (gp.get_data_length() != robots * (kStateBytes + kCommandBytes)) {
        SC_REPORT_WARNING(who, ("step request of " + std::to_string(gp.get_data_length()) +
                                " bytes; this accelerator has " + std::to_string(robots) + " robots")
                                   .c_str());
        gp.set_response_status(tlm::TLM_BURST_ERROR_RESPONSE);
        return true;
    }
    if (watchdog_trips > 0) {  // the stuck step's controllers are still in it
        gp.set_response_status(tlm::TLM_GENERIC_ERROR_RESPONSE);
        return true;
    }
    return false;
}

void watchdog_trip(const char* who, tlm::tlm_generic_payload& gp, std::vector<StepRecord>& steps,
                   uint64_t latency_cycles, uint64_t watchdog_cycles) {
    SC_REPORT_WARNING(who, ("control step " + std::to_string(steps.size()) + " did not finish within " +
                            std::to_string(watchdog_cycles) + " cycles (watchdog)")
                               .c_str());
    gp.set_response_status(tlm::TLM_GENERIC_ERROR_RESPONSE);
    StepRecord rec;
    rec.latency_cycles = latency_cycles;
    rec.completed = false;
    steps.push_back(rec);
}

void count_commands(const std::vector<golden::RobotCommand>& commands, golden::StepCounters& k) {
    for (const golden::RobotCommand& c : commands) {
        k.iterations += c.iterations;
        k.fallbacks += c.fallback;
        k.overflows += c.overflow;
        k.reached += c.reached;
        k.avoided += c.avoided;
    }
}

namespace {

class TlmControlPlane final : public ControlPlane {
  public:
    TlmControlPlane(std::size_t robots, const golden::ControllerParams& params, const ArchitectureConfig& arch,
                    protocol::MemoryManager* mm) {
        std::vector<RobotController*> raw;
        const std::size_t c = arch.controller_count(static_cast<unsigned>(robots));
        const char* prefix = arch.controllers != 0 ? "controller" : "robot";
        for (std::size_t i = 0; i < c; ++i) {
            controllers_.push_back(std::make_unique<RobotController>((prefix + std::to_string(i)).c_str(), i, c,
                                                                     params, arch, mm));
            raw.push_back(controllers_.back().get());
        }
        scheduler_ = std::make_unique<Scheduler>("scheduler", robots, params, arch, raw);
        shared_ = arch.controllers != 0;
    }

    protocol::ThreadedTarget& target() override { return *scheduler_; }
    tlm::tlm_initiator_socket<>& port(std::size_t controller, ControlChannel c) override {
        RobotController& r = *controllers_.at(controller);
        switch (c) {
            case ControlChannel::um: return r.um.socket;
            case ControlChannel::cd: return r.cd.socket;
            case ControlChannel::vs: return r.vs.socket;
            case ControlChannel::translate: return r.translate.socket;
            case ControlChannel::rotate: break;
        }
        return r.rotate.socket;
    }
    const std::vector<StepRecord>& steps() const override { return scheduler_->steps(); }
    uint64_t watchdog_trips() const override { return scheduler_->watchdog_trips(); }
    void set_selector_cordic_calls(std::function<uint64_t()> f) override {
        scheduler_->set_selector_cordic_calls(std::move(f));
    }
    std::string impl() const override { return "tlm"; }
    std::size_t controllers() const override { return controllers_.size(); }
    std::vector<ControllerStats> controller_stats() const override {
        std::vector<ControllerStats> out;
        if (!shared_) return out;
        for (const auto& c : controllers_) out.push_back(c->stats());
        return out;
    }

  private:
    std::vector<std::unique_ptr<RobotController>> controllers_;
    std::unique_ptr<Scheduler> scheduler_;
    bool shared_ = false;
};

}  // namespace

std::unique_ptr<ControlPlane> make_tlm_control_plane(std::size_t robots, const golden::ControllerParams& params,
                                                     const ArchitectureConfig& arch, protocol::MemoryManager* mm) {
    return std::make_unique<TlmControlPlane>(robots, params, arch, mm);
}

}  // namespace mrca::system
