// `mrca synth [BLOCK|all] [--target xilinx|ice40]`: area of the RTL blocks
// with the architecture's and the parameters' settings, through Yosys
// (synth_xilinx / synth_ice40; seconds to minutes). Prints one JSON object:
// LUT, FF, DSP and BRAM per block (Yosys' cell counts: LUT1-6 or SB_LUT4;
// FD* or SB_DFF*; DSP48E1 or SB_MAC16; RAMB* or SB_RAM40_4K). A netlist
// with a latch or a failing `check -assert` is an error, not an area.
// --cache DIR keeps each block variant's result, keyed by everything that
// decides it (module, sources, parameters, target, Yosys version), so that a
// sweep (mrca explore) synthesises each variant once; concurrent processes
// sharing DIR wait for each other's variant instead of repeating it.
#include <fcntl.h>
#include <sys/file.h>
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

#include "app/synth.hpp"

#include <atomic>

#include "app/commands.hpp"
#include "app/options.hpp"
#include "tlm/protocol/axis_fields.hpp"

#ifndef MRCA_RTL_DIR
#define MRCA_RTL_DIR "rtl/src"
#endif

namespace mrca::app {

namespace {

// scheduler_shared.v's default Controllers parameter.
constexpr unsigned kSharedDefaultControllers = 4;

struct SynthOptions {
    std::string block = "all", target = "xilinx", arch_file, config_file, policy = "rvo", yosys = "yosys", cache_dir;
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

// The headers every RTL source may include (two generated from the field
// tables, one of shared functions):
// part of each result's cache key, as the sources are.
std::vector<std::string> rtl_headers() { return {"mrca_axis_fields.vh", "mrca_axis_widths.vh", "mrca_fixed_functions.vh"}; }

// The block, its two micro-architectures and their lane (rtl/src/neighbour_select.v).
std::vector<std::string> neighbour_select_files() {
    return {"neighbour_select.v", "neighbour_select_pairs.v", "neighbour_select_grid.v", "neighbour_select_lane.v"};
}

std::vector<std::string> cordic_files() {
    return {"cordic.v", "cordic_pre_translate.v", "cordic_pre_rotate.v", "cordic_micro.v",
            "cordic_pipe.v", "cordic_serial.v", "cordic_phase_post.v", "cordic_round.v"};
}


// The interconnect of the architecture's unit pools for n robots: a shared
// pool's arbiter_<kind> (rtl/src/pool_arbiter.v, its clients the n
// controllers), a robot's private pool of several units its dispatch_<kind>
// (rtl/src/unit_dispatch.v, as rtl/src/accelerator.v wires it); a private
// single unit is wired straight to its controller (nothing to count). A
// CORDIC pool has one arbiter per channel (translate, rotate: the TLM's two);
// its clients are the controllers only, since the synthesised
// velocity_selector holds its own CORDIC cores (as the RTL selector in
// tlm/system/accelerator.cpp, which is no CORDIC client). TDATA widths are
// the channels' (tlm/protocol/axis_fields.cpp). Depth (transactions in
// flight per unit the arbiter tracks): the requests the clients can have
// outstanding (a controller sends its n-1 pair checks as one batch, one
// request otherwise), at most the unit's latency + 3 (what it holds before
// an edge, latency + 1, and a first- and a second-round grant at the edge),
// a selector's latency + 2 (one selection and the next): the Depth
// rtl/src/accelerator.v gives its pools.
std::vector<Job> pool_jobs(const system::ArchitectureConfig& a, unsigned n) {
    struct Pool {
        const char* kind;
        const system::UnitConfig& u;
        axis::Unit channel;
        long per_client;  // requests a controller has outstanding at most
    };
    const long batch = n > 1 ? static_cast<long>(n) - 1 : 1;
    const Pool pools[] = {{"update_unit", a.update_unit, axis::Unit::update_unit, 1},
                          {"collision_unit", a.collision_unit, axis::Unit::collision_unit, batch},
                          {"velocity_selector", a.velocity_selector, axis::Unit::velocity_selector, 1},
                          {"cordic_translate", a.cordic, axis::Unit::cordic_translate, 1},
                          {"cordic_rotate", a.cordic, axis::Unit::cordic_rotate, 1}};
    std::vector<Job> jobs;
    for (const Pool& pl : pools) {
        const long units = pl.u.units(n);
        const long in_w = static_cast<long>(axis::request_bytes(pl.channel) * 8);
        const long out_w = static_cast<long>(axis::response_bytes(pl.channel) * 8);
        const bool shared = pl.u.mapping == system::Mapping::shared;
        // The pools' clients are the controllers: one per robot, or the shared ones.
        const long clients = shared ? static_cast<long>(a.controller_count(n)) : 1;
        if (clients == 1 && units == 1) continue;  // straight wiring
        if (shared) {
            long depth = clients * pl.per_client;
            const long cap = static_cast<long>(pl.u.latency) + (pl.channel == axis::Unit::velocity_selector ? 2 : 3);
            if (depth > cap) depth = cap;
            if (depth > 255) depth = 255;
            jobs.push_back({std::string("arbiter_") + pl.kind, "pool_arbiter", {"pool_arbiter.v"},
                            {{"Clients", clients}, {"Units", units}, {"InW", in_w}, {"OutW", out_w},
                             {"Depth", depth}}});
        } else {
            jobs.push_back({std::string("dispatch_") + pl.kind, "unit_dispatch", {"unit_dispatch.v"},
                            {{"Units", units}, {"InW", in_w}, {"OutW", out_w},
                             {"Depth", pl.per_client > 255 ? 255L : pl.per_client}}});
        }
    }
    return jobs;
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
    // The pipelined unit's stages, set only when not the default (as below).
    if (const unsigned s = a.collision_unit.cd_stages_param()) all.back().params.emplace_back("Stages", s);
    // Set only when not 1, so that the one-per-stage jobs (and their cached
    // results) stay what they were.
    auto per_stage = [&a](std::vector<std::pair<std::string, long>> params) {
        if (a.cordic.rotations_per_stage != 1) params.emplace_back("RotationsPerStage", a.cordic.rotations_per_stage);
        return params;
    };
    for (int function : {0, 1}) {
        all.push_back({function == 0 ? "cordic_translate" : "cordic_rotate", "cordic", cordic_files(),
                       per_stage({{"Function", function}, {"Iterations", p.cordic.iterations},
                                  {"GuardBits", p.cordic.guard_bits},
                                  {"Serial", a.cordic.micro_architecture == "word_serial"},
                                  {"CoarseRotation", p.cordic.coarse_rotation},
                                  {"GainCompensation", p.cordic.gain_compensation}})});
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
    all.back().params = per_stage(all.back().params);
    // The controller holds a copy of the selector's ROM (its candidates' speed levels).
    all.push_back({"robot_controller", "robot_controller", {"robot_controller.v", "velocity_selector_rom.v"},
                   controller_params(p, slots)});
    // The overlapped schedule's extra states (set only then: the other jobs
    // and their cached results stay what they were).
    if (a.overlapped_controller) all.back().params.emplace_back("Overlap", 1);
    // Shared controllers: the controller's shared mode, and the scheduler
    // with the state memory (rtl/src/scheduler_shared.v) instead.
    const bool shared = a.controllers != 0;
    const long controllers = static_cast<long>(a.controller_count(slots));
    if (shared) {
        std::vector<std::pair<std::string, long>>& rc = all.back().params;
        rc.emplace_back("Shared", 1);
        rc.emplace_back("Controllers", controllers);
        rc.emplace_back("ReadCycles", a.state_read_cycles);
        if (a.dispatch_next_free) rc.emplace_back("NextFree", 1);
    }
    // The scheduler holds `slots` controllers: its area is the control plane's.
    std::vector<std::pair<std::string, long>> sched = controller_params(p, slots);
    if (a.overlapped_controller) sched.emplace_back("CtrlOverlap", 1);
    sched.emplace_back("Tolerance", p.target_tolerance.raw());
    sched.emplace_back("SchedulerCycles", a.scheduler_cycles);
    // Shared target checkers (set only then, as Overlap), at most one per robot.
    if (a.target_checkers != 0) sched.emplace_back("TargetCheckers", a.rtl_target_checkers(slots));
    // With neighbour selection the scheduler holds the block (rtl/src/scheduler.v).
    const bool select = !golden::selects_all(p.nbr) && slots >= 2;
    if (select) {
        const std::string problem = axis::neighbour_slots_problem(p.nbr);
        if (!problem.empty()) throw UsageError("--config: max_neighbours " + problem);
        sched.emplace_back("NbrSelect", 1);
        sched.emplace_back("NbrMaxNeighbours", p.nbr.max_neighbours);
        sched.emplace_back("NbrRadius", p.nbr.limit_radius ? p.nbr.radius.raw() : 0);
        sched.emplace_back("NbrRadiusNone", p.nbr.limit_radius ? 0 : 1);
        // The architecture's lanes (neighbour_select.lanes), at most one per robot,
        // or its spatial grid.
        if (a.neighbour_lanes != 1)
            sched.emplace_back("NbrLanes", std::min<long>(a.neighbour_lanes, static_cast<long>(slots)));
        if (a.neighbour_grid_bits != 0) sched.emplace_back("NbrGridBits", a.neighbour_grid_bits);
    }
    if (select && shared) all[all.size() - 1].params.emplace_back("Select", 1);
    std::vector<std::string> sched_files = {shared ? "scheduler_shared.v" : "scheduler.v", "scheduler_target_check.v",
                                            "robot_controller.v", "velocity_selector_rom.v"};
    for (const std::string& f : neighbour_select_files()) sched_files.push_back(f);
    if (shared) {
        // One target checker on the beat stream, the sequential schedule (both checked).
        std::vector<std::pair<std::string, long>> keep;
        for (const auto& kv : sched)
            if (kv.first != "SchedulerCycles" && kv.first != "TargetCheckers" && kv.first != "CtrlOverlap")
                keep.push_back(kv);
        sched = keep;
        // Yosys elaborates the module at every chparam, and each shape on the
        // way must pass scheduler_shared.v's check: below its default of 4
        // controllers, Controllers goes before NMax. (Only then: the order
        // moves ABC's mapping a little, and recorded areas are of this one.)
        if (slots < kSharedDefaultControllers)
            sched.insert(sched.begin(), {"Controllers", static_cast<long>(controllers)});
        else
            sched.emplace_back("Controllers", controllers);
        sched.emplace_back("ReadCycles", a.state_read_cycles);
        if (a.dispatch_next_free) sched.emplace_back("NextFree", 1);
    }
    all.push_back({"scheduler", shared ? "scheduler_shared" : "scheduler", sched_files, sched});
    for (Job& j : pool_jobs(a, slots)) all.push_back(std::move(j));
    // The block on its own: NMax = the robots, the field tables' 8 neighbour
    // slots. In `all` only when the parameters select (inside the scheduler,
    // as the controllers); else synthesised by name only.
    Job nbr{"neighbour_select", "neighbour_select", neighbour_select_files(),
            {{"NMax", slots < 2 ? 2L : static_cast<long>(slots)},
             {"MaxNeighbours", static_cast<long>(axis::kNeighbourSlots)}}};
    if (a.neighbour_lanes != 1)
        nbr.params.emplace_back("Lanes", std::min<long>(a.neighbour_lanes, slots < 2 ? 2L : static_cast<long>(slots)));
    if (a.neighbour_grid_bits != 0) nbr.params.emplace_back("GridBits", a.neighbour_grid_bits);
    if (block == "all") {
        if (select) all.push_back(std::move(nbr));
        return all;
    }
    all.push_back(std::move(nbr));
    std::vector<Job> chosen;
    for (const Job& j : all)
        if (j.name == block || j.top == block) chosen.push_back(j);
    if (chosen.empty())
        throw UsageError("BLOCK '" + block + "': no RTL (have update_unit, collision_unit, cordic, " +
                         "velocity_selector, robot_controller, scheduler, neighbour_select, and the architecture's pool_arbiter " +
                         "(arbiter_<unit>) / unit_dispatch (dispatch_<unit>) jobs)");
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

// 7-series LUTs used as memory (distributed RAM and shift registers in
// SLICEM LUTs), which Yosys counts as RAM* / SRL* cells, not LUT*: each
// cell's LUT6 sites, so that "lut" + "lutram" is the LUTs used.
long xilinx_lutram(const nlohmann::json& cells) {
    static const std::pair<const char*, long> kSites[] = {
        {"RAM32M16", 8}, {"RAM64M8", 8}, {"RAM32M", 4},   {"RAM64M", 4},    {"RAM256X1S", 4}, {"RAM256X1D", 8},
        {"RAM128X1D", 4}, {"RAM128X1S", 2}, {"RAM64X1D", 2}, {"RAM32X1D", 2}, {"RAM64X1S", 1}, {"RAM32X1S", 1},
        {"RAM32X2S", 1}, {"RAM16X1S", 1}, {"RAM16X1D", 2}, {"SRL16E", 1}, {"SRLC16E", 1}, {"SRLC32E", 1}};
    long n = 0;
    for (auto it = cells.begin(); it != cells.end(); ++it)
        for (const auto& [name, sites] : kSites)
            if (it.key() == name) n += sites * it.value().get<long>();
    return n;
}

// `yosys -V`, e.g. "Yosys 0.23 (git sha1 ...)": recorded with every result.
std::string yosys_version(const std::string& yosys) {
    const std::string cmd = yosys + " -V 2>/dev/null";
    std::string out;
    if (FILE* p = ::popen(cmd.c_str(), "r")) {
        std::array<char, 256> buf{};
        while (std::fgets(buf.data(), static_cast<int>(buf.size()), p) != nullptr) out += buf.data();
        if (::pclose(p) != 0) out.clear();
    }
    while (!out.empty() && (out.back() == '\n' || out.back() == '\r')) out.pop_back();
    if (out.empty()) throw UsageError("--yosys " + yosys + ": cannot run it (is Yosys installed?)");
    return out;
}

// FNV-1a, 64 bits: a stable cache key (std::hash may change between builds).
uint64_t fnv1a(const std::string& text, uint64_t h = 14695981039346656037ULL) {
    for (const unsigned char c : text) h = (h ^ c) * 1099511628211ULL;
    return h;
}

// The passes after the sources and parameters: the mapping, then read-only
// checks, so that a netlist with a latch, a logic loop or a conflicting
// driver fails instead of reporting an area (Xilinx latches map to LDCE/LDPE;
// iCE40 has none and makes them loops, which check finds).
std::string yosys_passes(const Job& job, const SynthOptions& o) {
    std::string s = "synth_" + o.target + " -flatten -top " + job.top + "\ncheck -assert\n";
    if (o.target == "xilinx") s += "select -assert-none t:LD*\n";
    return s;
}

std::string cache_key(const Job& job, const SynthOptions& o, const std::string& version) {
    namespace fs = std::filesystem;
    std::string text = job.name + "\n" + job.top + "\n" + o.target + "\n" + version + "\n" + yosys_passes(job, o);
    for (const auto& [k, v] : job.params) text += k + "=" + std::to_string(v) + "\n";
    std::vector<std::string> files = job.files;
    for (const std::string& h : rtl_headers()) files.push_back(h);
    for (const std::string& f : files) {
        std::ifstream in(fs::path(MRCA_RTL_DIR) / f, std::ios::binary);
        text += f + "\n" + std::string(std::istreambuf_iterator<char>(in), {}) + "\n";
    }
    char hex[17];
    std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(fnv1a(text)));
    return job.name + "-" + hex;
}

nlohmann::ordered_json synthesise(const Job& job, const SynthOptions& o);

// synthesise() through the cache: a held lock per key, so that processes
// sharing the directory synthesise each variant once.
nlohmann::ordered_json synthesise_cached(const Job& job, const SynthOptions& o, const std::string& version,
                                         bool* hit) {
    namespace fs = std::filesystem;
    *hit = false;
    if (o.cache_dir.empty()) return synthesise(job, o);
    const fs::path dir(o.cache_dir);
    std::error_code ec;
    fs::create_directories(dir, ec);
    if (ec) throw UsageError("--cache " + o.cache_dir + ": cannot create it (" + ec.message() + ")");
    const std::string key = cache_key(job, o, version);
    const fs::path result = dir / (key + ".json"), lock = dir / (key + ".lock");
    const int fd = ::open(lock.c_str(), O_CREAT | O_RDWR, 0644);
    if (fd < 0) throw UsageError("--cache " + o.cache_dir + ": cannot write " + lock.string());
    ::flock(fd, LOCK_EX);
    nlohmann::ordered_json r;
    if (std::ifstream in(result); in) {
        r = nlohmann::ordered_json::parse(in, nullptr, false);
        // A result from before the lutram count is synthesised again.
        if (!r.is_discarded() && r.contains("lut") && r.contains("lutram")) *hit = true;
    }
    if (!*hit) {
        try {
            r = synthesise(job, o);
        } catch (...) {
            ::close(fd);
            throw;
        }
        const fs::path tmp = dir / (key + ".json.tmp" + std::to_string(::getpid()));
        std::ofstream(tmp) << r.dump(2) << "\n";
        fs::rename(tmp, result, ec);  // atomic: a reader sees the old file or the whole new one
    }
    ::close(fd);  // releases the lock
    return r;
}

nlohmann::ordered_json synthesise(const Job& job, const SynthOptions& o) {
    namespace fs = std::filesystem;
    // One directory per call: synth_area() may run several at once.
    static std::atomic<unsigned> calls{0};
    const fs::path dir = fs::temp_directory_path() /
                         ("mrca-synth-" + std::to_string(::getpid()) + "-" + std::to_string(calls++));
    fs::create_directories(dir);
    const fs::path script = dir / (job.name + ".ys"), stat = dir / (job.name + ".json"), log = dir / (job.name + ".log");
    {
        std::ofstream ys(script);
        // -I: the generated headers the sources include (rtl_headers()).
        for (const std::string& f : job.files)
            ys << "read_verilog -sv -I" << MRCA_RTL_DIR << " " << (fs::path(MRCA_RTL_DIR) / f).string() << "\n";
        for (const auto& [k, v] : job.params) ys << "chparam -set " << k << " " << v << " " << job.top << "\n";
        ys << yosys_passes(job, o);
        ys << "tee -q -o " << stat.string() << " stat -json\n";
    }
    const std::string cmd = o.yosys + " -q -l " + log.string() + " -s " + script.string() + " > /dev/null 2>&1";
    if (std::system(cmd.c_str()) != 0) {
        // Yosys' first ERROR line says which check or pass failed.
        std::string why;
        std::ifstream in(log);
        for (std::string line; std::getline(in, line);)
            if (line.rfind("ERROR:", 0) == 0) { why = ": " + line; break; }
        throw UsageError(job.name + ": yosys failed" + why + " (log: " + log.string() + ")");
    }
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
    r["lutram"] = x ? xilinx_lutram(cells) : 0L;  // iCE40 has no LUT memory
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
    long lut = 0, ff = 0, dsp = 0, bram = 0, lutram = 0;
    // Private pools belong to the controllers: one per robot, or the shared ones.
    const long owners = static_cast<long>(a.controller_count(n));
    for (const auto& b : blocks) {
        const std::string name = b["block"].get<std::string>();
        long k = 1;  // the scheduler, holding the robots' controllers
        if (name == "robot_controller" || name == "neighbour_select") {
            k = 0;  // inside the scheduler (neighbour_select: when the parameters select)
        } else if (name.rfind("arbiter_", 0) == 0) {
            k = 1;  // one per shared pool (pool_jobs)
        } else if (name.rfind("dispatch_", 0) == 0) {
            k = owners;  // one per controller's private pool
        } else if (name != "scheduler") {
            const system::UnitConfig& u = unit_of(name, a);
            k = static_cast<long>(u.units(n)) * (u.mapping == system::Mapping::per_robot ? owners : 1);
        }
        units[name] = k;
        lut += k * b["lut"].get<long>();
        ff += k * b["ff"].get<long>();
        dsp += k * b["dsp"].get<long>();
        bram += k * b["bram"].get<long>();
        lutram += k * b["lutram"].get<long>();
    }
    nlohmann::ordered_json t;
    t["robots"] = n;
    t["units"] = units;
    t["lut"] = lut;
    t["ff"] = ff;
    t["dsp"] = dsp;
    t["bram"] = bram;
    t["lutram"] = lutram;
    // What the sum leaves out, so that nobody reads it as the whole chip:
    // nothing since the pools' arbiters and interconnect are blocks too.
    t["excludes"] = nlohmann::ordered_json::array();
    t["note"] = "each velocity_selector holds its own CORDIC cores (thesis: translate + rotate, rvo: rotate), "
                "besides the architecture's CORDIC units; arbiter_* (pool_arbiter) and dispatch_* (unit_dispatch) "
                "are the pools' arbiters and interconnect";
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
        // the simulated models' 8 (rtl/variants.cmake).
        const unsigned slots = o.robots > 0 ? o.robots : 8;
        // The wired control plane's RTL has 8-bit robot ids (the shared one
        // 1,024 robots); the units and the neighbour-selection block take any N.
        const bool control = o.block == "all" || o.block == "scheduler" || o.block == "robot_controller";
        if (slots > 255 && control && a.controllers == 0)
            throw UsageError("--robots " + std::to_string(slots) + ": the RTL scheduler holds at most 255 (shared "
                             "controllers, \"controllers\": C, hold 1,024; the units and neighbour_select synthesise "
                             "one by one for any N)");
        if (control && a.controllers != 0 && a.target_checkers != 0)
            throw UsageError("--arch: target_checkers " + std::to_string(a.target_checkers) +
                             " with controllers: the shared scheduler (rtl/src/scheduler_shared.v) has one target "
                             "checker on the step's beat stream");
        out["scheduler_slots"] = slots;
        const std::string version = yosys_version(o.yosys);
        out["tool"] = version;
        for (const Job& job : jobs_for(o.block, p, a, slots)) {
            std::cerr << "mrca synth: " << job.name << " (synth_" << o.target << ") ...";
            bool hit = false;
            try {
                out["blocks"].push_back(synthesise_cached(job, o, version, &hit));
            } catch (const UsageError&) {
                std::cerr << " failed\n";  // the error follows on its own line
                throw;
            }
            std::cerr << (hit ? " cached\n" : " done\n");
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

std::vector<std::pair<std::string, long>> controller_params(const golden::ControllerParams& p, unsigned slots) {
    std::vector<std::pair<std::string, long>> v = {{"NMax", static_cast<long>(slots)},
            {"Policy", p.policy == golden::Policy::rvo},
            {"T", p.t},
            {"R2", static_cast<long>(p.r2.raw())},
            {"R2Reached", static_cast<long>(p.r2_reached.raw())},
            {"NearR2", static_cast<long>(p.near_r2.raw())},
            {"FreeStepsK", p.free_steps_k},
            {"MaxIterations", p.max_iterations},
            {"RightHandRule", p.right_hand_rule},
            {"VMax", p.planner.v_max.raw()},
            {"GainQ8_8", p.planner.gain_q8_8},
            {"Bias", p.planner.bias.raw()},
            {"RvoTable", static_cast<long>(golden::rvo_candidate_rom(p.vs.rvo).size())}};
    // rvo's radii by speed level, only when not the RTL's defaults (so the
    // default packages and cached results stay as they were); none: no limit.
    if (p.policy == golden::Policy::rvo && p.r2_levels != golden::rvo_r2_levels()) {
        for (std::size_t k = 0; k < 4; ++k)
            v.emplace_back("R2Level" + std::to_string(k),
                           k < p.r2_levels.size() ? static_cast<long>(p.r2_levels[k].raw()) : 0xFFFFFFFFL);
    }
    // The detour's constants, likewise only when not the defaults.
    const golden::ControllerParams d = golden::default_params(golden::Policy::rvo);
    if (p.policy == golden::Policy::rvo && (p.wait_steps != d.wait_steps || p.detour_steps != d.detour_steps ||
                                            p.planner.detour_bias.raw() != d.planner.detour_bias.raw())) {
        v.emplace_back("WaitSteps", p.wait_steps);
        v.emplace_back("DetourSteps", p.detour_steps);
        v.emplace_back("DetourBias", p.planner.detour_bias.raw());
    }
    // Make way, only when on (off is the RTL's default): the phase and its constants.
    if (p.policy == golden::Policy::rvo && p.make_way.enabled) {
        v.emplace_back("MakeWay", 1);
        v.emplace_back("MakeWayReachR2", static_cast<long>(p.make_way.reach_r2.raw()));
        v.emplace_back("MakeWayLineR2", static_cast<long>(p.make_way.line_r2.raw()));
        v.emplace_back("MakeWayOffset", p.make_way.offset.raw());
    }
    return v;
}

nlohmann::ordered_json synth_area(const std::string& block, const golden::ControllerParams& p,
                                  const system::ArchitectureConfig& a, const AreaRequest& r) {
    SynthOptions o;
    o.block = block;
    o.target = r.target;
    o.yosys = r.yosys;
    o.cache_dir = r.cache_dir;
    const std::string version = yosys_version(o.yosys);
    nlohmann::ordered_json out = nlohmann::ordered_json::array();
    bool hit = false;
    for (const Job& job : jobs_for(block, p, a, r.slots)) out.push_back(synthesise_cached(job, o, version, &hit));
    return out;
}

std::string synth_tool_version(const std::string& yosys) { return yosys_version(yosys); }

Command add_synth_command(CLI::App& app) {
    auto o = std::make_shared<SynthOptions>();
    CLI::App* sub = app.add_subcommand("synth", "Area of the RTL blocks (LUT, FF, DSP, BRAM) through Yosys");
    sub->add_option("BLOCK", o->block,
                    "update_unit, collision_unit, cordic, cordic_translate, cordic_rotate, velocity_selector, "
                    "robot_controller, scheduler (with its controllers), neighbour_select (in all when --config selects neighbours) or all")
        ->capture_default_str();
    sub->add_option("--target", o->target, "FPGA family")->check(CLI::IsMember({"xilinx", "ice40"}))->capture_default_str();
    o->arch_opt = sub->add_option("--arch", o->arch_file, "Architecture file: micro-architectures (docs/timing.md)")
                      ->type_name("FILE");
    o->policy_opt = sub->add_option("--policy", o->policy, "Policy (collision unit's rule, parameter defaults)")
                        ->check(CLI::IsMember({"thesis", "rvo"}))
                        ->capture_default_str();
    o->config_opt = sub->add_option("--config", o->config_file, "Parameter file (docs/config.md)")->type_name("FILE");
    sub->add_option("--yosys", o->yosys, "Yosys executable")->capture_default_str();
    sub->add_option("--cache", o->cache_dir,
                    "Keep each block variant's result here and reuse it (keyed by sources, parameters, target, "
                    "Yosys version)")
        ->type_name("DIR");
    sub->add_option("--robots", o->robots,
                    "Also the accelerator's total for N robots: each block's area times its units in the architecture "
                    "(the scheduler then holds N controllers; else 8)")
        ->type_name("N")
        ->check(CLI::Range(1, 1024));
    return {sub, [o] { return run_synth(*o); }};
}

}  // namespace mrca::app
