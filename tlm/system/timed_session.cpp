#include "tlm/system/timed_session.hpp"

#include <stdexcept>

#include "tlm/protocol/timed_initiator.hpp"
#include "tlm/system/step_payload.hpp"

namespace mrca::system {

using sc_core::sc_time;

// The world side of the port: sends one step when asked, keeps the answer.
class TimedSession::Driver : public sc_core::sc_module {
  public:
    protocol::TimedInitiator port;

    Driver(const sc_core::sc_module_name& name, std::size_t robots) : sc_module(name), port("port"), robots_(robots) {
        port.set_errors_are_fatal(false);  // a failed step is reported in its outcome
        SC_HAS_PROCESS(Driver);
        SC_THREAD(run);
    }

    void request(const std::vector<golden::RobotState>& robots, const sc_time& at) {
        request_ = pack_states(robots);
        at_ = at;
        done_ = false;
        pending_ = true;
        go_.notify(sc_core::SC_ZERO_TIME);
    }
    bool done() const { return done_; }
    bool failed() const { return failed_; }
    const std::vector<uint8_t>& response() const { return response_; }
    sc_time issued() const { return issued_; }
    sc_time answered() const { return answered_; }

  private:
    void run() {
        for (;;) {
            while (!pending_) wait(go_);  // a request may predate this thread's first wait
            pending_ = false;
            if (at_ > sc_core::sc_time_stamp()) wait(at_ - sc_core::sc_time_stamp());
            issued_ = sc_core::sc_time_stamp();
            const uint64_t errors = port.stats().errors;
            response_ = port.transport(request_, robots_ * kCommandBytes, 0);
            failed_ = port.stats().errors != errors;
            answered_ = sc_core::sc_time_stamp();
            done_ = true;
        }
    }

    std::size_t robots_;
    std::vector<uint8_t> request_, response_;
    sc_time at_, issued_, answered_;
    bool done_ = true;
    bool pending_ = false;
    bool failed_ = false;
    sc_core::sc_event go_;
};

TimedSession::TimedSession(std::size_t robots, const golden::ControllerParams& params, const ArchitectureConfig& arch,
                           TraceRecorder* trace, const std::string& name, const UnitFactories& units)
    : accelerator_(std::make_unique<Accelerator>(name.c_str(), robots, params, arch, trace, units)),
      driver_(std::make_unique<Driver>((name + "_world").c_str(), robots)) {
    driver_->port.socket.bind(accelerator_->socket());
}

TimedSession::~TimedSession() = default;

Accelerator& TimedSession::accelerator() { return *accelerator_; }

StepOutcome TimedSession::step(const std::vector<golden::RobotState>& robots) {
    return step_at(robots, sc_core::sc_time_stamp());
}

StepOutcome TimedSession::step_at(const std::vector<golden::RobotState>& robots, const sc_time& at) {
    if (robots.size() != accelerator_->robots())
        throw std::invalid_argument("this accelerator was elaborated for " + std::to_string(accelerator_->robots()) +
                                    " robots, the step has " + std::to_string(robots.size()));
    const std::size_t before = accelerator_->control().steps().size();
    driver_->request(robots, at);
    // Run until the response: every process then waits, the kernel starves.
    while (!driver_->done()) {
        sc_core::sc_start();
        if (!driver_->done() && sc_core::sc_pending_activity() == false) break;
    }
    StepOutcome out;
    const auto& steps = accelerator_->control().steps();
    out.ok = driver_->done() && !driver_->failed() && steps.size() > before && steps.back().completed;
    out.issued = driver_->issued();
    out.answered = driver_->answered();
    if (steps.size() > before) {
        out.latency_cycles = steps.back().latency_cycles;
        out.result.counters = steps.back().counters;
    }
    if (out.ok) out.result.commands = unpack_commands(driver_->response().data(), driver_->response().size());
    return out;
}

}  // namespace mrca::system
