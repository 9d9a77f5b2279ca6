#include "rtl/bridge/rtl_swap.hpp"

#include <algorithm>
#include <filesystem>
#include <iterator>
#include <memory>
#include <sstream>

#include "rtl/bridge/axis_pins.hpp"
#include "rtl/bridge/control_pins.hpp"
#include "rtl/bridge/rtl_control_plane.hpp"
#include "rtl/bridge/rtl_unit.hpp"
#include "tlm/golden/neighbour_select.hpp"

namespace mrca::rtl {

namespace {

const std::string kNames[] = {"um", "cd", "cordic", "vs", "controller", "scheduler"};

}  // namespace

const std::vector<std::string>& rtl_block_names() {
    static const std::vector<std::string> names(std::begin(kNames), std::end(kNames));
    return names;
}

ImplChoice parse_rtl_list(const std::string& list) {
    ImplChoice c;
    std::vector<std::string> missing;
    std::stringstream ss(list);
    std::string item;
    bool any = false;
    bool controller = false, scheduler = false;
    auto choose = [&](const std::string& name) {
        if (name == "um") c.update_unit_rtl = true;
        else if (name == "cd") c.collision_unit_rtl = true;
        else if (name == "cordic") c.cordic_rtl = true;
        else if (name == "vs") c.velocity_selector_rtl = true;
        else if (name == "controller") controller = true;
        else if (name == "scheduler") scheduler = true;
        else if (std::find(missing.begin(), missing.end(), name) == missing.end()) missing.push_back(name);
    };
    while (std::getline(ss, item, ',')) {
        if (item.empty()) continue;
        any = true;
        if (item == "all") {
            for (const std::string& n : kNames) choose(n);
            continue;
        }
        if (std::find(std::begin(kNames), std::end(kNames), item) == std::end(kNames))
            throw std::invalid_argument("--rtl " + item +
                                        ": unknown block (um, cd, cordic, vs, controller, scheduler, all)");
        choose(item);
    }
    if (!any) throw std::invalid_argument("--rtl: empty list (um, cd, cordic, vs, controller, scheduler, all)");
    if (!missing.empty()) {
        std::string m;
        for (const std::string& s : missing) m += (m.empty() ? "" : ",") + s;
        throw std::invalid_argument("--rtl " + m + ": no RTL twin in this build yet");
    }
    if (controller != scheduler)
        throw std::invalid_argument(std::string("--rtl ") + (controller ? "controller" : "scheduler") +
                                    ": the RTL robot controllers sit inside the RTL scheduler (rtl/src/scheduler.v); "
                                    "swap both: --rtl controller,scheduler");
    c.control_rtl = controller;
    return c;
}

namespace {

void check_unit(const char* opt, const char* block, axis::Unit rtl_block, const system::UnitConfig& u,
                const system::ArchitectureConfig& arch, const golden::ControllerParams& params) {
    system::UnitConfig plain = u;
    try {
        system::apply_micro_architecture(block, plain, params.cordic);
    } catch (const std::exception&) {
        throw std::invalid_argument(std::string("--rtl ") + opt + ": " + block + " micro-architecture '" +
                                    u.micro_architecture + "' has no RTL (iterative, pipelined)");
    }
    if (plain.latency != u.latency || plain.ii != u.ii)
        throw std::invalid_argument(std::string("--rtl ") + opt + ": " + block + " latency " + std::to_string(u.latency) +
                                    " / ii " + std::to_string(u.ii) + " overrides the " + u.micro_architecture +
                                    " RTL's " + std::to_string(plain.latency) + " / " + std::to_string(plain.ii) +
                                    " (drop the architecture's latency/ii)");
    (void)arch;
    golden::ControllerParams p = params;
    p.normalise();
    try {
        (void)make_pins(rtl_block, u.micro_architecture, p, u.rotations_per_stage, u.cd_stages());
    } catch (const std::invalid_argument& e) {
        throw std::invalid_argument(std::string("--rtl ") + opt + ": " + e.what());
    }
}

}  // namespace

void check_rtl_supported(const ImplChoice& choice, const system::ArchitectureConfig& arch,
                         const golden::ControllerParams& params) {
    if (choice.update_unit_rtl) check_unit("um", "update_unit", axis::Unit::update_unit, arch.update_unit, arch, params);
    if (choice.collision_unit_rtl)
        check_unit("cd", "collision_unit", axis::Unit::collision_unit, arch.collision_unit, arch, params);
    if (choice.cordic_rtl) {
        check_unit("cordic", "cordic", axis::Unit::cordic_translate, arch.cordic, arch, params);
        check_unit("cordic", "cordic", axis::Unit::cordic_rotate, arch.cordic, arch, params);
    }
    if (choice.velocity_selector_rtl) {
        system::UnitConfig plain = arch.velocity_selector;
        system::apply_micro_architecture("velocity_selector", plain, params.cordic);
        if (plain.latency != arch.velocity_selector.latency || plain.ii != arch.velocity_selector.ii)
            throw std::invalid_argument("--rtl vs: velocity_selector latency/ii overrides the RTL's (drop them)");
        const system::UnitConfig& vs = arch.velocity_selector;
        const system::UnitConfig& cordic = arch.cordic;
        bool own = cordic.mapping == system::Mapping::per_robot && vs.mapping == system::Mapping::per_robot;
        for (unsigned n : {1u, 2u, 3u, 8u, 64u, 1024u}) own = own && vs.units(n) <= cordic.units(n);
        if (!own)
            throw std::invalid_argument(
                "--rtl vs: the RTL selector has its own CORDIC cores; it matches the TLM only where every selector "
                "has a CORDIC unit to itself (per_robot cordic, at least as many units as selectors), not in '" +
                arch.name + "'");
        golden::ControllerParams p = params;
        p.normalise();
        try {
            (void)make_pins(axis::Unit::velocity_selector, arch.cordic.micro_architecture, p,
                            arch.cordic.rotations_per_stage);
        } catch (const std::invalid_argument& e) {
            throw std::invalid_argument(std::string("--rtl vs: ") + e.what());
        }
    }
    if (choice.control_rtl) {
        const char* opt = "--rtl controller,scheduler: ";
        const std::string why = control_params_difference(params, arch);
        if (!why.empty()) throw std::invalid_argument(opt + why);
        if (arch.scheduler_cycles != 2 || arch.controller_cycles != 1)
            throw std::invalid_argument(std::string(opt) + "scheduler_cycles " + std::to_string(arch.scheduler_cycles) +
                                        " / controller_cycles " + std::to_string(arch.controller_cycles) +
                                        " (the RTL FSMs take 2 / 1)");
        if (arch.target_checkers != 0)
            throw std::invalid_argument(std::string(opt) + "target_checkers " + std::to_string(arch.target_checkers) +
                                        " (the Verilated schedulers have one target checker per robot; the shared "
                                        "ones are checked in regress/equiv/scheduler_equiv_test.cpp)");
        if (arch.controllers != 0) {
            // The shared scheduler (rtl/src/scheduler_shared.v): its own shape checks.
            const std::string shared = shared_control_difference(params, arch, 0);
            if (!shared.empty()) throw std::invalid_argument(opt + shared);
            return;
        }
        if (arch.overlapped_controller)
            throw std::invalid_argument(std::string(opt) +
                                        "controller_schedule overlapped (the Verilated schedulers run the sequential "
                                        "schedule; the overlapped one is checked in the accelerator top, "
                                        "regress/equiv/accelerator_top_test.py)");
        if (arch.neighbour_lanes != 1 && !golden::selects_all(params.nbr))
            throw std::invalid_argument(std::string(opt) + "neighbour_select.lanes " +
                                        std::to_string(arch.neighbour_lanes) +
                                        " (the Verilated schedulers' neighbour selection has 1 lane)");
        if (arch.neighbour_grid_bits != 0 && !golden::selects_all(params.nbr))
            throw std::invalid_argument(std::string(opt) +
                                        "neighbour_select.micro_architecture grid (the Verilated schedulers' neighbour "
                                        "selection walks all pairs; the grid is checked at the block's pins, "
                                        "regress/equiv/neighbour_select_equiv_test.cpp)");
    }
}

void check_rtl_robots(const ImplChoice& choice, const system::ArchitectureConfig& arch,
                      const golden::ControllerParams& params, std::size_t n) {
    if (!choice.control_rtl) return;
    if (arch.controllers != 0) {
        const std::string why = shared_control_difference(params, arch, n);
        if (!why.empty()) throw std::invalid_argument("--rtl controller,scheduler: " + why);
        return;
    }
    if (n > kControlSlots)
        throw std::invalid_argument("--rtl controller,scheduler: " + std::to_string(n) +
                                    " robots; the RTL scheduler holds at most " + std::to_string(kControlSlots) +
                                    " (rtl/variants.cmake NMax)");
}

RtlWaveforms::RtlWaveforms(const std::string& path) {
    const std::string ext = ".fst";
    if (path.size() <= ext.size() || path.compare(path.size() - ext.size(), ext.size(), ext) != 0)
        throw std::invalid_argument("--trace-rtl " + path +
                                    ": expected FILE.fst (the models are built with FST tracing; gtkwave's fst2vcd "
                                    "converts to VCD)");
    stem_ = path.substr(0, path.size() - ext.size());
    const std::filesystem::path dir = std::filesystem::path(path).parent_path();
    if (!dir.empty() && !std::filesystem::is_directory(dir))
        throw std::invalid_argument("--trace-rtl " + path + ": directory " + dir.string() + " does not exist");
}

std::string RtlWaveforms::file_for(const std::string& instance) {
    files_.push_back(stem_ + "." + instance + ".fst");
    return files_.back();
}

system::UnitFactories rtl_unit_factories(const ImplChoice& choice, std::shared_ptr<RtlWaveforms> waves) {
    system::UnitFactories f;
    auto trace = [waves](RtlUnit& unit) {
        if (waves) unit.trace_to(waves->file_for(unit.name()));
    };
    // The RTL of a unit kind: its micro-architecture's variant; the
    // selector's is its CORDIC cores'.
    auto factory = [trace](axis::Unit unit, const char* name, const sc_core::sc_time& clock,
                           const system::ArchitectureConfig& arch,
                           const golden::ControllerParams& params) -> std::unique_ptr<protocol::UnitTarget> {
        const system::UnitConfig& u =
            unit == axis::Unit::velocity_selector ? arch.cordic : system::unit_config(arch, unit);
        auto rtl = std::make_unique<RtlUnit>(name, clock,
                                             make_pins(unit, u.micro_architecture, params, u.rotations_per_stage, u.cd_stages()));
        trace(*rtl);
        return rtl;
    };
    if (choice.update_unit_rtl) f.update_unit = factory;
    if (choice.collision_unit_rtl) f.collision_unit = factory;
    if (choice.cordic_rtl) f.cordic = factory;
    if (choice.velocity_selector_rtl) f.velocity_selector = factory;
    if (choice.control_rtl)
        f.control = [waves](std::size_t robots, const golden::ControllerParams& params,
                            const system::ArchitectureConfig& arch,
                            protocol::MemoryManager* mm) -> std::unique_ptr<system::ControlPlane> {
            ImplChoice control;
            control.control_rtl = true;
            check_rtl_robots(control, arch, params, robots);
            auto plane = std::make_unique<RtlControlPlane>("scheduler", robots, params, arch, mm,
                                                           make_control_pins(params, arch, robots));
            if (waves) plane->open_trace(waves->file_for(plane->name()));
            return plane;
        };
    return f;
}

}  // namespace mrca::rtl
