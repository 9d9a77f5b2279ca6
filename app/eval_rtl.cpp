#include "app/eval_rtl.hpp"

#include <stdexcept>
#include <vector>

#include "app/json_line.hpp"
#include "app/options.hpp"
#include "rtl/bridge/rtl_unit.hpp"
#include "tlm/config/json_fields.hpp"
#include "tlm/protocol/axis_fields.hpp"
#include "tlm/protocol/timed_initiator.hpp"

namespace mrca::app {

using config::Fields;
using fixed::Q5_11;
using nlohmann::json;

namespace {

Q5_11 q5_11(const Fields& f, const char* key) { return Q5_11::from_raw(f.int16(key)); }

// The input fields as `mrca eval um` / `cd` read them (app/eval_blocks.cpp).
golden::UpdateUnitIn um_input(const json& j) {
    Fields f(j, "");
    f.only({"x", "y", "vx", "vy", "ax", "ay", "t"});
    golden::UpdateUnitIn in;
    in.x = q5_11(f, "x");
    in.y = q5_11(f, "y");
    in.vx = q5_11(f, "vx");
    in.vy = q5_11(f, "vy");
    in.ax = q5_11(f, "ax");
    in.ay = q5_11(f, "ay");
    in.t = f.uint16("t");
    return in;
}

golden::CollisionUnitIn cd_input(const json& j) {
    Fields f(j, "");
    f.only({"x1", "y1", "vx1", "vy1", "x2", "y2", "vx2", "vy2", "r2"});
    golden::CollisionUnitIn in;
    in.x1 = q5_11(f, "x1");
    in.y1 = q5_11(f, "y1");
    in.vx1 = q5_11(f, "vx1");
    in.vy1 = q5_11(f, "vy1");
    in.x2 = q5_11(f, "x2");
    in.y2 = q5_11(f, "y2");
    in.vx2 = q5_11(f, "vx2");
    in.vy2 = q5_11(f, "vy2");
    in.r2 = fixed::Q10_22::from_raw(f.uint32("r2"));
    return in;
}

JsonLine um_output(const golden::UpdateUnitOut& o) {
    return JsonLine()
        .num("xnew", o.xnew.raw())
        .num("ynew", o.ynew.raw())
        .num("vxnew", o.vxnew.raw())
        .num("vynew", o.vynew.raw())
        .flag("overflow", o.overflow);
}

JsonLine cd_output(const golden::CollisionUnitOut& o) {
    return JsonLine()
        .num("r_sq", o.r_sq)
        .num("vab_sq", o.vab_sq)
        .num("dot", o.dot)
        .wide("dot_sq", o.dot_sq)
        .wide("lhs", o.lhs)
        .wide("rhs", o.rhs)
        .flag("in_cone", o.in_cone)
        .flag("overlap", o.overlap)
        .flag("approaching", o.approaching)
        .flag("within_horizon", o.within_horizon)
        .flag("collision", o.collision);
}

}  // namespace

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
