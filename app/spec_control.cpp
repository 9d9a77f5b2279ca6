// `mrca spec`'s control plane (docs/spec.md "The control plane"): the
// accelerator top over whole control steps. The expected commands come from
// golden::accelerator_step, the expected step latency from the timed model
// (system::TimedSession, as `mrca eval step --impl tlm` and `mrca accel`),
// which rtl/src/accelerator.v equals cycle for cycle
// (regress/equiv/accelerator_top_test.py). Bit maps come from
// system::pack_states / pack_commands, ports from the RTL through Yosys.
#include "app/spec_control.hpp"

#include "app/splitmix.hpp"
#include "app/synth.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <memory>
#include <sstream>

#include "app/eval_blocks.hpp"
#include "app/options.hpp"
#include "tlm/protocol/axis_fields.hpp"
#include "env/scenario/generators.hpp"
#include "tlm/golden/velocity_selector.hpp"
#include "tlm/system/step_payload.hpp"
#include "tlm/system/timed_session.hpp"

namespace mrca::app::spec {

namespace fs = std::filesystem;
using nlohmann::ordered_json;

namespace {

fixed::Q5_11 q(long v) { return fixed::Q5_11::from_raw(static_cast<int16_t>(std::clamp(v, -32768L, 32767L))); }

bool shared(const system::ArchitectureConfig& a) {
    for (const system::UnitConfig* u : {&a.update_unit, &a.collision_unit, &a.velocity_selector, &a.cordic})
        if (u->mapping == system::Mapping::shared) return true;
    return false;
}

// rtl/src/accelerator.v's parameters for this package (its header lists the
// architectures it equals): the controller's, as `mrca synth` sets them, then the top's own.
std::vector<std::pair<std::string, long>> accelerator_params(const ControlOptions& o) {
    const golden::ControllerParams& p = o.params;
    const system::ArchitectureConfig& a = o.arch;
    auto is_shared = [](const system::UnitConfig& u) { return u.mapping == system::Mapping::shared ? 1L : 0L; };
    std::vector<std::pair<std::string, long>> v = controller_params(p, o.robots);
    const std::vector<std::pair<std::string, long>> rest = {
        {"Tolerance", p.target_tolerance.raw()},
        {"UmPipelined", a.update_unit.micro_architecture == "pipelined"},
        {"UmShared", is_shared(a.update_unit)},
        {"UmUnits", a.update_unit.units(o.robots)},
        {"TFracBits", p.um.t_frac_bits},
        {"CdPipelined", a.collision_unit.micro_architecture == "pipelined"},
        {"CdShared", is_shared(a.collision_unit)},
        {"CdUnits", a.collision_unit.units(o.robots)},
        {"TauQ8_8", p.cd.tau.raw()},
        {"VsShared", is_shared(a.velocity_selector)},
        {"VsUnits", a.velocity_selector.units(o.robots)},
        {"CordicSerial", a.cordic.micro_architecture == "word_serial"},
        {"CordicShared", is_shared(a.cordic)},
        {"CordicUnits", a.cordic.units(o.robots)}};
    v.insert(v.end(), rest.begin(), rest.end());
    // Only when not the defaults, so that the other architectures' packages stay as they were.
    if (a.cordic.rotations_per_stage != 1) v.emplace_back("CordicRotationsPerStage", a.cordic.rotations_per_stage);
    if (const unsigned s = a.collision_unit.cd_stages_param()) v.emplace_back("CdStages", s);
    if (a.overlapped_controller) v.emplace_back("CtrlOverlap", 1);
    // Shared target checkers, at most one per robot (as mrca synth sets them).
    if (a.target_checkers != 0) v.emplace_back("TargetCheckers", a.rtl_target_checkers(o.robots));
    return v;
}

// ---- the steps ---------------------------------------------------------------------

golden::RobotState robot(long x, long y, long vx, long vy, long ax, long ay, long tx, long ty, long fs) {
    golden::RobotState r;
    r.x = q(x); r.y = q(y); r.vx = q(vx); r.vy = q(vy); r.ax = q(ax); r.ay = q(ay); r.tx = q(tx); r.ty = q(ty);
    r.free_steps = static_cast<uint16_t>(fs);
    return r;
}

// The scene's first step: start, initial velocity and acceleration, target.
std::vector<golden::RobotState> scene_step(const scenario::Scenario& s) {
    std::vector<golden::RobotState> out;
    fixed::Overflow ovf;
    for (const scenario::RobotSpec& r : s.robots) {
        golden::RobotState st;
        st.x = fixed::metres(r.start.x(), ovf);
        st.y = fixed::metres(r.start.y(), ovf);
        if (r.velocity) { st.vx = fixed::metres(r.velocity->x(), ovf); st.vy = fixed::metres(r.velocity->y(), ovf); }
        if (r.accel) { st.ax = fixed::metres(r.accel->x(), ovf); st.ay = fixed::metres(r.accel->y(), ovf); }
        st.tx = fixed::metres(r.target.x(), ovf);
        st.ty = fixed::metres(r.target.y(), ovf);
        out.push_back(st);
    }
    return out;
}

// One random step of n robots; the kind cycles through crowded, sparse,
// int16 extremes, at / just outside the target tolerance, all at targets.
std::vector<golden::RobotState> random_step(unsigned n, unsigned kind, long tol, SplitMix64& g) {
    static const long ext[] = {-32768, -32767, -1, 0, 1, 32767};
    std::vector<golden::RobotState> rs;
    for (unsigned j = 0; j < n; ++j) {
        switch (kind % 5) {
            case 0: {  // crowded: within 1.5 m, robot speeds
                const long x = g.uniform(-3072, 3072), y = g.uniform(-3072, 3072);
                rs.push_back(robot(x, y, g.uniform(-1024, 1024), g.uniform(-1024, 1024), g.uniform(-64, 64), g.uniform(-64, 64),
                                   g.uniform(-4096, 4096), g.uniform(-4096, 4096), g.uniform(0, 12)));
                break;
            }
            case 1:  // sparse: anywhere on the Q5.11 floor
                rs.push_back(robot(g.uniform(-30000, 30000), g.uniform(-30000, 30000), g.uniform(-2048, 2048),
                                   g.uniform(-2048, 2048), g.uniform(-256, 256), g.uniform(-256, 256),
                                   g.uniform(-30000, 30000), g.uniform(-30000, 30000), g.uniform(0, 65535)));
                break;
            case 2: {  // int16 extremes on every field
                long f[9];
                for (long& v : f) v = ext[g.next() % 6];
                rs.push_back(robot(f[0], f[1], f[2], f[3], f[4], f[5], f[6], f[7], f[8] < 0 ? 65535 : f[8]));
                break;
            }
            case 3: {  // on the tolerance (reached) or one LSB outside, along an axis or diagonally; robot 0
                       // of every such step exactly on it along x (the checker's <= decides)
                const long x = g.uniform(-8192, 8192), y = g.uniform(-8192, 8192);
                const long a = static_cast<long>(std::floor(tol / std::sqrt(2.0)));  // a^2 + a^2 <= tol^2
                const long off[6][2] = {{tol, 0}, {tol + 1, 0}, {0, -tol}, {0, -tol - 1}, {a, a}, {a + 1, a + 1}};
                const long* d = off[j == 0 ? 0 : g.next() % 6];
                rs.push_back(robot(x, y, g.uniform(-512, 512), g.uniform(-512, 512), 0, 0, x + d[0], y + d[1], g.uniform(0, 9)));
                break;
            }
            default: {  // every robot at its target
                const long x = g.uniform(-16000, 16000), y = g.uniform(-16000, 16000);
                rs.push_back(robot(x, y, g.uniform(-300, 300), g.uniform(-300, 300), 0, 0, x + g.uniform(-tol / 2, tol / 2),
                                   y + g.uniform(-tol / 2, tol / 2), g.uniform(0, 9)));
            }
        }
    }
    return rs;
}

struct Step {
    std::vector<golden::RobotState> robots;
    bool reset = false;  // the testbench resets the top before this step
    std::string origin;  // "random crowded", "thesis1", ...
    golden::StepResult result;
    uint64_t cycles = 0;
};

std::vector<Step> make_steps(const ControlOptions& o) {
    const unsigned nmax = o.robots;
    const long tol = o.params.target_tolerance.raw();
    static const char* kinds[] = {"random crowded", "random sparse", "int16 extremes", "at the tolerance",
                                  "all at targets"};
    std::vector<Step> steps;
    // The scenes first (those that fit), then random steps of N = 1..NMax in turn.
    for (const char* kind : {"thesis1", "thesis2", "head_on", "crossing", "default"}) {
        Step s{scene_step(scenario::make_scenario(kind)), false, std::string("scene ") + kind, {}, 0};
        if (s.robots.size() <= nmax && steps.size() < o.steps) steps.push_back(s);
    }
    if (steps.size() < o.steps && nmax >= 2) {
        scenario::GeneratorOptions g;
        g.robots = static_cast<int>(nmax);
        steps.push_back({scene_step(scenario::make_scenario("circle", g)), false, "scene circle", {}, 0});
    }
    SplitMix64 g{o.seed * 0x2545f4914f6cdd1dULL + 7};
    for (unsigned i = 0; steps.size() < o.steps; ++i) {
        const unsigned n = 1 + i % nmax, kind = (i / nmax) % 5;
        steps.push_back({random_step(n, kind, tol, g), false, kinds[kind], {}, 0});
    }
    // A shared pool's round-robin pointer carries over from step to step (RTL
    // and TLM alike) and the timed model is elaborated per N: with shared
    // pools the steps go in groups of one N, and the testbench resets the top
    // before each group, as a fresh timed model starts.
    if (shared(o.arch)) {
        std::stable_sort(steps.begin(), steps.end(),
                         [](const Step& a, const Step& b) { return a.robots.size() < b.robots.size(); });
        for (std::size_t i = 1; i < steps.size(); ++i)
            steps[i].reset = steps[i].robots.size() != steps[i - 1].robots.size();
    }
    return steps;
}

// Each step through the golden model (the commands) and the timed model (the
// cycles), one TimedSession per N (SystemC elaborates once: all are built first).
void evaluate(std::vector<Step>& steps, const ControlOptions& o) {
    std::map<std::size_t, std::unique_ptr<system::TimedSession>> sessions;
    for (const Step& s : steps)
        if (!sessions.count(s.robots.size()))
            sessions[s.robots.size()] = std::make_unique<system::TimedSession>(
                s.robots.size(), o.params, o.arch, nullptr, "spec_accelerator_n" + std::to_string(s.robots.size()));
    for (std::size_t i = 0; i < steps.size(); ++i) {
        Step& s = steps[i];
        s.result = golden::accelerator_step(s.robots, o.params);
        const system::StepOutcome t = sessions.at(s.robots.size())->step(s.robots);
        if (!t.ok) throw UsageError("--steps: step " + std::to_string(i) + ": the timed model did not finish it");
        if (system::pack_commands(t.result.commands) != system::pack_commands(s.result.commands) ||
            t.result.counters.overflows != s.result.counters.overflows)
            throw UsageError("--steps: step " + std::to_string(i) + ": the timed model's commands differ from the golden model's");
        s.cycles = t.latency_cycles;
    }
}

// TUSER of the commands beat: the overflowed predictions (counters.overflows
// counts those and the overflowed commands).
unsigned prediction_overflows(const golden::StepResult& r) {
    uint64_t c = r.counters.overflows;
    for (const golden::RobotCommand& k : r.commands) c -= k.overflow;
    return static_cast<unsigned>(c);
}

// ---- bit maps, probed from pack_states / pack_commands ---------------------------------

struct BitField {
    std::string name;
    unsigned lsb = 0, width = 0;
    std::string format;
};

// The bits a value sets in the packed bytes of one robot.
template <class Pack>
BitField probe(const std::string& name, const std::string& format, Pack pack) {
    const std::vector<uint8_t> b = pack();
    BitField f{name, 0, 0, format};
    int lo = -1, hi = -1;
    for (std::size_t i = 0; i < b.size() * 8; ++i)
        if ((b[i / 8] >> (i % 8)) & 1) {
            if (lo < 0) lo = static_cast<int>(i);
            hi = static_cast<int>(i);
        }
    f.lsb = static_cast<unsigned>(lo);
    f.width = static_cast<unsigned>(hi - lo + 1);
    return f;
}

std::vector<BitField> state_map() {
    std::vector<BitField> m;
    const char* names[] = {"x", "y", "vx", "vy", "ax", "ay", "tx", "ty"};
    const char* formats[] = {"Q5.11 m", "Q5.11 m", "Q5.11 m/s", "Q5.11 m/s", "Q5.11 m/s^2", "Q5.11 m/s^2",
                             "Q5.11 m, target", "Q5.11 m, target"};
    for (int k = 0; k < 8; ++k)
        m.push_back(probe(names[k], formats[k], [k] {
            golden::RobotState r;
            fixed::Q5_11* f[] = {&r.x, &r.y, &r.vx, &r.vy, &r.ax, &r.ay, &r.tx, &r.ty};
            *f[k] = fixed::Q5_11::from_raw(-1);
            return system::pack_states({r});
        }));
    m.push_back(probe("free_steps",
                      "uint16, thesis: collision-free steps so far (path planner after K); "
                      "rvo: steps waited, then the detour's count",
                      [] {
        golden::RobotState r;
        r.free_steps = 0xFFFF;
        return system::pack_states({r});
    }));
    return m;
}

std::vector<BitField> command_map() {
    std::vector<BitField> m;
    auto one = [](auto set) {
        return [set] {
            golden::RobotCommand c;
            set(c);
            return system::pack_commands({c});
        };
    };
    m.push_back(probe("vx", "Q5.11 m/s, commanded", one([](golden::RobotCommand& c) { c.vx = fixed::Q5_11::from_raw(-1); })));
    m.push_back(probe("vy", "Q5.11 m/s, commanded", one([](golden::RobotCommand& c) { c.vy = fixed::Q5_11::from_raw(-1); })));
    m.push_back(probe("iterations", "uint16, selector calls", one([](golden::RobotCommand& c) { c.iterations = 0xFFFF; })));
    m.push_back(probe("free_steps", "uint16, the updated count (thesis: collision-free steps; rvo: steps waited or on the detour)",
                      one([](golden::RobotCommand& c) { c.free_steps = 0xFFFF; })));
    m.push_back(probe("reached", "flag: stopped at its target", one([](golden::RobotCommand& c) { c.reached = true; })));
    m.push_back(probe("avoided", "flag: the preferred velocity collided", one([](golden::RobotCommand& c) { c.avoided = true; })));
    m.push_back(probe("fallback", "flag: no free candidate, stop", one([](golden::RobotCommand& c) { c.fallback = true; })));
    m.push_back(probe("biased", "flag: rvo right-hand rule applied", one([](golden::RobotCommand& c) { c.biased = true; })));
    m.push_back(probe("overflow", "flag: a result saturated", one([](golden::RobotCommand& c) { c.overflow = true; })));
    m.push_back(probe("made_way", "flag: rvo make way, a robot at its target stepping aside (0 unless make_way is on)",
                      one([](golden::RobotCommand& c) { c.made_way = true; })));
    return m;
}

std::string bit_range(unsigned lsb, unsigned width) {
    return width == 1 ? std::to_string(lsb) : std::to_string(lsb + width - 1) + ":" + std::to_string(lsb);
}

std::string map_table(const std::vector<BitField>& m, unsigned bits) {
    std::ostringstream o;
    o << "| bits (robot j: + j*" << bits << ") | field | width | format |\n|---|---|---|---|\n";
    unsigned next = 0;
    for (const BitField& f : m) {
        if (f.lsb > next)
            o << "| " << bit_range(next, f.lsb - next) << " | reserved | " << f.lsb - next << " | 0 |\n";
        o << "| " << bit_range(f.lsb, f.width) << " | `" << f.name << "` | " << f.width << " | " << f.format << " |\n";
        next = f.lsb + f.width;
    }
    if (next < bits) o << "| " << bit_range(next, bits - next) << " | reserved | " << bits - next << " | 0 |\n";
    return o.str();
}

// ---- the RTL's parameter list ---------------------------------------------------------------

struct Param {
    std::string name, value, comment;
};
// "parameter integer Name = value,  // comment" and "parameter [31:0] Name = ...".
std::vector<Param> parameters(const fs::path& file) {
    std::vector<Param> out;
    std::ifstream f(file);
    std::string line;
    while (std::getline(f, line)) {
        if (line.find(") (") != std::string::npos) break;  // the port list
        const std::size_t p = line.find("parameter");
        if (p == std::string::npos || line.find_first_not_of(" \t") != p) continue;
        std::string comment;
        std::string body = line.substr(p + 9);
        if (const std::size_t c = body.find("//"); c != std::string::npos) {
            comment = body.substr(c + 2);
            body = body.substr(0, c);
        }
        const std::size_t eq = body.find('=');
        if (eq == std::string::npos) continue;
        auto trim = [](std::string s) {
            const std::size_t a = s.find_first_not_of(" \t,"), b = s.find_last_not_of(" \t,");
            return a == std::string::npos ? std::string() : s.substr(a, b - a + 1);
        };
        std::string name = trim(body.substr(0, eq));
        name = name.substr(name.find_last_of(" \t]") == std::string::npos ? 0 : name.find_last_of(" \t]") + 1);
        out.push_back({name, trim(body.substr(eq + 1)), trim(comment)});
    }
    return out;
}

std::string md(const std::string& s) {
    std::string o;
    for (char c : s) o += c == '|' ? std::string("\\|") : std::string(1, c);
    return o;
}

// ---- the testbench -------------------------------------------------------------------

std::string testbench(const std::vector<std::pair<std::string, long>>& params,
                      std::size_t steps, uint64_t max_cycles) {
    std::ostringstream v;
    v << "// tb_accelerator: self-checking testbench of the accelerator top (rtl/accelerator.v)\n"
      << "// over whole control steps. Generated by `mrca spec`; do not edit (regenerate the\n"
      << "// package). Plain Verilog-2005: Icarus Verilog (iverilog -g2005) and Verilator\n"
      << "// (--binary --timing) run it as it is.\n"
      << "//\n"
      << "// Reads the step vectors with $readmemh (one line per step): the step beat (TDATA,\n"
      << "// TUSER = n_robots), the expected commands beat (TDATA, TUSER = overflowed\n"
      << "// predictions), the step latency the timed model reports and whether to reset the\n"
      << "// top before the step. Offers the steps with seeded random TVALID gaps, takes the\n"
      << "// commands with seeded random TREADY back-pressure (four modes, by step index mod 4),\n"
      << "// and checks every commands beat (TDATA bit for bit, TUSER, TLAST 1, held stable while\n"
      << "// stalled), the latency (the edge accepting the step to the edge after which the\n"
      << "// commands TVALID is high; the next step is accepted only after the commands beat is\n"
      << "// taken, so no stall delays it), one step at a time, and no commands beat without a\n"
      << "// step. Ends with \"PASS accelerator n/n\", or the first mismatches (step index first)\n"
      << "// and \"FAIL accelerator ...\". Verilog-2005 has no exit status: run_tests.sh passes a\n"
      << "// run only on its PASS line.\n"
      << "`timescale 1ns/1ps\n`default_nettype none\n\nmodule tb_accelerator;\n\n"
      << "  // The top's parameters: this package's configuration and architecture.\n";
    for (const auto& [k, val] : params) v << "  parameter integer " << k << " = " << val << ";\n";
    v << "  parameter integer Seed = 1;  // TVALID gaps and TREADY back-pressure\n"
      << "  localparam integer NSteps = " << steps << ";\n"
      << "  parameter integer Steps = NSteps;  // the first Steps steps run (run_tests.sh: fewer on Icarus)\n"
      << "  localparam integer Run = (Steps < NSteps) ? Steps : NSteps;\n"
      << "  localparam integer SW = NMax * 144;  // step TDATA\n"
      << "  localparam integer CW = NMax * 80;   // commands TDATA\n"
      << "  localparam integer MaxShow = 10;     // failed checks printed; the run stops at the tenth\n"
      << "  localparam integer Timeout = " << 4 * max_cycles + 2000 << ";  // cycles with nothing moving: a hang\n\n"
      << "  reg aclk = 1'b0;\n  reg aresetn = 1'b0;\n  always #5 aclk = ~aclk;\n\n"
      << "  reg [SW-1:0] step_d [0:NSteps-1];\n  reg [15:0] step_u [0:NSteps-1];\n"
      << "  reg [CW-1:0] cmd_d [0:NSteps-1];\n  reg [15:0] cmd_u [0:NSteps-1];\n"
      << "  reg [31:0] cycles [0:NSteps-1];  // step latency, timed model\n"
      << "  reg [3:0] rst [0:NSteps-1];      // 1: reset the top before this step\n\n"
      << "  reg sv;  wire sr;  reg [SW-1:0] sd;  reg [15:0] su;\n"
      << "  wire cv; reg cr;  wire [CW-1:0] cd;  wire [15:0] cu;  wire cl;\n\n"
      << "  accelerator #(\n";
    for (std::size_t i = 0; i < params.size(); ++i)
        v << "    ." << params[i].first << "(" << params[i].first << ")" << (i + 1 < params.size() ? "," : "") << "\n";
    v << "  ) dut (\n"
      << "    .aclk(aclk), .aresetn(aresetn),\n"
      << "    .s_axis_step_tvalid(sv), .s_axis_step_tready(sr), .s_axis_step_tdata(sd),\n"
      << "    .s_axis_step_tuser(su), .s_axis_step_tlast(1'b1),\n"
      << "    .m_axis_commands_tvalid(cv), .m_axis_commands_tready(cr), .m_axis_commands_tdata(cd),\n"
      << "    .m_axis_commands_tuser(cu), .m_axis_commands_tlast(cl)\n  );\n\n"
      << "  // xorshift32: the same sequence in every simulator.\n"
      << "  function [31:0] xorshift;\n    input [31:0] x;\n    reg [31:0] y;\n    begin\n"
      << "      y = x ^ (x << 13);\n      y = y ^ (y >> 17);\n      xorshift = y ^ (y << 5);\n    end\n  endfunction\n"
      << "  // Modes by step index mod 4: none; gaps 1/4, ready 5/8; no gaps, ready 1/4; gaps 3/4, ready 1/2.\n"
      << "  function present;\n    input [31:0] r;\n    input integer s;\n    begin\n"
      << "      case (s % 4)\n        0: present = 1'b1;\n        1: present = r[1:0] != 2'd0;\n"
      << "        2: present = 1'b1;\n        default: present = r[1:0] == 2'd0;\n      endcase\n    end\n  endfunction\n"
      << "  function ready;\n    input [31:0] r;\n    input integer s;\n    begin\n"
      << "      case (s % 4)\n        0: ready = 1'b1;\n        1: ready = r[2:0] < 3'd5;\n"
      << "        2: ready = r[1:0] == 2'd0;\n        default: ready = r[0];\n      endcase\n    end\n  endfunction\n\n"
      << "  integer cyc, nacc, nout, nerr, idle, drain, next, acc_at, lat, hold, n_reset;\n"
      << "  reg taken, seen, stall;\n  reg [CW-1:0] pd;\n  reg [15:0] pu;\n  reg pl;\n  reg [31:0] rs, rc;\n\n"
      << "  initial begin\n"
      << "    $readmemh(\"vectors/accelerator/s_axis_step.hex\", step_d);\n"
      << "    $readmemh(\"vectors/accelerator/s_axis_step_tuser.hex\", step_u);\n"
      << "    $readmemh(\"vectors/accelerator/m_axis_commands.hex\", cmd_d);\n"
      << "    $readmemh(\"vectors/accelerator/m_axis_commands_tuser.hex\", cmd_u);\n"
      << "    $readmemh(\"vectors/accelerator/cycles.hex\", cycles);\n"
      << "    $readmemh(\"vectors/accelerator/reset.hex\", rst);\n"
      << "    cyc = 0; nacc = 0; nout = 0; nerr = 0; idle = 0; drain = 0; next = 0; acc_at = 0; hold = 0;\n"
      << "    n_reset = 0; taken = 1'b0; seen = 1'b0; stall = 1'b0; pd = 0; pu = 0; pl = 1'b0;\n"
      << "    sv = 1'b0; sd = 0; su = 16'd0; cr = 1'b0;\n"
      << "    rs = 32'h6a09e667 ^ Seed; rc = 32'h9e3779b9 ^ Seed;\n"
      << "    repeat (4) @(negedge aclk);\n    aresetn = 1'b1;\n  end\n\n"
      << "  // The driver: new values half a cycle after each edge.\n"
      << "  always @(negedge aclk) begin\n"
      << "    if (taken) begin\n      sv = 1'b0;\n      next = next + 1;\n      taken = 1'b0;\n    end\n"
      << "    if (hold > 0) begin\n"
      << "      // a reset between steps: low for 3 cycles\n"
      << "      hold = hold - 1;\n      aresetn = hold == 0;\n"
      << "    end else if (aresetn) begin\n"
      << "      rs = xorshift(rs);\n"
      << "      if (!sv && next < Run && nout == next && rst[next] != 0 && n_reset <= next) begin\n"
      << "        n_reset = next + 1;\n        hold = 3;\n        aresetn = 1'b0;\n"
      << "      end else if (!sv && next < Run && (rst[next] == 0 || n_reset > next) && present(rs, next)) begin\n"
      << "        sv = 1'b1;\n        sd = step_d[next];\n        su = step_u[next];\n      end\n"
      << "      rc = xorshift(rc);\n      cr = ready(rc, nout);\n"
      << "    end\n  end\n\n";
    auto fail = [&](const std::string& ind, const std::string& fmt, const std::string& args) {
        v << ind << "nerr = nerr + 1;\n" << ind << "if (nerr <= MaxShow) $display(\"MISMATCH accelerator step " << fmt
          << "\", " << args << ");\n";
    };
    v << "  // The monitor: samples at each rising edge, before the top's registers change.\n"
      << "  always @(posedge aclk) begin\n"
      << "    cyc = cyc + 1;\n    idle = idle + 1;\n"
      << "    if (aresetn) begin\n"
      << "      if (cv) begin\n"
      << "        if (nout >= nacc) begin\n";
    fail("          ", "%0d: commands TVALID without an accepted step", "nout");
    v << "        end else if (!seen) begin\n"
      << "          seen = 1'b1;\n          lat = cyc - 1 - acc_at;\n"
      << "          if (lat != cycles[nout]) begin\n";
    fail("            ", "%0d: latency %0d cycles, expected %0d (timed model)", "nout, lat, cycles[nout]");
    v << "          end\n        end\n"
      << "        if (stall && (cd !== pd || cu !== pu || cl !== pl)) begin\n";
    fail("          ", "%0d: commands TDATA/TUSER/TLAST changed while stalled", "nout");
    v << "        end\n"
      << "        if (cr && nout < nacc) begin\n"
      << "          if (cd !== cmd_d[nout]) begin\n";
    fail("            ", "%0d: commands TDATA %h, expected %h", "nout, cd, cmd_d[nout]");
    v << "          end\n"
      << "          if (cu !== cmd_u[nout] || cl !== 1'b1) begin\n";
    fail("            ", "%0d: commands TUSER %h TLAST %b, expected %h 1", "nout, cu, cl, cmd_u[nout]");
    v << "          end\n"
      << "          nout = nout + 1;\n          seen = 1'b0;\n          idle = 0;\n        end\n"
      << "      end else if (stall) begin\n";
    fail("        ", "%0d: commands TVALID dropped before TREADY", "nout");
    v << "      end\n"
      << "      stall = cv && !cr;\n      pd = cd;\n      pu = cu;\n      pl = cl;\n"
      << "      if (sv && sr) begin\n"
      << "        if (nacc != nout) begin\n";
    fail("          ", "%0d: accepted before the previous step's commands were taken", "nacc");
    v << "        end\n"
      << "        acc_at = cyc;\n        nacc = nacc + 1;\n        taken = 1'b1;\n        idle = 0;\n"
      << "      end\n"
      << "    end else begin\n      stall = 1'b0;\n      seen = 1'b0;\n      idle = 0;\n    end\n"
      << "    if (nerr >= MaxShow) begin\n"
      << "      $display(\"FAIL accelerator %0d/%0d: stopped after %0d failed checks\", nout, Run, nerr);\n"
      << "      $finish;\n    end\n"
      << "    if (idle > Timeout) begin\n"
      << "      $display(\"MISMATCH accelerator step %0d: nothing moved for %0d cycles (%0d accepted, %0d out)\", nout, Timeout, nacc, nout);\n"
      << "      $display(\"FAIL accelerator %0d/%0d: timeout\", nout, Run);\n"
      << "      $finish;\n    end\n"
      << "    if (nout == Run) begin\n"
      << "      // a few more cycles: no commands beat may follow the last one\n"
      << "      drain = drain + 1;\n"
      << "      if (drain > 64) begin\n"
      << "        if (nerr == 0) $display(\"PASS accelerator %0d/%0d\", nout, Run);\n"
      << "        else $display(\"FAIL accelerator %0d/%0d: %0d failed checks\", nout, Run, nerr);\n"
      << "        $finish;\n      end\n    end\n"
      << "  end\n\nendmodule\n\n`default_nettype wire\n";
    return v.str();
}

// ---- the datasheet --------------------------------------------------------------------

long median(std::vector<long> v) {
    std::sort(v.begin(), v.end());
    return v.empty() ? 0 : v[(v.size() - 1) / 2];
}

std::string datasheet(const ControlOptions& o, const std::vector<RtlPort>& ports, const std::vector<Param>& rparams,
                      const std::vector<std::pair<std::string, long>>& params, const std::vector<Step>& steps,
                      const ControlBlock& cb) {
    const golden::ControllerParams& p = o.params;
    std::ostringstream d;
    d << "# accelerator datasheet\n\n"
      << "<!-- Generated by mrca spec from the RTL (ports read by Yosys, parameter list), system::pack_states / "
         "pack_commands, the golden model and the timed model; do not edit. -->\n\n"
      << "Verilog module `accelerator` (`../rtl/accelerator.v`): the scheduler (`../rtl/scheduler.v`) with NMax "
         "robot controllers (`../rtl/robot_controller.v`) wired straight to the units. Policy `"
      << golden::to_string(p.policy) << "`, architecture `" << o.arch.name << "`, NMax " << o.robots << ", clock "
      << o.arch.clock_ns << " ns.\n\n"
      << "## Function\n\n"
      << "One control step per beat: the step beat carries every robot's state and target, the commands beat every "
         "robot's next velocity command. Bit-exact with `golden::accelerator_step` (`tlm/golden/robot_controller.cpp` "
         "of the project), and cycle for cycle equal to the project's timed model of the same architecture.\n\n"
      << "## Control-step protocol\n\n"
      << "1. **Step.** The step beat is accepted at edge A (TREADY is high while the top is idle). TUSER = n_robots "
         "(1..NMax); robots j >= n do not exist.\n"
      << "2. **Target checker** (scheduler, " << o.arch.scheduler_cycles
      << " cycles): `dx = tx - x`, `dy = ty - y`, `reached = dx^2 + dy^2 <= Tolerance^2` (Tolerance "
      << p.target_tolerance.raw() << " = " << p.target_tolerance.raw() / 2048.0
      << " m). The controllers start at A + " << o.arch.scheduler_cycles << ".\n"
      << "3. **Prediction.** Each existing controller sends its robot's state to an update unit (zero velocity and "
         "acceleration if it reached its target).\n"
      << "4. **Barrier `all_predicted`**: the AND of the existing controllers' `pred_done`; every controller waits "
         "for it, then sees every robot's prediction.\n"
      << "5. **Controllers.** A robot that reached its target is commanded to stop. Any other: the preferred "
         "velocity (" << (p.policy == golden::Policy::rvo ? "path planner, right-hand rule bias while another robot is close ahead"
                                                              : "current velocity, or the path planner's after K free steps")
      << "), then candidates until one is free: update unit, collision unit against every other robot (one batch "
         "of n-1 beats), velocity selector; at most MaxIterations (" << p.max_iterations
      << ") selector calls, else the safe fallback (stop).\n"
      << "6. **Commands.** When the last existing controller has its command, the commands beat is valid (TDATA: "
         "robot j's command, robots >= n zero; TUSER: the number of predictions that overflowed). The top is idle "
         "again after the commands handshake at edge C: the next step can be accepted at C + 1.\n\n"
      << "A step with TUSER 0 or above NMax starts no controller: its commands beat is valid just after A, all zero, "
         "with TUSER 0xFFFF.\n\n";
    d << "## Ports\n\nRead from the RTL (Yosys `write_json`, at the RTL's default NMax = 8; the step TDATA is NMax*144 "
         "bits, the commands TDATA NMax*80):\n\n| port | direction | width |\n|---|---|---|\n";
    for (const RtlPort& pt : ports) d << "| `" << pt.name << "` | " << pt.direction << " | " << pt.width << " |\n";
    d << "\n## AXI4-Stream channels\n\n"
      << "Robot j's fields at bit `j*144` of the step TDATA and `j*80` of the commands TDATA, little end first "
         "(probed from the project's `pack_states` / `pack_commands`). TLAST: 1 on every beat (input ignored).\n\n"
      << "**s_axis_step** (in), TDATA NMax*144 bits, TUSER[15:0] = n_robots\n\n" << map_table(state_map(), 144)
      << "\n**m_axis_commands** (out), TDATA NMax*80 bits, TUSER[15:0] = overflowed predictions\n\n"
      << map_table(command_map(), 80) << "\n";
    std::map<std::size_t, std::vector<long>> by_n;
    for (const Step& s : steps) by_n[s.robots.size()].push_back(static_cast<long>(s.cycles));
    const std::string checkers =
        o.arch.target_checkers == 0
            ? std::string()
            : " plus ceil(n / " + std::to_string(o.arch.rtl_target_checkers(o.robots)) +
                  ") with the shared target checkers (`TargetCheckers`: that many robots a cycle)";
    d << "## Timing\n\n"
      << "Latency as AMD PG085 defines it: from the rising edge that accepts the step beat to the first edge after "
         "which the commands TVALID is high. It depends on the data: " << o.arch.scheduler_cycles
      << " target-checker cycles" << checkers << ", one prediction (update-unit latency + 1 to take the result), the barrier "
         "(1 cycle), then per controller the sum over its candidates of one update-unit prediction, one batch of "
         "n-1 collision-unit beats (n-1 beats and the unit's latency, fewer with several units or a pipelined unit) "
         "and a velocity selection, each followed by one decision cycle; the slowest controller (and, with shared "
         "pools, the arbitration) sets the step. A robot at its target costs none of it: a step with every robot "
         "at its target takes the fixed part only, SchedulerCycles + 1 (the prediction request) + the update "
         "unit's latency + 1 (the result taken) + 1 (the barrier) = "
      << o.arch.scheduler_cycles + o.arch.update_unit.latency + 3
      << " cycles with per-robot update units" << (checkers.empty() ? "" : ", plus the shared checkers' cycles") << ". The timed model's step latency over this package's "
      << steps.size() << " steps (its `cycles`, what the testbench checks per step):\n\n"
      << "| robots | steps | min | median | max |\n|---|---|---|---|---|\n";
    for (const auto& [n, v] : by_n)
        d << "| " << n << " | " << v.size() << " | " << *std::min_element(v.begin(), v.end()) << " | " << median(v)
          << " | " << *std::max_element(v.begin(), v.end()) << " |\n";
    d << "| all | " << steps.size() << " | " << cb.min_cycles << " | " << cb.median_cycles << " | " << cb.max_cycles
      << " |\n\n"
      << "One step at a time: the next step is accepted at the earliest one edge after the commands beat is taken "
         "(II = latency + 1 with the commands taken at once).\n\n"
      << "## Back-pressure and reset\n\n"
      << "A stalled commands beat holds TVALID, TDATA, TUSER and TLAST until taken; the step TREADY stays low until "
         "then. `aresetn` is synchronous and active low and clears everything; a shared pool's round-robin pointer "
         "starts at unit 0 after reset and carries over from step to step otherwise.\n\n"
      << "## Parameters\n\nRead from the RTL's parameter list (default and comment); the package's value is what "
         "the testbench sets:\n\n| parameter | RTL default | this package | RTL comment |\n|---|---|---|---|\n";
    for (const Param& rp : rparams) {
        std::string here = "-";
        for (const auto& [k, val] : params)
            if (k == rp.name) here = std::to_string(val);
        d << "| `" << rp.name << "` | " << md(rp.value) << " | " << here << " | " << md(rp.comment) << " |\n";
    }
    d << "\n## Vectors and testbench\n\n"
      << "- " << steps.size() << " whole steps, `../vectors/accelerator/`: `s_axis_step.hex` (TDATA), "
         "`s_axis_step_tuser.hex`, `m_axis_commands.hex` (TDATA), `m_axis_commands_tuser.hex`, `cycles.hex` (the "
         "timed model's latency, hex), `reset.hex` (1: the testbench resets the top before the step), one line per "
         "step for `$readmemh`; `steps.jsonl` (`mrca eval step` inputs) and `expected.jsonl` (what `mrca eval step "
         "--impl tlm` prints for them, one N per run). First the scenes that fit NMax (the thesis' test cases 1 "
         "and 2, head-on, crossing, the demo scene, a circle of NMax), then seeded random steps of N = 1..NMax in "
         "turn: crowded, sparse, int16 extremes, robots on or one LSB outside the target tolerance, all at "
         "targets." << (shared(o.arch) ? " With shared pools the steps are grouped by N and the top is reset "
                                          "before each group (the round-robin pointer carries over otherwise)."
                                        : "")
      << "\n- Testbench `../tb/tb_accelerator.v` (parameter `Steps`: the first Steps steps only); `./run_tests.sh "
         "accelerator` in the package runs all " << steps.size() << " steps on Verilator and the first "
      << cb.icarus_steps << " on Icarus Verilog (`MRCA_SPEC_ICARUS_STEPS` overrides; Icarus simulates the whole "
         "top at a few hundred cycles a second).\n\n"
      << "## Known limitations\n\n"
      << "The package's vectors hold NMax robot slots: the testbench sets the top's NMax to " << o.robots
      << ". `candidates_per_batch` is 1 and every other robot is a neighbour (the RTL has no neighbour selection). "
         "A pool of collision units of different latencies could reorder one controller's results, which the RTL "
         "controller does not accept (every shipped architecture has one latency per kind).\n";
    return d.str();
}

std::string lines(const std::vector<std::string>& v) {
    std::string t;
    for (const std::string& l : v) t += l + "\n";
    return t;
}

// ---- the scheduler and the robot controller: the testbench plays the units ---------------

// The controller's five unit channels: port infix, the unit's field table.
struct UnitChannel {
    const char* name;
    axis::Unit unit;
};
const UnitChannel kChannels[] = {{"um", axis::Unit::update_unit},
                                 {"cd", axis::Unit::collision_unit},
                                 {"vs", axis::Unit::velocity_selector},
                                 {"translate", axis::Unit::cordic_translate},
                                 {"rotate", axis::Unit::cordic_rotate}};
constexpr std::size_t kNChannels = 5;

unsigned req_bits(axis::Unit u) { return static_cast<unsigned>(axis::request_bytes(u) * 8); }
unsigned resp_bits(axis::Unit u) { return static_cast<unsigned>(axis::response_bytes(u) * 8); }

struct ChannelLog {
    std::vector<std::string> req, resp;  // hex, in request order, concatenated over the steps
};
using RobotLogs = std::vector<std::array<ChannelLog, kNChannels>>;

// The golden units, recording each request and its response on the channel
// of the robot whose controller issues it. The selector's own CORDIC calls
// are inside the selector, not on a controller channel (the RTL selector has
// its own cores), as in regress/equiv/scheduler_equiv_test.cpp.
class Recorder final : public golden::Datapath {
  public:
    Recorder(const golden::ControllerParams& p, RobotLogs& logs) : p_(p), cordic_(p.cordic), vs_cordic_(p.cordic), logs_(logs) {}
    std::size_t robot = 0;

    void update_units(const golden::UpdateUnitIn* in, golden::UpdateUnitOut* out, std::size_t n) override {
        for (std::size_t k = 0; k < n; ++k) {
            out[k] = golden::update_unit(in[k], p_.um);
            put(0, axis::pack(in[k]), axis::pack(out[k]));
        }
    }
    void collision_units(const golden::CollisionUnitIn* in, golden::CollisionUnitOut* out, std::size_t n) override {
        for (std::size_t k = 0; k < n; ++k) {
            out[k] = golden::collision_unit(in[k], p_.cd);
            put(1, axis::pack(in[k]), axis::pack(out[k]));
        }
    }
    void velocity_selectors(const golden::VelocitySelectorIn* in, golden::VelocitySelectorOut* out,
                            std::size_t n) override {
        for (std::size_t k = 0; k < n; ++k) {
            out[k] = golden::velocity_selector(in[k], p_.vs, vs_cordic_);
            put(2, axis::pack(in[k]), axis::pack(out[k]));
        }
    }
    golden::CordicTranslateOut translate(fixed::Fix16_14 x, fixed::Fix16_14 y) override {
        const golden::CordicTranslateOut o = cordic_.translate(x, y);
        put(3, axis::pack(axis::CordicTranslateIn{x, y}), axis::pack(o));
        return o;
    }
    golden::CordicRotateOut rotate(fixed::Fix16_14 x, fixed::Fix16_14 y, fixed::Fix16_13 phase) override {
        const golden::CordicRotateOut o = cordic_.rotate(x, y, phase);
        put(4, axis::pack(axis::CordicRotateIn{x, y, phase}), axis::pack(o));
        return o;
    }

  private:
    void put(std::size_t ch, const axis::Bytes& rq, const axis::Bytes& rs) {
        logs_.at(robot)[ch].req.push_back(hex_bytes(rq.data(), rq.size()));
        logs_.at(robot)[ch].resp.push_back(hex_bytes(rs.data(), rs.size()));
    }
    const golden::ControllerParams& p_;
    golden::GoldenCordic cordic_, vs_cordic_;
    RobotLogs& logs_;
};

// What the scheduler hands its controllers per step (reached, every
// prediction), and every controller's requests: golden::accelerator_step's
// pieces, one robot at a time.
struct ControllerVectors {
    RobotLogs logs;
    std::vector<std::string> reached, predicted, pred_overflow;  // per step, hex
};

ControllerVectors controller_vectors(const std::vector<Step>& steps, const ControlOptions& o) {
    golden::ControllerParams q = o.params;
    q.normalise();
    ControllerVectors cv;
    cv.logs.resize(o.robots);
    Recorder rec(q, cv.logs);
    auto bits_hex = [](const std::vector<bool>& b) {
        std::vector<uint8_t> bytes((b.size() + 7) / 8, 0);
        for (std::size_t i = 0; i < b.size(); ++i) bytes[i / 8] |= static_cast<uint8_t>(b[i] << (i % 8));
        std::string h = hex_bytes(bytes.data(), bytes.size());
        return h.substr(h.size() - (b.size() + 3) / 4);  // the digits of NMax bits
    };
    for (std::size_t i = 0; i < steps.size(); ++i) {
        const std::vector<golden::RobotState>& rs = steps[i].robots;
        const std::vector<bool> reached = golden::check_targets(rs, q);
        const std::vector<golden::UpdateUnitIn> um_in = golden::prediction_inputs(rs, reached, q);
        std::vector<golden::UpdateUnitOut> predicted(rs.size());
        for (std::size_t k = 0; k < rs.size(); ++k) {
            rec.robot = k;
            rec.update_units(&um_in[k], &predicted[k], 1);
        }
        std::vector<golden::RobotCommand> cmds;
        for (std::size_t k = 0; k < rs.size(); ++k) {
            rec.robot = k;
            cmds.push_back(golden::robot_controller(k, rs, predicted, reached, q, rec));
        }
        if (system::pack_commands(cmds) != system::pack_commands(steps[i].result.commands))
            throw UsageError("--steps: step " + std::to_string(i) + ": the controllers one by one differ from the golden step");
        std::vector<bool> r(o.robots, false), ovf(o.robots, false);
        std::vector<uint8_t> pred(o.robots * 8, 0);
        for (std::size_t k = 0; k < rs.size(); ++k) {
            r[k] = reached[k];
            ovf[k] = predicted[k].overflow;
            const axis::Bytes b = axis::pack(predicted[k]);  // x y vx vy (8 bytes), then the flag
            std::copy(b.begin(), b.begin() + 8, pred.begin() + static_cast<long>(k * 8));
        }
        cv.reached.push_back(bits_hex(r));
        cv.pred_overflow.push_back(bits_hex(ovf));
        cv.predicted.push_back(hex_bytes(pred.data(), pred.size()));
    }
    return cv;
}

std::string chan_file(unsigned robot, const char* ch, const char* dir) {
    return "vectors/scheduler/r" + std::to_string(robot) + "_" + ch + "_" + dir + ".hex";
}

// The unit a testbench plays on one channel: checks every request beat
// against the next expected one and answers it after a seeded random delay,
// in request order.
std::string responder(const std::string& module, const std::string& block) {
    std::ostringstream v;
    v << "// " << module << ": plays one unit on one controller channel. Each accepted request beat\n"
      << "// is checked against the next line of ReqFile (TDATA bit for bit, TUSER = Robot, TLAST = 1)\n"
      << "// and answered with the same line of RespFile 1..MaxDelay cycles later (seeded), in\n"
      << "// request order; TREADY is low one cycle in eight (seeded). Both files hold Count beats\n"
      << "// and one pad line.\n"
      << "module " << module << " #(\n"
      << "  parameter integer ReqW = 8,\n  parameter integer RespW = 8,\n"
      << "  parameter integer Count = 0,     // request beats over the whole run\n"
      << "  parameter integer Robot = 0,     // the controller's Index: request TUSER\n"
      << "  parameter integer Seed = 1,\n  parameter integer MaxDelay = 8,\n"
      << "  parameter ReqFile = \"req.hex\",\n  parameter RespFile = \"resp.hex\",\n  parameter Name = \"um\"\n"
      << ") (\n"
      << "  input  wire             aclk,\n  input  wire             aresetn,\n"
      << "  input  wire [31:0]      step,  // the step under way, for the messages\n"
      << "  input  wire             req_tvalid,\n  output reg              req_tready,\n"
      << "  input  wire [ReqW-1:0]  req_tdata,\n  input  wire [15:0]      req_tuser,\n  input  wire             req_tlast,\n"
      << "  output reg              resp_tvalid,\n  input  wire             resp_tready,\n"
      << "  output reg  [RespW-1:0] resp_tdata,\n  output wire [15:0]      resp_tuser,\n  output wire             resp_tlast,\n"
      << "  output reg  [15:0]      errors,\n  output wire             done  // every expected request came and was answered\n"
      << ");\n"
      << "  reg [ReqW-1:0] req_mem [0:Count];\n  reg [RespW-1:0] resp_mem [0:Count];\n"
      << "  integer due [0:255];  // a ring of the requests in flight: when each may be answered\n"
      << "  integer idx [0:255];\n  integer head, tail, nreq, cyc;\n  reg taken;\n  reg [31:0] r;\n"
      << "  assign resp_tuser = Robot;\n  assign resp_tlast = 1'b1;\n"
      << "  assign done = nreq == Count && head == tail;\n"
      << "  function [31:0] xorshift;\n    input [31:0] x;\n    reg [31:0] y;\n    begin\n"
      << "      y = x ^ (x << 13);\n      y = y ^ (y >> 17);\n      xorshift = y ^ (y << 5);\n    end\n  endfunction\n"
      << "  initial begin\n    $readmemh(ReqFile, req_mem);\n    $readmemh(RespFile, resp_mem);\n"
      << "    head = 0; tail = 0; nreq = 0; cyc = 0; taken = 1'b0; errors = 16'd0;\n"
      << "    r = 32'h3c6ef372 ^ Seed; req_tready = 1'b0; resp_tvalid = 1'b0; resp_tdata = 0;\n  end\n"
      << "  always @(posedge aclk) begin\n    cyc = cyc + 1;\n    if (aresetn) begin\n"
      << "      if (resp_tvalid && resp_tready) taken = 1'b1;\n"
      << "      if (req_tvalid && req_tready) begin\n"
      << "        if (nreq >= Count) begin\n          errors = errors + 1;\n"
      << "          if (errors <= 4) $display(\"MISMATCH " << block
      << " step %0d: robot %0d %0s request %0d: more than the %0d expected\", step, Robot, Name, nreq, Count);\n"
      << "        end else if (req_tdata !== req_mem[nreq] || req_tuser !== Robot || req_tlast !== 1'b1) begin\n"
      << "          errors = errors + 1;\n"
      << "          if (errors <= 4) $display(\"MISMATCH " << block
      << " step %0d: robot %0d %0s request %0d: TDATA %h TUSER %0d TLAST %b, expected %h %0d 1\", step, Robot, Name, nreq, req_tdata, req_tuser, req_tlast, req_mem[nreq], Robot);\n"
      << "        end\n"
      << "        due[tail % 256] = cyc + 1 + (r[15:8] % MaxDelay);\n        idx[tail % 256] = nreq;\n"
      << "        tail = tail + 1;\n        nreq = nreq + 1;\n      end\n    end\n  end\n"
      << "  always @(negedge aclk) begin\n"
      << "    if (!aresetn) begin\n      req_tready = 1'b0;\n      resp_tvalid = 1'b0;\n    end else begin\n"
      << "      if (taken) begin\n        resp_tvalid = 1'b0;\n        head = head + 1;\n        taken = 1'b0;\n      end\n"
      << "      r = xorshift(r);\n      req_tready = r[2:0] != 3'd0;\n"
      << "      if (!resp_tvalid && head != tail && cyc >= due[head % 256]) begin\n"
      << "        resp_tvalid = 1'b1;\n        resp_tdata = resp_mem[idx[head % 256]];\n      end\n"
      << "    end\n  end\nendmodule\n\n";
    return v.str();
}

std::string xorshift_and_modes() {
    return "  function [31:0] xorshift;\n    input [31:0] x;\n    reg [31:0] y;\n    begin\n"
           "      y = x ^ (x << 13);\n      y = y ^ (y >> 17);\n      xorshift = y ^ (y << 5);\n    end\n  endfunction\n"
           "  // Modes by step index mod 4: none; gaps 1/4, ready 5/8; no gaps, ready 1/4; gaps 3/4, ready 1/2.\n"
           "  function present;\n    input [31:0] r;\n    input integer s;\n    begin\n"
           "      case (s % 4)\n        0: present = 1'b1;\n        1: present = r[1:0] != 2'd0;\n"
           "        2: present = 1'b1;\n        default: present = r[1:0] == 2'd0;\n      endcase\n    end\n  endfunction\n"
           "  function ready;\n    input [31:0] r;\n    input integer s;\n    begin\n"
           "      case (s % 4)\n        0: ready = 1'b1;\n        1: ready = r[2:0] < 3'd5;\n"
           "        2: ready = r[1:0] == 2'd0;\n        default: ready = r[0];\n      endcase\n    end\n  endfunction\n\n";
}

// One responder instance: robot j's channel c, its slice of the flattened
// buses (scheduler) or the whole channel (controller, flat = false).
std::string responder_instance(const std::string& module, unsigned j, std::size_t c, const ControllerVectors& cv,
                               bool flat, const std::string& indent) {
    const UnitChannel& ch = kChannels[c];
    const unsigned qw = req_bits(ch.unit), sw = resp_bits(ch.unit);
    const std::string n = ch.name;
    auto sl = [&](const std::string& sig, unsigned w) {
        return flat ? sig + "[" + std::to_string(j * w) + " +: " + std::to_string(w) + "]" : sig;
    };
    auto bit = [&](const std::string& sig) { return flat ? sig + "[" + std::to_string(j) + "]" : sig; };
    std::ostringstream v;
    v << indent << module << " #(.ReqW(" << qw << "), .RespW(" << sw << "), .Count("
      << cv.logs[j][c].req.size() << "), .Robot(" << j << "), .Seed(Seed + " << j * kNChannels + c
      << "), .MaxDelay(MaxDelay),\n"
      << indent << "  .ReqFile(\"" << chan_file(j, ch.name, "req") << "\"), .RespFile(\"" << chan_file(j, ch.name, "resp")
      << "\"), .Name(\"" << n << "\")) u_" << n << j << " (\n"
      << indent << "  .aclk(aclk), .aresetn(aresetn), .step(cur),\n"
      << indent << "  .req_tvalid(" << bit(n + "_qv") << "), .req_tready(" << bit(n + "_qr") << "), .req_tdata("
      << sl(n + "_qd", qw) << "), .req_tuser(" << sl(n + "_qu", 16) << "), .req_tlast(" << bit(n + "_ql") << "),\n"
      << indent << "  .resp_tvalid(" << bit(n + "_sv") << "), .resp_tready(" << bit(n + "_sr") << "), .resp_tdata("
      << sl(n + "_sd", sw) << "), .resp_tuser(" << sl(n + "_su", 16) << "), .resp_tlast(" << bit(n + "_sl") << "),\n"
      << indent << "  .errors(errs[" << (flat ? j * kNChannels + c : c) * 16 << " +: 16]), .done(dones["
      << (flat ? j * kNChannels + c : c) << "]));\n";
    return v.str();
}

// The channel wires and the DUT's port connections (scheduler: NMax wide).
std::string channel_wires(bool flat) {
    std::ostringstream v;
    for (const UnitChannel& ch : kChannels) {
        const std::string n = ch.name;
        const std::string k = flat ? "NMax" : "1";
        const unsigned qw = req_bits(ch.unit), sw = resp_bits(ch.unit);
        v << "  wire [" << k << "-1:0] " << n << "_qv, " << n << "_qr, " << n << "_ql, " << n << "_sv, " << n << "_sr, "
          << n << "_sl;\n"
          << "  wire [" << k << "*" << qw << "-1:0] " << n << "_qd;\n  wire [" << k << "*" << sw << "-1:0] " << n << "_sd;\n"
          << "  wire [" << k << "*16-1:0] " << n << "_qu, " << n << "_su;\n";
    }
    return v.str();
}
std::string channel_ports() {
    std::ostringstream v;
    for (const UnitChannel& ch : kChannels) {
        const std::string n = ch.name;
        v << ",\n    .m_axis_" << n << "_tvalid(" << n << "_qv), .m_axis_" << n << "_tready(" << n << "_qr), .m_axis_" << n
          << "_tdata(" << n << "_qd), .m_axis_" << n << "_tuser(" << n << "_qu), .m_axis_" << n << "_tlast(" << n << "_ql),\n"
          << "    .s_axis_" << n << "_tvalid(" << n << "_sv), .s_axis_" << n << "_tready(" << n << "_sr), .s_axis_" << n
          << "_tdata(" << n << "_sd), .s_axis_" << n << "_tuser(" << n << "_su), .s_axis_" << n << "_tlast(" << n << "_sl)";
    }
    return v.str();
}

std::vector<std::pair<std::string, long>> only(const std::vector<std::pair<std::string, long>>& all,
                                               const std::vector<Param>& rtl) {
    std::vector<std::pair<std::string, long>> out;
    for (const Param& p : rtl)
        for (const auto& kv : all)
            if (kv.first == p.name) out.push_back(kv);
    return out;
}

std::string header(const std::string& block, const std::string& what) {
    return "// tb_" + block + ": self-checking testbench of " + what +
           ". Generated by `mrca spec`;\n// do not edit (regenerate the package). Plain Verilog-2005: Icarus Verilog\n"
           "// (iverilog -g2005) and Verilator (--binary --timing) run it as it is.\n";
}

std::string scheduler_tb(const std::vector<std::pair<std::string, long>>& params, std::size_t steps,
                         const ControllerVectors& cv, unsigned nmax, uint64_t max_cycles) {
    std::ostringstream v;
    v << header("scheduler", "the scheduler with its NMax robot controllers (rtl/scheduler.v)")
      << "//\n"
      << "// The testbench plays the units: one responder per robot and channel checks every request\n"
      << "// beat against the golden model's request sequence of that robot and channel\n"
      << "// (vectors/scheduler/r<j>_<channel>_req.hex, concatenated over the steps) and answers with\n"
      << "// the golden response after a seeded random delay; request TREADY and the commands TREADY\n"
      << "// are back-pressured, the steps offered with gaps. Every commands beat is checked (TDATA\n"
      << "// bit for bit, TUSER, TLAST, stable while stalled), one step at a time, and at the end that\n"
      << "// every expected request came. The step latency depends on the units' delays here: the\n"
      << "// accelerator's testbench checks it. Ends with \"PASS scheduler n/n\" or MISMATCH lines\n"
      << "// (step index first) and \"FAIL scheduler ...\".\n"
      << "`timescale 1ns/1ps\n`default_nettype none\n\n"
      << responder("tb_scheduler_unit", "scheduler") << "module tb_scheduler;\n\n";
    for (const auto& [k, val] : params) v << "  parameter integer " << k << " = " << val << ";\n";
    v << "  parameter integer Seed = 1;      // gaps, back-pressure, unit delays\n"
      << "  parameter integer MaxDelay = 8;  // a unit answers 1..MaxDelay cycles after the request\n"
      << "  localparam integer NSteps = " << steps << ";\n"
      << "  localparam integer SW = NMax * 144;\n  localparam integer CW = NMax * 80;\n"
      << "  localparam integer NResp = NMax * 5;\n  localparam integer MaxShow = 10;\n"
      << "  localparam integer Timeout = " << 16 * max_cycles + 4000 << ";  // cycles with no step or commands moving\n\n"
      << "  reg aclk = 1'b0;\n  reg aresetn = 1'b0;\n  always #5 aclk = ~aclk;\n\n"
      << "  reg [SW-1:0] step_d [0:NSteps-1];\n  reg [15:0] step_u [0:NSteps-1];\n"
      << "  reg [CW-1:0] cmd_d [0:NSteps-1];\n  reg [15:0] cmd_u [0:NSteps-1];\n"
      << "  reg sv;  wire sr;  reg [SW-1:0] sd;  reg [15:0] su;\n"
      << "  wire cv; reg cr;  wire [CW-1:0] cd;  wire [15:0] cu;  wire cl;\n"
      << "  wire [NResp*16-1:0] errs;\n  wire [NResp-1:0] dones;\n  reg [31:0] cur;  // the step under way\n\n"
      << channel_wires(true) << "\n  scheduler #(\n";
    for (std::size_t i = 0; i < params.size(); ++i)
        v << "    ." << params[i].first << "(" << params[i].first << ")" << (i + 1 < params.size() ? "," : "") << "\n";
    v << "  ) dut (\n    .aclk(aclk), .aresetn(aresetn),\n"
      << "    .s_axis_step_tvalid(sv), .s_axis_step_tready(sr), .s_axis_step_tdata(sd),\n"
      << "    .s_axis_step_tuser(su), .s_axis_step_tlast(1'b1),\n"
      << "    .m_axis_commands_tvalid(cv), .m_axis_commands_tready(cr), .m_axis_commands_tdata(cd),\n"
      << "    .m_axis_commands_tuser(cu), .m_axis_commands_tlast(cl)" << channel_ports() << "\n  );\n\n"
      << "  // The units: robot j's five channels.\n";
    for (unsigned j = 0; j < nmax; ++j)
        for (std::size_t c = 0; c < kNChannels; ++c) v << responder_instance("tb_scheduler_unit", j, c, cv, true, "  ");
    v << "\n" << xorshift_and_modes()
      << "  integer cyc, nacc, nout, nerr, uerr, idle, drain, next, k;\n"
      << "  reg taken, stall;\n  reg [CW-1:0] pd;\n  reg [15:0] pu;\n  reg pl;\n  reg [31:0] rs, rc;\n\n"
      << "  initial begin\n"
      << "    $readmemh(\"vectors/accelerator/s_axis_step.hex\", step_d);\n"
      << "    $readmemh(\"vectors/accelerator/s_axis_step_tuser.hex\", step_u);\n"
      << "    $readmemh(\"vectors/accelerator/m_axis_commands.hex\", cmd_d);\n"
      << "    $readmemh(\"vectors/accelerator/m_axis_commands_tuser.hex\", cmd_u);\n"
      << "    cyc = 0; nacc = 0; nout = 0; nerr = 0; uerr = 0; idle = 0; drain = 0; next = 0; cur = 0;\n"
      << "    taken = 1'b0; stall = 1'b0; pd = 0; pu = 0; pl = 1'b0;\n"
      << "    sv = 1'b0; sd = 0; su = 16'd0; cr = 1'b0;\n"
      << "    rs = 32'h6a09e667 ^ Seed; rc = 32'h9e3779b9 ^ Seed;\n"
      << "    repeat (4) @(negedge aclk);\n    aresetn = 1'b1;\n  end\n\n"
      << "  always @(negedge aclk) begin\n    if (aresetn) begin\n"
      << "      if (taken) begin\n        sv = 1'b0;\n        next = next + 1;\n        taken = 1'b0;\n      end\n"
      << "      rs = xorshift(rs);\n"
      << "      if (!sv && next < NSteps && present(rs, next)) begin\n"
      << "        sv = 1'b1;\n        sd = step_d[next];\n        su = step_u[next];\n      end\n"
      << "      rc = xorshift(rc);\n      cr = ready(rc, nout);\n    end\n  end\n\n";
    auto fail = [&](const std::string& ind, const std::string& fmt, const std::string& args) {
        v << ind << "nerr = nerr + 1;\n" << ind << "if (nerr <= MaxShow) $display(\"MISMATCH scheduler step " << fmt
          << "\", " << args << ");\n";
    };
    v << "  always @(posedge aclk) begin\n    if (aresetn) begin\n      cyc = cyc + 1;\n      idle = idle + 1;\n"
      << "      if (cv) begin\n        if (nout >= nacc) begin\n";
    fail("          ", "%0d: commands TVALID without an accepted step", "nout");
    v << "        end\n        if (stall && (cd !== pd || cu !== pu || cl !== pl)) begin\n";
    fail("          ", "%0d: commands TDATA/TUSER/TLAST changed while stalled", "nout");
    v << "        end\n        if (cr && nout < nacc) begin\n          if (cd !== cmd_d[nout]) begin\n";
    fail("            ", "%0d: commands TDATA %h, expected %h", "nout, cd, cmd_d[nout]");
    v << "          end\n          if (cu !== cmd_u[nout] || cl !== 1'b1) begin\n";
    fail("            ", "%0d: commands TUSER %h TLAST %b, expected %h 1", "nout, cu, cl, cmd_u[nout]");
    v << "          end\n          nout = nout + 1;\n          idle = 0;\n        end\n"
      << "      end else if (stall) begin\n";
    fail("        ", "%0d: commands TVALID dropped before TREADY", "nout");
    v << "      end\n      stall = cv && !cr;\n      pd = cd;\n      pu = cu;\n      pl = cl;\n"
      << "      if (sv && sr) begin\n        if (nacc != nout) begin\n";
    fail("          ", "%0d: accepted before the previous step's commands were taken", "nacc");
    v << "        end\n        cur = nacc;\n        nacc = nacc + 1;\n        taken = 1'b1;\n        idle = 0;\n      end\n"
      << "      uerr = 0;\n      for (k = 0; k < NResp; k = k + 1) uerr = uerr + errs[k*16 +: 16];\n"
      << "      if (nerr + uerr >= MaxShow) begin\n"
      << "        $display(\"FAIL scheduler %0d/%0d: stopped after %0d failed checks\", nout, NSteps, nerr + uerr);\n"
      << "        $finish;\n      end\n"
      << "      if (idle > Timeout) begin\n"
      << "        $display(\"MISMATCH scheduler step %0d: nothing moved for %0d cycles (%0d accepted, %0d out)\", nout, Timeout, nacc, nout);\n"
      << "        $display(\"FAIL scheduler %0d/%0d: timeout\", nout, NSteps);\n        $finish;\n      end\n"
      << "      if (nout == NSteps) begin\n        drain = drain + 1;\n        if (drain > 64) begin\n"
      << "          for (k = 0; k < NResp; k = k + 1)\n"
      << "            if (!dones[k]) begin\n";
    fail("              ", "%0d: robot %0d channel %0d: fewer requests than expected", "nout, k / 5, k % 5");
    v << "            end\n"
      << "          if (nerr + uerr == 0) $display(\"PASS scheduler %0d/%0d\", nout, NSteps);\n"
      << "          else $display(\"FAIL scheduler %0d/%0d: %0d failed checks\", nout, NSteps, nerr + uerr);\n"
      << "          $finish;\n        end\n      end\n"
      << "    end\n  end\n\nendmodule\n\n`default_nettype wire\n";
    return v.str();
}

std::string controller_tb(const std::vector<std::pair<std::string, long>>& params, std::size_t steps,
                          const ControllerVectors& cv, unsigned nmax, uint64_t max_cycles) {
    std::ostringstream v;
    v << header("robot_controller", "one robot controller (rtl/robot_controller.v)") << "//\n"
      << "// The testbench plays the scheduler and the units. Per step (the accelerator's step\n"
      << "// vectors): n_robots, states and the target checker's reached flags from the step, a\n"
      << "// one-cycle start, every robot's golden prediction on `predicted`, and all_predicted\n"
      << "// raised a seeded 0..7 cycles after this controller's pred_done (the other robots finish\n"
      << "// later), held until the next start. One responder per channel checks every request\n"
      << "// beat against robot Index's golden request sequence (vectors/scheduler/r<Index>_*.hex)\n"
      << "// and answers after a seeded random delay. When cmd_valid rises, cmd, pred and\n"
      << "// pred_overflow are checked against the golden model. A robot Index >= n_robots must\n"
      << "// stay idle. Ends with \"PASS robot_controller n/n\" or MISMATCH lines (step index first).\n"
      << "`timescale 1ns/1ps\n`default_nettype none\n\n"
      << responder("tb_robot_controller_unit", "robot_controller") << "module tb_robot_controller;\n\n";
    for (const auto& [k, val] : params) v << "  parameter integer " << k << " = " << val << ";\n";
    v << "  parameter integer Seed = 1;\n  parameter integer MaxDelay = 8;\n"
      << "  localparam integer NSteps = " << steps << ";\n"
      << "  localparam integer SW = NMax * 144;\n  localparam integer CW = NMax * 80;\n  localparam integer MaxShow = 10;\n"
      << "  localparam integer Timeout = " << 16 * max_cycles + 4000 << ";  // cycles per step at most\n\n"
      << "  reg aclk = 1'b0;\n  reg aresetn = 1'b0;\n  always #5 aclk = ~aclk;\n\n"
      << "  reg [SW-1:0] step_d [0:NSteps-1];\n  reg [15:0] step_u [0:NSteps-1];\n  reg [CW-1:0] cmd_d [0:NSteps-1];\n"
      << "  reg [NMax-1:0] reached_m [0:NSteps-1];\n  reg [NMax*64-1:0] pred_m [0:NSteps-1];\n"
      << "  reg [NMax-1:0] povf_m [0:NSteps-1];\n\n"
      << "  reg [7:0] n_robots;\n  reg start;\n  reg [SW-1:0] states;\n  reg [NMax-1:0] reached;\n"
      << "  reg [NMax*64-1:0] predicted;\n  reg all_predicted;\n"
      << "  wire pred_done, pred_overflow, cmd_valid;\n  wire [63:0] pred;\n  wire [79:0] cmd;\n"
      << "  wire [5*16-1:0] errs;\n  wire [4:0] dones;\n  reg [31:0] cur;\n\n"
      << channel_wires(false) << "\n  robot_controller #(\n";
    for (std::size_t i = 0; i < params.size(); ++i)
        v << "    ." << params[i].first << "(" << params[i].first << ")" << (i + 1 < params.size() ? "," : "") << "\n";
    v << "  ) dut (\n    .aclk(aclk), .aresetn(aresetn), .n_robots(n_robots), .start(start), .states(states),\n"
      << "    .reached(reached), .predicted(predicted), .all_predicted(all_predicted), .pred_done(pred_done),\n"
      << "    .pred(pred), .pred_overflow(pred_overflow), .cmd_valid(cmd_valid), .cmd(cmd)" << channel_ports()
      << "\n  );\n\n"
      << "  // The units, on robot Index's request sequences.\n  generate\n";
    for (unsigned j = 0; j < nmax; ++j) {
        v << "    " << (j ? "else if" : "if") << " (Index == " << j << ") begin : g_robot" << j << "\n";
        for (std::size_t c = 0; c < kNChannels; ++c)
            v << responder_instance("tb_robot_controller_unit", j, c, cv, false, "      ");
        v << "    end\n";
    }
    v << "  endgenerate\n\n" << xorshift_and_modes()
      << "  integer cyc, nerr, uerr, wait_c, dly, next, phase, k;\n  reg [31:0] rs;\n  reg [CW-1:0] cw;\n"
      << "  reg [NMax*64-1:0] pw;\n  reg [NMax-1:0] ow;\n  reg got;\n\n"
      << "  initial begin\n"
      << "    $readmemh(\"vectors/accelerator/s_axis_step.hex\", step_d);\n"
      << "    $readmemh(\"vectors/accelerator/s_axis_step_tuser.hex\", step_u);\n"
      << "    $readmemh(\"vectors/accelerator/m_axis_commands.hex\", cmd_d);\n"
      << "    $readmemh(\"vectors/scheduler/reached.hex\", reached_m);\n"
      << "    $readmemh(\"vectors/scheduler/predicted.hex\", pred_m);\n"
      << "    $readmemh(\"vectors/scheduler/pred_overflow.hex\", povf_m);\n"
      << "    cyc = 0; nerr = 0; uerr = 0; wait_c = 0; dly = 0; next = 0; phase = 0; cur = 0; got = 1'b0;\n"
      << "    n_robots = 8'd0; start = 1'b0; states = 0; reached = 0; predicted = 0; all_predicted = 1'b0;\n"
      << "    rs = 32'h6a09e667 ^ Seed;\n"
      << "    repeat (4) @(negedge aclk);\n    aresetn = 1'b1;\n  end\n\n"
      << "  // The scheduler's part: phase 0 idle (gaps), 1 start given, 2 waiting for pred_done,\n"
      << "  // 3 waiting for cmd_valid, 4 an absent robot: a few idle cycles.\n"
      << "  always @(negedge aclk) begin\n    if (aresetn) begin\n      rs = xorshift(rs);\n      wait_c = wait_c + 1;\n"
      << "      case (phase)\n"
      << "        0: if (next < NSteps && present(rs, next)) begin\n"
      << "             n_robots = step_u[next][7:0];\n             states = step_d[next];\n"
      << "             reached = reached_m[next];\n             predicted = pred_m[next];\n"
      << "             start = 1'b1;\n             all_predicted = 1'b0;\n             cur = next;\n             got = 1'b0;\n"
      << "             wait_c = 0;\n             phase = 1;\n           end\n"
      << "        1: begin\n             start = 1'b0;\n             dly = rs[10:8];\n"
      << "             phase = (Index < n_robots) ? 2 : 4;\n           end\n"
      << "        2: if (pred_done) begin\n             if (dly == 0) begin\n               all_predicted = 1'b1;\n"
      << "               phase = 3;\n             end else dly = dly - 1;\n           end\n"
      << "        3: if (got) begin\n             next = next + 1;\n             phase = 0;\n           end\n"
      << "        default: if (wait_c > 24) begin\n             next = next + 1;\n             phase = 0;\n           end\n"
      << "      endcase\n    end\n  end\n\n";
    auto fail = [&](const std::string& ind, const std::string& fmt, const std::string& args) {
        v << ind << "nerr = nerr + 1;\n" << ind << "if (nerr <= MaxShow) $display(\"MISMATCH robot_controller step " << fmt
          << "\", " << args << ");\n";
    };
    v << "  always @(posedge aclk) begin\n    if (aresetn) begin\n      cyc = cyc + 1;\n"
      << "      if (phase == 3 && cmd_valid && !got) begin\n"
      << "        got = 1'b1;\n        cw = cmd_d[cur];\n        pw = pred_m[cur];\n        ow = povf_m[cur];\n"
      << "        if (cmd !== cw[Index*80 +: 80]) begin\n";
    fail("          ", "%0d: cmd %h, expected %h", "cur, cmd, cw[Index*80 +: 80]");
    v << "        end\n        if (pred !== pw[Index*64 +: 64] || pred_overflow !== ow[Index]) begin\n";
    fail("          ", "%0d: pred %h overflow %b, expected %h %b", "cur, pred, pred_overflow, pw[Index*64 +: 64], ow[Index]");
    v << "        end\n      end\n"
      << "      if ((phase == 2 || phase == 4) && cmd_valid) begin\n";
    fail("        ", "%0d: cmd_valid %0s", "cur, phase == 4 ? \"from an absent robot\" : \"before all_predicted\"");
    v << "      end\n"
      << "      uerr = 0;\n      for (k = 0; k < 5; k = k + 1) uerr = uerr + errs[k*16 +: 16];\n"
      << "      if (nerr + uerr >= MaxShow) begin\n"
      << "        $display(\"FAIL robot_controller %0d/%0d: stopped after %0d failed checks\", next, NSteps, nerr + uerr);\n"
      << "        $finish;\n      end\n"
      << "      if (phase != 0 && wait_c > Timeout) begin\n"
      << "        $display(\"MISMATCH robot_controller step %0d: no command after %0d cycles (phase %0d)\", cur, Timeout, phase);\n"
      << "        $display(\"FAIL robot_controller %0d/%0d: timeout\", next, NSteps);\n        $finish;\n      end\n"
      << "      if (next == NSteps && phase == 0) begin\n"
      << "        for (k = 0; k < 5; k = k + 1)\n          if (!dones[k]) begin\n";
    fail("            ", "%0d: channel %0d: fewer requests than expected", "next, k");
    v << "          end\n"
      << "        if (nerr + uerr == 0) $display(\"PASS robot_controller %0d/%0d\", next, NSteps);\n"
      << "        else $display(\"FAIL robot_controller %0d/%0d: %0d failed checks\", next, NSteps, nerr + uerr);\n"
      << "        $finish;\n      end\n"
      << "    end\n  end\n\nendmodule\n\n`default_nettype wire\n";
    return v.str();
}

// The step latency table over the package's steps (the timed model's cycles).
std::string latency_table(const std::vector<Step>& steps) {
    std::map<std::size_t, std::vector<long>> by_n;
    std::vector<long> all;
    for (const Step& s : steps) {
        by_n[s.robots.size()].push_back(static_cast<long>(s.cycles));
        all.push_back(static_cast<long>(s.cycles));
    }
    std::ostringstream d;
    d << "| robots | steps | min | median | max |\n|---|---|---|---|---|\n";
    for (const auto& [n, v] : by_n)
        d << "| " << n << " | " << v.size() << " | " << *std::min_element(v.begin(), v.end()) << " | " << median(v)
          << " | " << *std::max_element(v.begin(), v.end()) << " |\n";
    d << "| all | " << all.size() << " | " << *std::min_element(all.begin(), all.end()) << " | " << median(all) << " | "
      << *std::max_element(all.begin(), all.end()) << " |\n";
    return d.str();
}

std::string unit_channels_table(const ControllerVectors& cv, bool flat) {
    std::ostringstream d;
    d << "| channel | request TDATA | response TDATA | bit maps | requests over the vectors (all robots) |\n"
         "|---|---|---|---|---|\n";
    const char* sheet[] = {"update_unit", "collision_unit", "velocity_selector", "cordic", "cordic"};
    for (std::size_t c = 0; c < kNChannels; ++c) {
        std::size_t n = 0;
        for (const auto& r : cv.logs) n += r[c].req.size();
        const UnitChannel& ch = kChannels[c];
        d << "| `m_axis_" << ch.name << "_*` / `s_axis_" << ch.name << "_*` | " << (flat ? "NMax*" : "")
          << req_bits(ch.unit) << " | " << (flat ? "NMax*" : "") << resp_bits(ch.unit) << " | [" << sheet[c] << ".md]("
          << sheet[c] << ".md)" << (c == 4 ? " (one beat: cartesian x, y, then phase)" : "") << " | " << n << " |\n";
    }
    return d.str();
}

std::string control_datasheet(const std::string& block, const ControlOptions& o, const std::vector<RtlPort>& ports,
                              const std::vector<Param>& rparams, const std::vector<std::pair<std::string, long>>& params,
                              const std::vector<Step>& steps, const ControllerVectors& cv) {
    const bool sched = block == "scheduler";
    const golden::ControllerParams& p = o.params;
    std::ostringstream d;
    d << "# " << block << " datasheet\n\n"
      << "<!-- Generated by mrca spec from the RTL (ports read by Yosys, parameter list), the field tables, "
         "system::pack_states / pack_commands, the golden model and the timed model; do not edit. -->\n\n"
      << "Verilog module `" << block << "` (`../rtl/" << block << ".v`), policy `" << golden::to_string(p.policy)
      << "`, NMax " << o.robots << ". The units are outside: every unit channel is a port, so the same "
      << block << " works with private units, shared pools or a transactor; [accelerator.md](accelerator.md) is the "
         "whole top.\n\n"
      << "## Function\n\n";
    if (sched)
        d << "The accelerator's top FSM: it takes one control step, runs the target checker, holds the robots' "
             "states and predictions, and contains NMax `robot_controller` instances (robot j is controller j). "
             "Bit-exact with `golden::accelerator_step`.\n\n";
    else
        d << "One robot's controller (the thesis' integrator): the prediction, then the candidate loop "
             "(update unit, collision unit against every other robot, velocity selector) until a candidate is free "
             "or the bound is reached. The scheduler holds NMax of them. The operation sequence (unit, order, "
             "TDATA) is exactly `golden::robot_controller`'s calls on its Datapath.\n\n";
    d << "## Control-step protocol\n\n";
    if (sched)
        d << "1. The step beat (TUSER = n_robots, 1..NMax) is accepted at edge A; TREADY is high while idle.\n"
          << "2. Target checker: the states are registered at A; A -> A+1 computes dx, dy and their squares, A+1 -> "
             "A+2 sums and compares with Tolerance^2 (`reached`); `start` is registered at A+1 for the existing "
             "robots, so the controllers see it at A + " << o.arch.scheduler_cycles << ".\n"
          << "3. Barrier: `all_predicted` = AND of the existing controllers' `pred_done`.\n"
          << "4. Commands: valid from just after the edge of the last existing controller's `cmd_valid`; TDATA "
             "robot j's command at `j*80`, robots >= n zero; TUSER the overflowed predictions. After the "
             "commands handshake at C the next step can be taken at C+1.\n"
          << "5. A step with TUSER 0 or above NMax starts no controller: commands valid just after A, all zero, "
             "TUSER 0xFFFF.\n\n";
    else
        d << "- **T1** Idle after reset and between steps, every request TVALID low.\n"
          << "- **T2** `start` sampled high at edge S (ignored while busy): the prediction request (zero velocity "
             "and acceleration if `reached[Index]`) is valid from just after S. `n_robots`, `states`, `reached` "
             "stay stable until this step's `cmd_valid`.\n"
          << "- **T3** Within a batch (the n-1 collision-unit beats of a candidate) beats go back to back.\n"
          << "- **T4** Result TREADY is always high; results of one channel must come in request order. When a "
             "batch's last result is taken at edge h, the next request is valid from just after h.\n"
          << "- **T5** Barrier: `pred_done` rises just after the edge that took the prediction result; the "
             "controller then samples `all_predicted` (the scheduler's AND) and moves on at the first edge it is "
             "high; `predicted` must hold every robot's prediction by then.\n"
          << "- **T6** `cmd_valid` (with `cmd`) rises just after the edge that took the step's last result, held "
             "until the next `start`.\n"
          << "- A controller with Index >= n_robots takes `start` but issues nothing and never raises "
             "`pred_done` or `cmd_valid`.\n\n";
    d << "## Ports\n\nRead from the RTL (Yosys `write_json`, at the RTL's defaults: NMax = 8"
      << (sched ? "" : ", Index = 0") << "):\n\n| port | direction | width |\n|---|---|---|\n";
    for (const RtlPort& pt : ports) d << "| `" << pt.name << "` | " << pt.direction << " | " << pt.width << " |\n";
    d << "\n## Channels\n\n";
    if (sched)
        d << "**s_axis_step** (in), TDATA NMax*144 bits, TUSER[15:0] = n_robots\n\n" << map_table(state_map(), 144)
          << "\n**m_axis_commands** (out), TDATA NMax*80 bits, TUSER[15:0] = overflowed predictions\n\n"
          << map_table(command_map(), 80) << "\n"
          << "The unit channels, flattened per robot (robot j's TDATA at `[j*W +: W]`, TVALID etc. at bit j); "
             "request TUSER = j, TLAST = 1; a result's TUSER and TLAST are ignored:\n\n";
    else
        d << "`states` is the step TDATA (robot j at `j*144`):\n\n" << map_table(state_map(), 144)
          << "\n`cmd` is one robot's command in the commands layout:\n\n" << map_table(command_map(), 80)
          << "\n`predicted` holds robot j's prediction (x y vx vy, Q5.11, the update unit's result without its "
             "flag) at `[j*64 +: 64]`; `pred` is this robot's. Unit channels: request TUSER = Index, TLAST = 1; "
             "a result's TUSER and TLAST are ignored:\n\n";
    d << unit_channels_table(cv, sched) << "\n";
    d << "## Timing\n\nNo fixed latency: every decision is registered (one cycle), the rest is the units' "
         "latencies and the data (candidates per robot, n-1 collision beats per candidate, the slowest robot). "
         "With this package's architecture (`" << o.arch.name << "`) the step latency (step accepted -> commands "
         "TVALID) over the package's steps is the timed model's (the accelerator's testbench checks it cycle for "
         "cycle):\n\n" << latency_table(steps)
      << "\nThe testbench's units answer after seeded random delays, so it checks the order and data of every "
         "request, not the cycles.\n\n"
      << "## Reset\n\n`aresetn` is synchronous and active low; it clears every valid, the FSMs and the held "
         "commands.\n\n"
      << "## Parameters\n\nRead from the RTL's parameter list; the package's value is what the testbench sets:\n\n"
      << "| parameter | RTL default | this package | RTL comment |\n|---|---|---|---|\n";
    for (const Param& rp : rparams) {
        std::string here = "-";
        for (const auto& [k, val] : params)
            if (k == rp.name) here = std::to_string(val);
        if (rp.name == "Index") here = "per variant";
        d << "| `" << rp.name << "` | " << md(rp.value) << " | " << here << " | " << md(rp.comment) << " |\n";
    }
    d << "\n## Vectors and testbench\n\n"
      << "- The accelerator's " << steps.size() << " steps (`../vectors/accelerator/`: step and commands beats) and "
         "`../vectors/scheduler/`: `r<j>_<channel>_req.hex` / `_resp.hex`, robot j's golden request and response "
         "beats on each channel, concatenated over the steps (one pad line at the end), `reached.hex`, "
         "`predicted.hex`, `pred_overflow.hex` (per step: the target checker's flags and every robot's "
         "prediction).\n"
      << "- Testbench `../tb/tb_" << block << ".v`: ";
    if (sched)
        d << "the steps with random gaps, the commands with back-pressure, one responder per robot and channel.";
    else
        d << "the scheduler's signals driven as the scheduler would, one responder per channel; `run_tests.sh` runs "
             "Index 0 and Index NMax-1 (absent in the smaller steps).";
    d << "\n\n## Known limitations\n\n"
      << "The testbench's units have random delays but keep each channel in request order (T4). "
         "`candidates_per_batch` is 1 and every other robot is a neighbour.\n";
    return d.str();
}

}  // namespace

void check_control(const ControlOptions& o) {
    const golden::ControllerParams& p = o.params;
    if (p.candidates_per_batch != 1)
        throw UsageError("--config: candidates_per_batch: the RTL controller checks one candidate per batch");
    if (!golden::selects_all(p.nbr))
        throw UsageError("--config: max_neighbours, neighbour_radius: the package's top is generated without "
                         "neighbour selection (the scheduler's NbrSelect; docs/rtl_scheduler.md)");
    if (o.arch.scheduler_cycles != 2 || o.arch.controller_cycles != 1)
        throw UsageError("--arch: scheduler_cycles: the RTL scheduler takes 2 and the controller 1 (the architecture "
                         "sets " + std::to_string(o.arch.scheduler_cycles) + " / " +
                         std::to_string(o.arch.controller_cycles) + ")");
    if (o.arch.controllers != 0)
        throw UsageError("--arch: controllers: the RTL top has one controller per robot (shared controllers and "
                         "their state memory are modelled in the TLM only)");
    if (o.robots > 255)
        throw UsageError("--robots: the RTL top holds at most 255 robots (NMax), and " + std::to_string(o.robots) +
                         " are asked for");
    if (o.arch.collision_unit.units(o.robots) > 255)
        throw UsageError("--arch: collision_unit.count: the RTL top has at most 255 collision units per robot or pool");
    if (o.arch.velocity_selector.mapping == system::Mapping::shared &&
        o.arch.velocity_selector.micro_architecture != "fsm")
        throw UsageError("--arch: velocity_selector.micro_architecture: the RTL selector is an FSM");
}

std::vector<ControlBlock> write_control(const ControlOptions& o) {
    std::vector<Step> steps = make_steps(o);
    evaluate(steps, o);
    const fs::path dir = o.out / "vectors" / "accelerator";
    std::vector<std::string> sd, su, cdat, cu, cyc, rst, in, exp;
    char buf[32];
    for (const Step& s : steps) {
        std::vector<uint8_t> st = system::pack_states(s.robots), cm = system::pack_commands(s.result.commands);
        st.resize(o.robots * system::kStateBytes, 0);
        cm.resize(o.robots * system::kCommandBytes, 0);
        sd.push_back(hex_bytes(st.data(), st.size()));
        cdat.push_back(hex_bytes(cm.data(), cm.size()));
        std::snprintf(buf, sizeof buf, "%04zx", s.robots.size());
        su.push_back(buf);
        std::snprintf(buf, sizeof buf, "%04x", prediction_overflows(s.result));
        cu.push_back(buf);
        std::snprintf(buf, sizeof buf, "%08llx", static_cast<unsigned long long>(s.cycles));
        cyc.push_back(buf);
        rst.push_back(s.reset ? "1" : "0");
        ordered_json j;
        j["robots"] = ordered_json::array();
        for (const golden::RobotState& r : s.robots)
            j["robots"].push_back({{"x", r.x.raw()}, {"y", r.y.raw()}, {"vx", r.vx.raw()}, {"vy", r.vy.raw()},
                                   {"ax", r.ax.raw()}, {"ay", r.ay.raw()}, {"tx", r.tx.raw()}, {"ty", r.ty.raw()},
                                   {"free_steps", r.free_steps}});
        in.push_back(j.dump());
        ordered_json e = step_output(s.result);
        e["cycles"] = s.cycles;
        e["latency_ns"] = static_cast<double>(s.cycles) * o.arch.clock_ns;
        exp.push_back(e.dump());
    }
    write_text(dir / "s_axis_step.hex", lines(sd));
    write_text(dir / "s_axis_step_tuser.hex", lines(su));
    write_text(dir / "m_axis_commands.hex", lines(cdat));
    write_text(dir / "m_axis_commands_tuser.hex", lines(cu));
    write_text(dir / "cycles.hex", lines(cyc));
    write_text(dir / "reset.hex", lines(rst));
    write_text(dir / "steps.jsonl", lines(in));
    write_text(dir / "expected.jsonl", lines(exp));

    ControlBlock cb;
    cb.block = cb.module = "accelerator";
    cb.what = "control steps";
    cb.variants = {{o.arch.name, {}}};
    cb.steps = static_cast<unsigned>(steps.size());
    cb.icarus_steps = std::min(cb.steps, o.icarus_steps);
    std::vector<long> all;
    for (const Step& s : steps) all.push_back(static_cast<long>(s.cycles));
    cb.min_cycles = *std::min_element(all.begin(), all.end());
    cb.max_cycles = *std::max_element(all.begin(), all.end());
    cb.median_cycles = median(all);

    const std::vector<std::pair<std::string, long>> params = accelerator_params(o);
    write_text(o.out / "tb" / "tb_accelerator.v", testbench(params, steps.size(), static_cast<uint64_t>(cb.max_cycles)));
    const std::vector<RtlPort> ports = read_ports(o.yosys, o.rtl, "accelerator", o.out);
    write_text(o.out / "blocks" / "accelerator.md",
               datasheet(o, ports, parameters(o.rtl / "accelerator.v"), params, steps, cb));

    // The scheduler and the controller: the testbench plays the units.
    const ControllerVectors cv = controller_vectors(steps, o);
    const fs::path sdir = o.out / "vectors" / "scheduler";
    for (unsigned j = 0; j < o.robots; ++j)
        for (std::size_t c = 0; c < kNChannels; ++c) {
            const ChannelLog& l = cv.logs[j][c];
            // a pad line: $readmemh needs a word even where a channel is never used
            write_text(o.out / chan_file(j, kChannels[c].name, "req"),
                       lines(l.req) + std::string(req_bits(kChannels[c].unit) / 4, '0') + "\n");
            write_text(o.out / chan_file(j, kChannels[c].name, "resp"),
                       lines(l.resp) + std::string(resp_bits(kChannels[c].unit) / 4, '0') + "\n");
        }
    write_text(sdir / "reached.hex", lines(cv.reached));
    write_text(sdir / "predicted.hex", lines(cv.predicted));
    write_text(sdir / "pred_overflow.hex", lines(cv.pred_overflow));
    std::vector<ControlBlock> out = {cb};
    const uint64_t longest = static_cast<uint64_t>(cb.max_cycles);
    for (const char* block : {"scheduler", "robot_controller"}) {
        const std::vector<Param> rp = parameters(o.rtl / (std::string(block) + ".v"));
        std::vector<std::pair<std::string, long>> bp = only(params, rp);
        ControlBlock b;
        b.block = b.module = block;
        b.what = "control steps, units played by the testbench";
        b.steps = cb.steps;
        b.icarus_steps = cb.steps;
        b.min_cycles = cb.min_cycles;
        b.median_cycles = cb.median_cycles;
        b.max_cycles = cb.max_cycles;
        if (b.block == "scheduler") {
            b.variants = {{"responders", {}}};
            write_text(o.out / "tb" / "tb_scheduler.v", scheduler_tb(bp, steps.size(), cv, o.robots, longest));
        } else {
            bp.insert(bp.begin() + 1, {"Index", 0});
            b.variants = {{"index0", {{"Index", 0}}}};
            if (o.robots > 1)
                b.variants.push_back({"index" + std::to_string(o.robots - 1), {{"Index", static_cast<long>(o.robots) - 1}}});
            write_text(o.out / "tb" / "tb_robot_controller.v", controller_tb(bp, steps.size(), cv, o.robots, longest));
        }
        write_text(o.out / "blocks" / (b.block + ".md"),
                   control_datasheet(b.block, o, read_ports(o.yosys, o.rtl, b.module, o.out), rp, bp, steps, cv));
        out.push_back(b);
    }
    return out;
}

std::string control_run_cases(const std::vector<ControlBlock>& cb) {
    std::ostringstream o;
    for (const ControlBlock& b : cb) {
        o << "      " << b.block << ")\n";
        if (b.icarus_steps < b.steps)  // one step is thousands of cycles of the whole top: Icarus runs fewer
            o << "        n=" << b.steps << "; [ \"$sim\" = icarus ] && n=${MRCA_SPEC_ICARUS_STEPS:-" << b.icarus_steps
              << "}; [ \"$n\" -gt " << b.steps << " ] && n=" << b.steps << "\n";
        for (const ControlVariant& v : b.variants) {
            o << "        params=\"";
            for (std::size_t i = 0; i < v.params.size(); ++i)
                o << (i ? " " : "") << v.params[i].first << "=" << v.params[i].second;
            if (b.icarus_steps < b.steps) o << (v.params.empty() ? "" : " ") << "Steps=$n";
            o << "\"; run $sim " << b.block << " " << v.name << " " << (b.icarus_steps < b.steps ? "$n" : std::to_string(b.steps)) << "\n";
        }
        o << "        ;;\n";
    }
    return o.str();
}

void link_control(const fs::path& out, const std::vector<ControlBlock>& cb) {
    auto edit = [](const fs::path& f, const std::string& before, const std::string& text) {
        std::ifstream in(f, std::ios::binary);
        std::ostringstream s;
        s << in.rdbuf();
        std::string t = s.str();
        const std::size_t at = t.find(before);
        if (at == std::string::npos) throw UsageError("--out: " + f.string() + ": no '" + before + "' to link from");
        t.insert(at, text);
        write_text(f, t);
    };
    std::ostringstream md, html;
    for (const ControlBlock& b : cb) {
        std::string vars;
        for (const ControlVariant& v : b.variants) vars += (vars.empty() ? "" : ", ") + v.name;
        const std::string vec = b.block == "accelerator" ? "vectors/accelerator/" : "vectors/scheduler/";
        md << "| " << b.block << " (" << b.what << ") | [blocks/" << b.block << ".md](blocks/" << b.block
           << ".md) | [tb/tb_" << b.block << ".v](tb/tb_" << b.block << ".v) | [" << vec << "](" << vec << ") ("
           << b.steps << " steps) | " << vars << " |\n";
        html << "<tr><td>" << b.block << " (" << b.what << ")</td><td><a href=\"blocks/" << b.block << ".md\">blocks/"
             << b.block << ".md</a></td><td><a href=\"tb/tb_" << b.block << ".v\">tb/tb_" << b.block
             << ".v</a></td><td><a href=\"vectors/accelerator/steps.jsonl\">vectors/accelerator</a> (" << b.steps
             << " steps)</td><td>" << vars << "; step latency " << b.min_cycles << " / " << b.median_cycles << " / "
             << b.max_cycles << " cycles (min / median / max), one step at a time</td></tr>\n";
    }
    edit(out / "README.md", "\nLayout:", md.str());
    edit(out / "index.html", "</table>", html.str());
}

ordered_json control_manifest(const std::vector<ControlBlock>& cb) {
    ordered_json m = ordered_json::object();
    for (const ControlBlock& b : cb) {
        ordered_json vars = ordered_json::array();
        for (const ControlVariant& v : b.variants) {
            ordered_json vj = {{"name", v.name}};
            for (const auto& [k, val] : v.params) vj["parameters"][k] = val;
            vars.push_back(vj);
        }
        ordered_json e;
        e["steps"] = b.steps;
        e["icarus_steps"] = b.icarus_steps;
        e["variants"] = vars;
        e["cycles"] = {{"min", b.min_cycles}, {"median", b.median_cycles}, {"max", b.max_cycles}};
        m[b.block] = e;
    }
    return m;
}

}  // namespace mrca::app::spec
