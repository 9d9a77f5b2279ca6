#include "rtl/bridge/rtl_swap.hpp"

#include <memory>
#include <sstream>

#include "rtl/bridge/axis_pins.hpp"
#include "rtl/bridge/rtl_unit.hpp"

namespace mrca::rtl {

namespace {

const char* const kNames[] = {"um", "cd", "cordic", "vs", "controller", "scheduler"};

}  // namespace

ImplChoice parse_rtl_list(const std::string& list) {
    ImplChoice c;
    std::vector<std::string> missing;
    std::stringstream ss(list);
    std::string item;
    bool any = false;
    while (std::getline(ss, item, ',')) {
        if (item.empty()) continue;
        any = true;
        if (item == "um") c.update_unit_rtl = true;
        else if (item == "cd") c.collision_unit_rtl = true;
        else if (item == "all") {
            c.update_unit_rtl = c.collision_unit_rtl = true;
            for (const char* n : kNames)
                if (std::string(n) != "um" && std::string(n) != "cd") missing.push_back(n);
        } else {
            bool known = false;
            for (const char* n : kNames) known = known || item == n;
            if (!known)
                throw std::invalid_argument("--rtl " + item +
                                            ": unknown block (um, cd, cordic, vs, controller, scheduler, all)");
            missing.push_back(item);
        }
    }
    if (!any) throw std::invalid_argument("--rtl: empty list (um, cd, cordic, vs, controller, scheduler, all)");
    if (!missing.empty()) {
        std::string m;
        for (const std::string& s : missing) {
            if (m.find(s) != std::string::npos) continue;
            m += (m.empty() ? "" : ",") + s;
        }
        throw std::invalid_argument("--rtl " + m + ": no RTL twin in this build yet (um, cd)");
    }
    return c;
}

namespace {

void check_unit(const char* opt, const char* block, RtlBlock rtl_block, const system::UnitConfig& u,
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
        (void)make_pins(rtl_block, u.micro_architecture, p);
    } catch (const std::invalid_argument& e) {
        throw std::invalid_argument(std::string("--rtl ") + opt + ": " + e.what());
    }
}

}  // namespace

void check_rtl_supported(const ImplChoice& choice, const system::ArchitectureConfig& arch,
                         const golden::ControllerParams& params) {
    if (choice.update_unit_rtl) check_unit("um", "update_unit", RtlBlock::update_unit, arch.update_unit, arch, params);
    if (choice.collision_unit_rtl)
        check_unit("cd", "collision_unit", RtlBlock::collision_unit, arch.collision_unit, arch, params);
}

system::UnitFactories rtl_unit_factories(const ImplChoice& choice) {
    system::UnitFactories f;
    auto factory = [](system::PoolBlock block, const char* name, const sc_core::sc_time& clock,
                      const system::UnitConfig& u, const golden::ControllerParams& params) {
        const RtlBlock b = block == system::PoolBlock::update_unit ? RtlBlock::update_unit : RtlBlock::collision_unit;
        auto unit = std::make_unique<RtlUnit>(name, clock, make_pins(b, u.micro_architecture, params));
        const std::string impl = "rtl (" + unit->pins().variant() + ")";
        return system::make_pool_unit(std::move(unit), impl, [](const RtlUnit& r) { return r.stats().unit; });
    };
    if (choice.update_unit_rtl) f.update_unit = factory;
    if (choice.collision_unit_rtl) f.collision_unit = factory;
    return f;
}

}  // namespace mrca::rtl
