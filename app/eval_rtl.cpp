#include "app/eval_rtl.hpp"

#include <stdexcept>
#include <vector>

#include "app/eval_blocks.hpp"
#include "app/json_line.hpp"
#include "app/options.hpp"
#include "rtl/bridge/rtl_unit.hpp"
#include "tlm/config/json_fields.hpp"
#include "tlm/config/params_json.hpp"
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

namespace {

// The blocks `mrca eval --impl rtl` runs: the architecture's unit entry
// (timing), and the models, one per channel (the CORDIC's translate and
// rotate are two cores; the selector's model follows its CORDIC's
// micro-architecture).
struct EvalBlock {
    const char* block;
    const char* unit;  // the architecture's name of it
    system::UnitConfig system::ArchitectureConfig::*config;
    std::vector<axis::Unit> models;
};

const EvalBlock* eval_block(const std::string& block) {
    using axis::Unit;
    using system::ArchitectureConfig;
    static const EvalBlock table[] = {
        {"um", "update_unit", &ArchitectureConfig::update_unit, {axis::Unit::update_unit}},
        {"cd", "collision_unit", &ArchitectureConfig::collision_unit, {axis::Unit::collision_unit}},
        {"cordic", "cordic", &ArchitectureConfig::cordic, {axis::Unit::cordic_translate, axis::Unit::cordic_rotate}},
        {"vs", "velocity_selector", &ArchitectureConfig::velocity_selector, {axis::Unit::velocity_selector}},
    };
    for (const EvalBlock& b : table)
        if (block == b.block) return &b;
    return nullptr;
}

}  // namespace

bool RtlBlockRunner::supports(const std::string& block) { return block == "nbr" || eval_block(block) != nullptr; }

RtlBlockRunner::RtlBlockRunner(const std::string& block, const golden::ControllerParams& params,
                               const system::ArchitectureConfig& arch, rtl::RtlWaveforms* waves)
    : block_(block), params_(params) {
    if (block == "nbr") {
        try {
            nbr_ = rtl::make_neighbour_select_pins(arch.neighbour_lanes, arch.neighbour_grid_bits);
        } catch (const std::invalid_argument& e) {
            throw UsageError(std::string("--arch: ") + e.what());
        }
        if (waves != nullptr) {
            try {
                nbr_->open_trace(waves->file_for("neighbour_select"),
                                 static_cast<uint64_t>(arch.clock_ns * 1000.0 + 0.5));
            } catch (const std::runtime_error& e) {
                throw UsageError(e.what());
            }
        }
        return;
    }
    const EvalBlock* b = eval_block(block);
    if (b == nullptr) throw UsageError("--impl rtl: no RTL for '" + block + "' in this build");
    params_.normalise();
    const system::UnitConfig& u = arch.*(b->config);
    // The RTL has the micro-architecture's timing; an architecture that
    // overrides latency or II describes hardware that does not exist.
    system::UnitConfig standard = u;
    system::apply_micro_architecture(b->unit, standard, params_.cordic);
    if (standard.latency != u.latency || standard.ii != u.ii)
        throw UsageError(std::string("--impl rtl: the architecture sets ") + b->unit + " latency " +
                         std::to_string(u.latency) + ", II " + std::to_string(u.ii) + "; the '" +
                         u.micro_architecture + "' RTL has latency " + std::to_string(standard.latency) + ", II " +
                         std::to_string(standard.ii));
    const sc_core::sc_time period = sc_core::sc_time::from_value(
        static_cast<sc_core::sc_time::value_type>(arch.clock_ns * 1000.0 + 0.5));  // ps
    for (axis::Unit m : b->models) {
        const std::string& micro =
            m == axis::Unit::velocity_selector ? arch.cordic.micro_architecture : u.micro_architecture;
        std::unique_ptr<rtl::AxisPins> pins;
        try {
            pins = rtl::make_pins(m, micro, params_, arch.cordic.rotations_per_stage, arch.collision_unit.cd_stages());
        } catch (const std::invalid_argument& e) {
            throw UsageError(std::string("--impl rtl: ") + e.what());
        }
        sessions_.push_back(
            std::make_unique<Session>(("rtl_eval" + std::to_string(sessions_.size())).c_str(), period, std::move(pins)));
        if (waves == nullptr) continue;
        try {
            sessions_.back()->unit.trace_to(waves->file_for(axis::to_string(m)));
        } catch (const std::runtime_error& e) {
            throw UsageError(e.what());
        }
    }
}

RtlBlockRunner::~RtlBlockRunner() = default;

std::string RtlBlockRunner::eval_nbr(const json& line) {
    const std::vector<golden::NeighbourPosition> robots = nbr_input(line);
    golden::NeighbourSelectParams nbr = params_.nbr;
    config::read_neighbours(config::Fields(line, ""), nbr);
    if (robots.size() > nbr_->max_robots())
        throw config::ConfigError("robots", std::to_string(robots.size()) + " robots; the Verilated neighbour_select (" +
                                                nbr_->variant() + ") holds at most " +
                                                std::to_string(nbr_->max_robots()));
    const std::string problem = axis::neighbour_slots_problem(nbr);
    if (!problem.empty()) throw config::ConfigError("max_neighbours", problem);
    std::vector<std::vector<uint8_t>> beats;
    beats.reserve(robots.size());
    for (const golden::NeighbourPosition& r : robots) beats.push_back(axis::pack(axis::NeighbourSelectRobotIn{r, nbr}));
    const rtl::NeighbourPacket packet = nbr_->run(beats);
    std::vector<golden::NeighbourList> lists;
    lists.reserve(packet.lists.size());
    for (const std::vector<uint8_t>& l : packet.lists)
        lists.push_back(axis::unpack_neighbour_select_out(l.data(), l.size()));
    nlohmann::ordered_json out = nbr_output(lists);
    out["cycles"] = packet.latency_cycles;
    out["ii_cycles"] = packet.ii_cycles;
    return out.dump();
}

std::string RtlBlockRunner::eval(const json& line) {
    if (nbr_) return eval_nbr(line);
    protocol::TransactionTiming t;
    std::size_t used = 0;
    std::string out;
    if (block_ == "um") {
        const axis::Bytes r = sessions_[0]->call(axis::pack(um_input(line)), t);
        out = um_output(axis::unpack_update_unit_out(r.data(), r.size())).str();
    } else if (block_ == "cd") {
        const axis::Bytes r = sessions_[0]->call(axis::pack(cd_input(line)), t);
        out = cd_output(axis::unpack_collision_unit_out(r.data(), r.size())).str();
    } else if (block_ == "cordic") {
        const CordicInput in = cordic_input(line);
        used = in.rotate ? 1 : 0;
        if (in.rotate) {
            const axis::Bytes r = sessions_[1]->call(axis::pack(in.rotation), t);
            out = cordic_output(axis::unpack_cordic_rotate_out(r.data(), r.size())).str();
        } else {
            const axis::Bytes r = sessions_[0]->call(axis::pack(in.translate), t);
            out = cordic_output(axis::unpack_cordic_translate_out(r.data(), r.size())).str();
        }
    } else {
        const axis::Bytes r = sessions_[0]->call(axis::pack(vs_input(line, params_)), t);
        out = vs_output(axis::unpack_velocity_selector_out(r.data(), r.size()), params_).str();
    }
    const uint64_t cycles = sessions_[used]->unit.cycles(t.ready - t.accept);
    out.insert(out.size() - 1, ",\"cycles\":" + std::to_string(cycles));
    return out;
}

}  // namespace mrca::app
