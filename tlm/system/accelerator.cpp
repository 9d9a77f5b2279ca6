#include "tlm/system/accelerator.hpp"

#include <algorithm>
#include <stdexcept>

#include "tlm/config/json_fields.hpp"
#include "tlm/system/latency_stats.hpp"

namespace mrca::system {

using protocol::RoundRobinArbiter;
using protocol::UnitTiming;
using sc_core::sc_time;

namespace {

template <class U>
struct Pool {
    std::unique_ptr<RoundRobinArbiter> arbiter;
    std::vector<std::unique_ptr<U>> units;
};

struct CordicPool {
    std::unique_ptr<RoundRobinArbiter> translate, rotate;
    std::vector<std::unique_ptr<PoolUnit>> translate_units, rotate_units;  // unit j: both channels
};

// The TLM velocity selector as a pool unit.
class TlmSelector final : public SelectorUnit {
  public:
    explicit TlmSelector(std::unique_ptr<blocks::VelocitySelector> u) : u_(std::move(u)) {}
    const char* name() const override { return u_->name(); }
    tlm::tlm_target_socket<>& socket() override { return u_->socket; }
    protocol::UnitStats stats() const override {
        protocol::UnitStats s;
        s.accepted = u_->accepted();
        s.completed = u_->completed();
        s.busy_cycles = u_->busy_cycles();
        return s;
    }
    void set_observer(protocol::TimedTarget::Observer o) override { u_->set_observer(std::move(o)); }
    std::string impl() const override { return "tlm"; }
    uint64_t cordic_calls() const override { return u_->cordic_calls(); }
    protocol::TimedInitiator* translate_client() override { return &u_->translate; }
    protocol::TimedInitiator* rotate_client() override { return &u_->rotate; }

  private:
    std::unique_ptr<blocks::VelocitySelector> u_;
};

UnitTiming timing_of(const UnitConfig& u, const sc_time& clock) { return UnitTiming{clock, u.latency, u.ii}; }

std::string pool_name(const char* kind, Mapping m, std::size_t pool) {
    return m == Mapping::shared ? std::string(kind) + "_shared" : "r" + std::to_string(pool) + "_" + kind;
}

// The arbiter client that robot i's controller uses in a pool of mapping m.
std::size_t pool_of(Mapping m, std::size_t i) { return m == Mapping::shared ? 0 : i; }
std::size_t client_of(Mapping m, std::size_t i) { return m == Mapping::shared ? i : 0; }

}  // namespace

struct Accelerator::Pools {
    std::vector<Pool<PoolUnit>> um;
    std::vector<Pool<PoolUnit>> cd;
    std::vector<Pool<SelectorUnit>> vs;
    std::vector<CordicPool> cordic;
};

Accelerator::Accelerator(const sc_core::sc_module_name& name, std::size_t robots,
                         const golden::ControllerParams& params, const ArchitectureConfig& arch, TraceRecorder* trace,
                         const UnitFactories& units)
    : sc_module(name),
      params_(params),
      arch_(arch),
      clock_(arch.clock_ns, sc_core::SC_NS),
      trace_(trace),
      factories_(units),
      robots_(robots) {
    if (robots == 0) throw std::invalid_argument("an accelerator needs at least one robot");
    check_architecture(arch_);
    params_.normalise();
    control_ = factories_.control ? factories_.control(robots, params_, arch_, &mm_)
                                  : make_tlm_control_plane(robots, params_, arch_, &mm_);
    build_pools();
    Pools* pools = pools_.get();
    control_->set_selector_cordic_calls([pools] {
        uint64_t n = 0;
        for (const auto& p : pools->vs)
            for (const auto& u : p.units) n += u->cordic_calls();
        return n;
    });
}

Accelerator::~Accelerator() = default;

void Accelerator::build_pools() {
    pools_ = std::make_unique<Pools>();
    Pools& P = *pools_;
    const std::size_t n = robots_;
    ControlPlane& control = *control_;

    // One trace event per transaction: pid = block kind, tid = unit instance.
    auto observe = [this](auto& t, const char* kind) {
        if (trace_ == nullptr) return;
        TraceRecorder* tr = trace_;
        const std::string instance = t.name();
        const std::string k = kind;
        t.set_observer([tr, instance, k](const protocol::TransactionTiming& x) {
            tr->record(k, instance, k, x.accept.value(), (x.ready - x.accept).value(), x.tuser);
        });
    };

    // Update and collision units: clients are the controllers.
    auto build = [&](auto& pools, const UnitConfig& u, const char* kind, auto make_unit, ControlChannel channel) {
        const std::size_t npools = u.mapping == Mapping::shared ? 1 : n;
        const std::size_t clients = u.mapping == Mapping::shared ? n : 1;
        const std::size_t k = u.units(static_cast<unsigned>(n));
        pools.resize(npools);
        for (std::size_t p = 0; p < npools; ++p) {
            const std::string base = pool_name(kind, u.mapping, p);
            pools[p].arbiter = std::make_unique<RoundRobinArbiter>((base + "_arbiter").c_str(), clients, k);
            pools[p].arbiter->set_contested(u.mapping == Mapping::shared);  // several controllers
            for (std::size_t j = 0; j < k; ++j) {
                pools[p].units.push_back(make_unit((base + std::to_string(j)).c_str()));
                pools[p].arbiter->unit_socket(j).bind(pools[p].units.back()->socket());
                observe(*pools[p].units.back(), kind);
            }
        }
        for (std::size_t i = 0; i < n; ++i)
            control.port(i, channel).bind(pools[pool_of(u.mapping, i)].arbiter->client_socket(client_of(u.mapping, i)));
    };
    observe(control.target(), "scheduler");
    build(P.um, arch_.update_unit, "update_unit",
          [&](const char* nm) -> std::unique_ptr<PoolUnit> {
              if (factories_.update_unit) return factories_.update_unit(PoolBlock::update_unit, nm, clock_, arch_.update_unit, params_);
              return make_pool_unit(std::make_unique<blocks::UpdateUnit>(nm, timing_of(arch_.update_unit, clock_), params_.um),
                                    "tlm", [](const blocks::UpdateUnit& t) { return t.stats(); });
          },
          ControlChannel::um);
    build(P.cd, arch_.collision_unit, "collision_unit",
          [&](const char* nm) -> std::unique_ptr<PoolUnit> {
              if (factories_.collision_unit)
                  return factories_.collision_unit(PoolBlock::collision_unit, nm, clock_, arch_.collision_unit, params_);
              return make_pool_unit(std::make_unique<blocks::CollisionUnit>(nm, timing_of(arch_.collision_unit, clock_), params_.cd),
                                    "tlm", [](const blocks::CollisionUnit& t) { return t.stats(); });
          },
          ControlChannel::cd);

    // Velocity selectors: clients are the controllers; they are CORDIC clients themselves.
    {
        const UnitConfig& u = arch_.velocity_selector;
        const std::size_t npools = u.mapping == Mapping::shared ? 1 : n;
        const std::size_t clients = u.mapping == Mapping::shared ? n : 1;
        const std::size_t k = u.units(static_cast<unsigned>(n));
        P.vs.resize(npools);
        for (std::size_t p = 0; p < npools; ++p) {
            const std::string base = pool_name("velocity_selector", u.mapping, p);
            P.vs[p].arbiter = std::make_unique<RoundRobinArbiter>((base + "_arbiter").c_str(), clients, k);
            P.vs[p].arbiter->set_contested(u.mapping == Mapping::shared);
            for (std::size_t j = 0; j < k; ++j) {
                const std::string nm = base + std::to_string(j);
                if (factories_.velocity_selector)
                    P.vs[p].units.push_back(factories_.velocity_selector(nm.c_str(), clock_, u, arch_.cordic, params_));
                else
                    P.vs[p].units.push_back(std::make_unique<TlmSelector>(std::make_unique<blocks::VelocitySelector>(
                        nm.c_str(), timing_of(u, clock_), params_.vs, &mm_)));
                P.vs[p].arbiter->unit_socket(j).bind(P.vs[p].units.back()->socket());
                observe(*P.vs[p].units.back(), "velocity_selector");
            }
        }
        for (std::size_t i = 0; i < n; ++i)
            control.port(i, ControlChannel::vs).bind(P.vs[pool_of(u.mapping, i)].arbiter->client_socket(client_of(u.mapping, i)));
    }

    // CORDIC: clients are the controllers' path planners and, with a
    // per_robot CORDIC, the robot's selectors. A shared CORDIC pool serves
    // the path planners only: each TLM selector then gets a translate and a
    // rotate unit of its own (a pool of one unit and one client), as the RTL
    // selector holds its own two cores (rtl/src/velocity_selector.v, the
    // thesis' two IPs) and rtl/src/accelerator.v's CORDIC pools have the
    // controllers as their only clients (docs/rtl_control.md "Shared pools").
    // With a per_robot CORDIC a robot's controller and selector never use it
    // at once (the controller waits for the selection), so borrowing the
    // robot's units times the same as owning them.
    {
        const UnitConfig& u = arch_.cordic;
        const bool shared = u.mapping == Mapping::shared;
        auto make_pool = [&](const std::string& base, const std::vector<tlm::tlm_initiator_socket<>*>& tr,
                             const std::vector<tlm::tlm_initiator_socket<>*>& rot, std::size_t k, bool contested) {
            P.cordic.emplace_back();
            CordicPool& cp = P.cordic.back();
            cp.translate = std::make_unique<RoundRobinArbiter>((base + "_translate_arbiter").c_str(), tr.size(), k);
            cp.rotate = std::make_unique<RoundRobinArbiter>((base + "_rotate_arbiter").c_str(), rot.size(), k);
            cp.translate->set_contested(contested);
            cp.rotate->set_contested(contested);
            for (std::size_t j = 0; j < k; ++j) {
                const std::string nm = base + std::to_string(j);
                for (bool rotate : {false, true}) {
                    const PoolBlock b = rotate ? PoolBlock::cordic_rotate : PoolBlock::cordic_translate;
                    const std::string channel = nm + (rotate ? "_rotate" : "_translate");
                    (rotate ? cp.rotate_units : cp.translate_units)
                        .push_back(factories_.cordic
                                       ? factories_.cordic(b, channel.c_str(), clock_, u, params_)
                                       : make_pool_unit(blocks::make_cordic_channel(channel.c_str(), rotate,
                                                                                    timing_of(u, clock_), params_.cordic),
                                                        "tlm", [](const protocol::TimedTarget& t) { return t.stats(); }));
                }
                cp.translate->unit_socket(j).bind(cp.translate_units.back()->socket());
                cp.rotate->unit_socket(j).bind(cp.rotate_units.back()->socket());
                observe(*cp.translate_units.back(), "cordic");
                observe(*cp.rotate_units.back(), "cordic");
            }
            for (std::size_t c = 0; c < tr.size(); ++c) {
                tr[c]->bind(cp.translate->client_socket(c));
                rot[c]->bind(cp.rotate->client_socket(c));
            }
        };
        const std::size_t npools = shared ? 1 : n;
        const std::size_t k = u.units(static_cast<unsigned>(n));
        P.cordic.reserve(npools + (shared ? n : 0));
        for (std::size_t p = 0; p < npools; ++p) {
            // Clients: the controller(s) first, then (per_robot) the selectors of this pool.
            std::vector<tlm::tlm_initiator_socket<>*> tr, rot;
            for (std::size_t i = 0; i < n; ++i) {
                if (!shared && i != p) continue;
                tr.push_back(&control.port(i, ControlChannel::translate));
                rot.push_back(&control.port(i, ControlChannel::rotate));
            }
            if (!shared) {
                for (auto& sel : P.vs[p].units) {
                    if (sel->translate_client() == nullptr) continue;  // the RTL selector: own cores
                    tr.push_back(&sel->translate_client()->socket);
                    rot.push_back(&sel->rotate_client()->socket);
                }
            }
            make_pool(pool_name("cordic", u.mapping, p), tr, rot, k, shared);
        }
        if (shared) {
            for (std::size_t q = 0; q < P.vs.size(); ++q) {
                for (std::size_t j = 0; j < P.vs[q].units.size(); ++j) {
                    auto& sel = P.vs[q].units[j];
                    if (sel->translate_client() == nullptr) continue;  // the RTL selector: own cores
                    make_pool(pool_name("velocity_selector", arch_.velocity_selector.mapping, q) + std::to_string(j) +
                                  "_cordic",
                              {&sel->translate_client()->socket}, {&sel->rotate_client()->socket}, 1, false);
                }
            }
        }
    }
}

std::string Accelerator::impl(PoolBlock block) const {
    switch (block) {
        case PoolBlock::update_unit:
        case PoolBlock::collision_unit:
            for (const auto& p : block == PoolBlock::update_unit ? pools_->um : pools_->cd)
                for (const auto& u : p.units) return u->impl();
            break;
        case PoolBlock::cordic_translate:
        case PoolBlock::cordic_rotate:
            for (const auto& p : pools_->cordic)
                for (const auto& u : block == PoolBlock::cordic_translate ? p.translate_units : p.rotate_units)
                    return u->impl();
            break;
        case PoolBlock::velocity_selector:
            for (const auto& p : pools_->vs)
                for (const auto& u : p.units) return u->impl();
            break;
    }
    return "tlm";
}

nlohmann::ordered_json Accelerator::impl_summary() const {
    auto kind = [this](PoolBlock b) { return impl(b).rfind("rtl", 0) == 0 ? "rtl" : "tlm"; };
    return {{"update_unit", kind(PoolBlock::update_unit)},
            {"collision_unit", kind(PoolBlock::collision_unit)},
            {"cordic", kind(PoolBlock::cordic_translate)},
            {"velocity_selector", kind(PoolBlock::velocity_selector)},
            {"robot_controller", control_->impl().rfind("rtl", 0) == 0 ? "rtl" : "tlm"},
            {"scheduler", control_->impl().rfind("rtl", 0) == 0 ? "rtl" : "tlm"}};
}

nlohmann::ordered_json Accelerator::report() const {
    using nlohmann::ordered_json;
    const double now_cycles = sc_core::sc_time_stamp() / clock_;
    // Busy share of the time the accelerator was working on steps (between
    // steps it idles by design, so the share of all elapsed time says little).
    double step_cycles = 0;
    for (const StepRecord& r : control_->steps()) step_cycles += static_cast<double>(r.latency_cycles);
    auto in_steps = [step_cycles](uint64_t busy) { return step_cycles > 0 ? static_cast<double>(busy) / step_cycles : 0.0; };
    auto unit_json = [&](const auto& t) {
        const protocol::UnitStats s = t.stats();
        ordered_json j;
        j["instance"] = t.name();
        j["transactions"] = s.accepted;
        j["busy_cycles"] = s.busy_cycles;
        j["idle_cycles"] = static_cast<uint64_t>(std::max(0.0, now_cycles - static_cast<double>(s.busy_cycles)));
        j["utilisation"] = now_cycles > 0 ? static_cast<double>(s.busy_cycles) / now_cycles : 0.0;
        j["utilisation_in_steps"] = in_steps(s.busy_cycles);
        j["unit_wait_cycles"] = static_cast<uint64_t>(s.total_wait / clock_);
        return j;
    };
    auto arbiter_json = [&](const RoundRobinArbiter& a) {
        ordered_json j;
        j["arbiter"] = a.name();
        uint64_t total = 0, max = 0;
        for (std::size_t c = 0; c < a.clients(); ++c) {
            const protocol::ClientStats& s = a.client_stats(c);
            total += static_cast<uint64_t>(s.total_arbitration_wait / clock_);
            max = std::max(max, static_cast<uint64_t>(s.max_arbitration_wait / clock_));
        }
        j["clients"] = a.clients();
        j["arbitration_wait_cycles"] = total;
        j["max_arbitration_wait_cycles"] = max;
        return j;
    };
    ordered_json units = ordered_json::array(), arbiters = ordered_json::array();
    for (const auto& p : pools_->um) {
        arbiters.push_back(arbiter_json(*p.arbiter));
        for (const auto& u : p.units) units.push_back(unit_json(*u));
    }
    for (const auto& p : pools_->cd) {
        arbiters.push_back(arbiter_json(*p.arbiter));
        for (const auto& u : p.units) units.push_back(unit_json(*u));
    }
    for (const auto& p : pools_->vs) {
        arbiters.push_back(arbiter_json(*p.arbiter));
        for (const auto& u : p.units) {
            // A selector's wait for its CORDIC is inside its own time: no unit wait.
            ordered_json j = unit_json(*u);
            j.erase("unit_wait_cycles");
            units.push_back(j);
        }
    }
    for (const auto& p : pools_->cordic) {
        arbiters.push_back(arbiter_json(*p.translate));
        arbiters.push_back(arbiter_json(*p.rotate));
        for (std::size_t j = 0; j < p.translate_units.size(); ++j) {
            units.push_back(unit_json(*p.translate_units[j]));
            units.push_back(unit_json(*p.rotate_units[j]));
        }
    }
    std::vector<uint64_t> latencies;
    for (const StepRecord& r : control_->steps())
        if (r.completed) latencies.push_back(r.latency_cycles);
    const LatencySummary l = summarise(latencies);
    const double ns = arch_.clock_ns;
    ordered_json j;
    j["architecture"] = arch_.name;
    j["robots"] = robots_;
    j["clock_ns"] = ns;
    j["steps"] = control_->steps().size();
    j["watchdog_trips"] = control_->watchdog_trips();
    golden::StepCounters total;
    for (const StepRecord& r : control_->steps()) {
        total.iterations += r.counters.iterations;
        total.fallbacks += r.counters.fallbacks;
        total.overflows += r.counters.overflows;
        total.avoided += r.counters.avoided;
    }
    j["selector_iterations"] = total.iterations;
    j["fallbacks"] = total.fallbacks;
    j["overflows"] = total.overflows;
    j["avoided"] = total.avoided;
    j["latency_cycles"] = {{"min", l.min}, {"p50", l.p50}, {"p99", l.p99}, {"max", l.max}, {"mean", l.mean}};
    j["latency_ns"] = {{"min", l.min * ns}, {"p50", l.p50 * ns}, {"p99", l.p99 * ns}, {"max", l.max * ns}};
    j["units"] = units;
    j["arbiters"] = arbiters;
    return j;
}

}  // namespace mrca::system
