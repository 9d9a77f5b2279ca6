#include "app/eval_rtl.hpp"

#include <stdexcept>
#include <vector>

#include "app/eval_blocks.hpp"
#include "app/json_line.hpp"
#include "app/options.hpp"
#include "rtl/bridge/rtl_unit.hpp"
#include "tlm/config/json_fields.hpp"
#include "tlm/protocol/axis_fields.hpp"
#include "tlm/protocol/timed_initiator.hpp"

namespace mrca::app {

using nlohmann::json;

// One initiator thread and the RtlUnit; each eval() simulates until the
// response (simulated time runs on from line to line).
class RtlBlockRunner::Session : public sc_core::sc_module {
  public:
    protocol::TimedInitiator port;
    rtl::RtlUnit unit;

    Session(const sc_core::sc_module_name& name, const sc_core::sc_time& period, std::unique_ptr<rtl::AxisPins> pins)
        : sc_module(name), port("port"), unit("unit", period, std::move(pins)) {
        port.socket.bind(unit.socket);
        unit.set_observer([this](const protocol::TransactionTiming& t) { last_ = t; });
        SC_HAS_PROCESS(Session);
        SC_THREAD(run);
    }

    axis::Bytes call(const axis::Bytes& request, protocol::TransactionTiming& timing) {
        request_ = request;
        done_ = false;
        pending_ = true;
        go_.notify(sc_core::SC_ZERO_TIME);
        while (!done_) {
            sc_core::sc_start();
            if (!done_ && !sc_core::sc_pending_activity()) throw std::runtime_error("the RTL unit did not answer");
        }
        timing = last_;
        return response_;
    }

  private:
    void run() {
        for (;;) {
            while (!pending_) wait(go_);
            pending_ = false;
            response_ = port.transport(request_, unit.pins().output_bytes(), 0);
            done_ = true;
        }
    }

    axis::Bytes request_, response_;
    bool pending_ = false, done_ = true;
    sc_core::sc_event go_;
    protocol::TransactionTiming last_;
};

bool RtlBlockRunner::supports(const std::string& block) { return block == "um" || block == "cd"; }

RtlBlockRunner::RtlBlockRunner(const std::string& block, const golden::ControllerParams& params,
                               const system::ArchitectureConfig& arch)
    : block_(block), params_(params) {
    if (!supports(block)) throw UsageError("--impl rtl: no RTL for '" + block + "' in this build");
    const bool um = block == "um";
    const char* name = um ? "update_unit" : "collision_unit";
    const system::UnitConfig& u = um ? arch.update_unit : arch.collision_unit;
    // The RTL has the micro-architecture's timing; an architecture that
    // overrides latency or II describes hardware that does not exist.
    system::UnitConfig standard = u;
    system::apply_micro_architecture(name, standard, params.cordic);
    if (standard.latency != u.latency || standard.ii != u.ii)
        throw UsageError(std::string("--impl rtl: the architecture sets ") + name + " latency " +
                         std::to_string(u.latency) + ", II " + std::to_string(u.ii) + "; the '" +
                         u.micro_architecture + "' RTL has latency " + std::to_string(standard.latency) + ", II " +
                         std::to_string(standard.ii));
    std::unique_ptr<rtl::AxisPins> pins;
    try {
        pins = rtl::make_pins(um ? rtl::RtlBlock::update_unit : rtl::RtlBlock::collision_unit, u.micro_architecture,
                              params);
    } catch (const std::invalid_argument& e) {
        throw UsageError(std::string("--impl rtl: ") + e.what());
    }
    const sc_core::sc_time period = sc_core::sc_time::from_value(
        static_cast<sc_core::sc_time::value_type>(arch.clock_ns * 1000.0 + 0.5));  // ps
    session_ = std::make_unique<Session>("rtl_eval", period, std::move(pins));
}

RtlBlockRunner::~RtlBlockRunner() = default;

std::string RtlBlockRunner::eval(const json& line) {
    protocol::TransactionTiming t;
    std::string out;
    if (block_ == "um") {
        const axis::Bytes r = session_->call(axis::pack(um_input(line)), t);
        out = um_output(axis::unpack_update_unit_out(r.data(), r.size())).str();
    } else {
        const axis::Bytes r = session_->call(axis::pack(cd_input(line)), t);
        out = cd_output(axis::unpack_collision_unit_out(r.data(), r.size())).str();
    }
    const uint64_t cycles = session_->unit.cycles(t.ready - t.accept);
    out.insert(out.size() - 1, ",\"cycles\":" + std::to_string(cycles));
    return out;
}

}  // namespace mrca::app
