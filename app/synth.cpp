// `mrca synth [BLOCK|all] [--target xilinx|ice40]`: area of the RTL blocks
// with the architecture's and the parameters' settings, through Yosys
// (synth_xilinx / synth_ice40; seconds to minutes). Prints one JSON object:
// LUT, FF, DSP and BRAM per block (Yosys' cell counts: LUT1-6 or SB_LUT4;
// FD* or SB_DFF*; DSP48E1 or SB_MAC16; RAMB* or SB_RAM40_4K).
#include <unistd.h>

#include <array>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "app/commands.hpp"
#include "app/options.hpp"

#ifndef MRCA_RTL_DIR
#define MRCA_RTL_DIR "rtl/src"
#endif

namespace mrca::app {

namespace {

struct SynthOptions {
    std::string block = "all", target = "xilinx", arch_file, config_file, policy = "rvo", yosys = "yosys";
    unsigned robots = 0;  // --robots N: the accelerator's total for N robots (0: none)
    CLI::Option* policy_opt = nullptr;
    CLI::Option* config_opt = nullptr;
    CLI::Option* arch_opt = nullptr;
};

struct Job {
    std::string name;                   // block (and variant) as reported
    std::string top;                    // Verilog module
    std::vector<std::string> files;     // under rtl/src
    std::vector<std::pair<std::string, long>> params;
};

std::vector<std::string> cordic_files() {
    return {"cordic.v", "cordic_pre_translate.v", "cordic_pre_rotate.v", "cordic_micro.v",
            "cordic_pipe.v", "cordic_serial.v", "cordic_phase_post.v", "cordic_round.v"};
}

// The controller's parameters (rtl/src/robot_controller.v), from the run's.
std::vector<std::pair<std::string, long>> controller_params(const golden::ControllerParams& p, unsigned slots) {
    return {{"NMAX", static_cast<long>(slots)},
            {"Policy", p.policy == golden::Policy::rvo},
            {"T", p.t},
            {"R2", static_cast<long>(p.r2.raw())},
            {"NearR2", static_cast<long>(p.near_r2.raw())},
            {"FreeStepsK", p.free_steps_k},
            {"MaxIterations", p.max_iterations},
            {"RightHandRule", p.right_hand_rule},
            {"VMax", p.planner.v_max.raw()},
            {"GainQ8_8", p.planner.gain_q8_8},
            {"Bias", p.planner.bias.raw()},
            {"RvoTable", static_cast<long>(golden::rvo_candidate_rom(p.vs.rvo).size())}};
}

std::vector<Job> jobs_for(const std::string& block, const golden::ControllerParams& p,
                          const system::ArchitectureConfig& a, unsigned slots) {
    std::vector<Job> all;
    all.push_back({"update_unit", "update_unit", {"update_unit.v", "axis_unit_pipe.v"},
                   {{"Pipelined", a.update_unit.micro_architecture == "pipelined"}, {"TFracBits", p.um.t_frac_bits}}});
    all.push_back({"collision_unit", "collision_unit", {"collision_unit.v", "axis_unit_pipe.v"},
                   {{"Pipelined", a.collision_unit.micro_architecture == "pipelined"},
                    {"Policy", p.policy == golden::Policy::rvo},
                    {"TauQ8_8", p.cd.tau.raw()}}});
    for (int function : {0, 1}) {
        all.push_back({function == 0 ? "cordic_translate" : "cordic_rotate", "cordic", cordic_files(),
                       {{"Function", function}, {"Iterations", p.cordic.iterations}, {"GuardBits", p.cordic.guard_bits},
                        {"Serial", a.cordic.micro_architecture == "word_serial"},
                        {"CoarseRotation", p.cordic.coarse_rotation}, {"GainCompensation", p.cordic.gain_compensation}}});
    }
    std::vector<std::string> vs_files = {"velocity_selector.v", "velocity_selector_rom.v"};
    for (const std::string& f : cordic_files()) vs_files.push_back(f);
    all.push_back({"velocity_selector", "velocity_selector", vs_files,
                   {{"Policy", p.policy == golden::Policy::rvo},
                    {"MagnitudeStep", p.vs.thesis.magnitude_step.raw()},
                    {"MagnitudeMin", p.vs.thesis.magnitude_min.raw()},
                    {"MagnitudeReset", p.vs.thesis.magnitude_reset.raw()},
                    {"PhaseStep", p.vs.thesis.phase_step.raw()},
                    {"Speeds", p.vs.rvo.speeds}, {"Headings", p.vs.rvo.headings},
                    {"Iterations", p.cordic.iterations}, {"GuardBits", p.cordic.guard_bits},
                    {"Serial", a.cordic.micro_architecture == "word_serial"},
                    {"CoarseRotation", p.cordic.coarse_rotation}, {"GainCompensation", p.cordic.gain_compensation}}});
    all.push_back({"robot_controller", "robot_controller", {"robot_controller.v"}, controller_params(p, slots)});
    // The scheduler holds `slots` controllers: its area is the control plane's.
    std::vector<std::pair<std::string, long>> sched = controller_params(p, slots);
    sched.emplace_back("Tolerance", p.target_tolerance.raw());
    sched.emplace_back("SchedulerCycles", a.scheduler_cycles);
    all.push_back({"scheduler", "scheduler", {"scheduler.v", "robot_controller.v"}, sched});
    if (block == "all") return all;
    std::vector<Job> chosen;
    for (const Job& j : all)
        if (j.name == block || j.top == block) chosen.push_back(j);
    if (chosen.empty())
        throw UsageError("BLOCK '" + block + "': no RTL (have update_unit, collision_unit, cordic, " +
                         "velocity_selector, robot_controller, scheduler)");
    return chosen;
}

// Sums the cells of the design whose type starts with one of the prefixes.
long count(const nlohmann::json& cells, std::initializer_list<const char*> prefixes) {
    long n = 0;
    for (auto it = cells.begin(); it != cells.end(); ++it)
        for (const char* p : prefixes)
            if (it.key().rfind(p, 0) == 0) n += it.value().get<long>();
    return n;
}

nlohmann::ordered_json synthesise(const Job& job, const SynthOptions& o) {
    namespace fs = std::filesystem;
    const fs::path dir = fs::temp_directory_path() / ("mrca-synth-" + std::to_string(::getpid()));
    fs::create_directories(dir);
    const fs::path script = dir / (job.name + ".ys"), stat = dir / (job.name + ".json"), log = dir / (job.name + ".log");
    {
        std::ofstream ys(script);
        for (const std::string& f : job.files) ys << "read_verilog -sv " << (fs::path(MRCA_RTL_DIR) / f).string() << "\n";
        for (const auto& [k, v] : job.params) ys << "chparam -set " << k << " " << v << " " << job.top << "\n";
        ys << "synth_" << o.target << " -flatten -top " << job.top << "\n";
        ys << "tee -q -o " << stat.string() << " stat -json\n";
    }
    const std::string cmd = o.yosys + " -q -l " + log.string() + " -s " + script.string() + " > /dev/null 2>&1";
    if (std::system(cmd.c_str()) != 0)
        throw UsageError(job.name + ": yosys failed (log: " + log.string() + ")");
    std::ifstream in(stat);
    const nlohmann::json j = nlohmann::json::parse(in, nullptr, false);
    if (j.is_discarded() || !j.contains("design"))
        throw UsageError(job.name + ": cannot read yosys statistics " + stat.string());
    const nlohmann::json& cells = j["design"]["num_cells_by_type"];
    nlohmann::ordered_json r;
    r["block"] = job.name;
    nlohmann::ordered_json params;
    for (const auto& [k, v] : job.params) params[k] = v;
    r["parameters"] = params;
    const bool x = o.target == "xilinx";
    r["lut"] = x ? count(cells, {"LUT"}) : count(cells, {"SB_LUT4"});
    r["ff"] = x ? count(cells, {"FD"}) : count(cells, {"SB_DFF"});
    r["dsp"] = x ? count(cells, {"DSP48"}) : count(cells, {"SB_MAC16"});
    r["bram"] = x ? count(cells, {"RAMB"}) : count(cells, {"SB_RAM40"});
    r["cells"] = j["design"]["num_cells"];
    fs::remove_all(dir);
    return r;
}

// The architecture's unit entry for a synthesised block.
const system::UnitConfig& unit_of(const std::string& block, const system::ArchitectureConfig& a) {
    if (block == "update_unit") return a.update_unit;
    if (block == "collision_unit") return a.collision_unit;
    if (block == "velocity_selector") return a.velocity_selector;
    return a.cordic;  // cordic_translate, cordic_rotate: the two channels of one CORDIC unit
}

// Per block: units in the architecture for n robots, and their sum.
nlohmann::ordered_json accelerator_total(const nlohmann::ordered_json& blocks, const system::ArchitectureConfig& a,
                                         unsigned n) {
    nlohmann::ordered_json units = nlohmann::ordered_json::object();
    long lut = 0, ff = 0, dsp = 0, bram = 0;
    for (const auto& b : blocks) {
        const std::string name = b["block"].get<std::string>();
        long k = 1;  // the scheduler, holding the robots' controllers
        if (name == "robot_controller") {
            k = 0;  // counted inside the scheduler
        } else if (name != "scheduler") {
            const system::UnitConfig& u = unit_of(name, a);
            k = static_cast<long>(u.units(n)) * (u.mapping == system::Mapping::per_robot ? n : 1);
        }
        units[name] = k;
        lut += k * b["lut"].get<long>();
        ff += k * b["ff"].get<long>();
        dsp += k * b["dsp"].get<long>();
        bram += k * b["bram"].get<long>();
    }
    nlohmann::ordered_json t;
    t["robots"] = n;
    t["units"] = units;
    t["lut"] = lut;
    t["ff"] = ff;
    t["dsp"] = dsp;
    t["bram"] = bram;
    // What the sum leaves out, so that nobody reads it as the whole chip.
    t["excludes"] = {"arbiters and interconnect"};
    t["note"] = "each velocity_selector holds its own CORDIC cores (thesis: translate + rotate, rvo: rotate), "
                "besides the architecture's CORDIC units";
    return t;
}

int run_synth(const SynthOptions& o) {
    try {
        const golden::ControllerParams p =
            load_params(o.policy, o.policy_opt->count() > 0, o.config_opt->count() > 0 ? &o.config_file : nullptr);
        const system::ArchitectureConfig a =
            load_architecture(o.arch_opt->count() > 0 ? &o.arch_file : nullptr, p.cordic);
        nlohmann::ordered_json out;
        out["target"] = o.target;
        out["architecture"] = a.name;
        out["blocks"] = nlohmann::ordered_json::array();
        // The controllers the scheduler holds: the robots asked for, else
        // the simulated models' 8 (rtl/CMakeLists.txt).
        const unsigned slots = o.robots > 0 ? o.robots : 8;
        if (slots > 255) throw UsageError("--robots " + std::to_string(slots) + ": the RTL scheduler holds at most 255");
        out["scheduler_slots"] = slots;
        for (const Job& job : jobs_for(o.block, p, a, slots)) {
            std::cerr << "mrca synth: " << job.name << " (synth_" << o.target << ") ...\n";
            out["blocks"].push_back(synthesise(job, o));
        }
        if (o.robots > 0) out["accelerator"] = accelerator_total(out["blocks"], a, o.robots);
        std::cout << out.dump(2) << std::endl;
        return kExitOk;
    } catch (const UsageError& e) {
        std::cerr << "mrca synth: " << e.what() << "\n";
        return kExitBadInput;
    }
}

}  // namespace

Command add_synth_command(CLI::App& app) {
    auto o = std::make_shared<SynthOptions>();
    CLI::App* sub = app.add_subcommand("synth", "Area of the RTL blocks (LUT, FF, DSP, BRAM) through Yosys");
    sub->add_option("BLOCK", o->block,
                    "update_unit, collision_unit, cordic, cordic_translate, cordic_rotate, velocity_selector, "
                    "robot_controller, scheduler (with its controllers) or all")
        ->capture_default_str();
    sub->add_option("--target", o->target, "FPGA family")->check(CLI::IsMember({"xilinx", "ice40"}))->capture_default_str();
    o->arch_opt = sub->add_option("--arch", o->arch_file, "Architecture file: micro-architectures (docs/timing.md)")
                      ->type_name("FILE");
    o->policy_opt = sub->add_option("--policy", o->policy, "Policy (collision unit's rule, parameter defaults)")
                        ->check(CLI::IsMember({"thesis", "rvo"}))
                        ->capture_default_str();
    o->config_opt = sub->add_option("--config", o->config_file, "Parameter file (docs/config.md)")->type_name("FILE");
    sub->add_option("--yosys", o->yosys, "Yosys executable")->capture_default_str();
    sub->add_option("--robots", o->robots,
                    "Also the accelerator's total for N robots: each block's area times its units in the architecture "
                    "(the scheduler then holds N controllers; else 8)")
        ->type_name("N")
        ->check(CLI::Range(1, 1024));
    return {sub, [o] { return run_synth(*o); }};
}

}  // namespace mrca::app
