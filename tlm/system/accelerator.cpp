#include "tlm/system/accelerator.hpp"

#include <algorithm>
#include <stdexcept>

#include "tlm/protocol/timed_initiator.hpp"


namespace mrca::system {

using protocol::RoundRobinArbiter;
using protocol::UnitTiming;
using sc_core::sc_time;

namespace {

UnitTiming timing_of(const UnitConfig& u, const sc_time& clock) { return UnitTiming{clock, u.latency, u.ii}; }

// A private pool is robot p's ("r"), or shared controller p's ("c").
std::string pool_name(const char* kind, Mapping m, std::size_t pool, bool shared_controllers) {
    if (m == Mapping::shared) return std::string(kind) + "_shared";
    return (shared_controllers ? "c" : "r") + std::to_string(pool) + "_" + kind;
}

}  // namespace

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
    control_->set_selector_cordic_calls([this] {
        uint64_t n = 0;
        for (const UnitPool& p : pools_)
            for (const PoolChannel& c : p.channels)
                if (c.unit == axis::Unit::velocity_selector)
                    for (const auto& u : c.units) n += u->inner_operations();
        return n;
    });
}

Accelerator::~Accelerator() = default;

std::unique_ptr<protocol::UnitTarget> Accelerator::make_unit(axis::Unit unit, const char* name) {
    const UnitFactory* factory = nullptr;
    switch (unit) {
        case axis::Unit::update_unit: factory = &factories_.update_unit; break;
        case axis::Unit::collision_unit: factory = &factories_.collision_unit; break;
        case axis::Unit::cordic_translate:
        case axis::Unit::cordic_rotate: factory = &factories_.cordic; break;
        case axis::Unit::velocity_selector: factory = &factories_.velocity_selector; break;
        case axis::Unit::neighbour_select:
            throw std::invalid_argument("neighbour_select is not a unit of the accelerator");
    }
    if (*factory) return (*factory)(unit, name, clock_, arch_, params_);
    const UnitTiming timing = timing_of(unit_config(arch_, unit), clock_);
    switch (unit) {
        case axis::Unit::update_unit: return std::make_unique<blocks::UpdateUnit>(name, timing, params_.um);
        case axis::Unit::collision_unit: return std::make_unique<blocks::CollisionUnit>(name, timing, params_.cd);
        case axis::Unit::cordic_translate:
        case axis::Unit::cordic_rotate:
            return blocks::make_cordic_channel(name, unit == axis::Unit::cordic_rotate, timing, params_.cordic);
        case axis::Unit::velocity_selector:
        case axis::Unit::neighbour_select: break;  // refused above
    }
    return std::make_unique<blocks::VelocitySelector>(name, timing, params_.vs, &mm_);
}

UnitPool& Accelerator::add_pool(const char* kind, const std::string& base, std::vector<ChannelSpec> channels,
                                std::size_t k, bool contested) {
    pools_.push_back(UnitPool{kind, {}});
    UnitPool& pool = pools_.back();
    for (const ChannelSpec& c : channels) {
        pool.channels.push_back(PoolChannel{c.unit, nullptr, {}, nullptr});
        PoolChannel& ch = pool.channels.back();
        ch.arbiter = std::make_unique<RoundRobinArbiter>((base + c.suffix + "_arbiter").c_str(), c.clients.size(), k);
        ch.arbiter->set_contested(contested);
    }
    // One trace event per transaction: pid = block kind, tid = unit instance.
    auto observe = [this, kind](protocol::UnitTarget& t) {
        if (trace_ == nullptr) return;
        TraceRecorder* tr = trace_;
        TraceRecorder::Track* track = tr->track(kind, t.name());
        t.set_observer([tr, track](const protocol::TransactionTiming& x) {
            tr->record(*track, x.accept.value(), (x.ready - x.accept).value(), x.tuser);
        });
    };
    for (std::size_t j = 0; j < k; ++j) {
        for (std::size_t c = 0; c < channels.size(); ++c) {
            PoolChannel& ch = pool.channels[c];
            ch.units.push_back(make_unit(ch.unit, (base + std::to_string(j) + channels[c].suffix).c_str()));
            ch.arbiter->unit_socket(j).bind(ch.units.back()->socket);
        }
        for (PoolChannel& ch : pool.channels) observe(*ch.units.back());
    }
    for (std::size_t c = 0; c < channels.size(); ++c) {
        for (std::size_t i = 0; i < channels[c].clients.size(); ++i)
            channels[c].clients[i]->bind(pool.channels[c].arbiter->client_socket(i));
        if (!factories_.beat_level && channels[c].clients.size() == 1)
            try_direct(pool.channels[c], channels[c].clients.front());
    }
    return pool;
}

// A channel whose only client is a TLM initiator that presents a beat per
// clock, and whose units are TLM targets of fixed timing, is timed in closed
// form; anything else (RTL units or controllers, a selector's own CORDIC
// initiators, data-dependent timing) stays beat by beat.
void Accelerator::try_direct(PoolChannel& channel, tlm::tlm_initiator_socket<>* client) {
    auto* initiator = dynamic_cast<protocol::TimedInitiator*>(client->get_parent_object());
    if (initiator == nullptr) return;
    std::vector<protocol::TimedTarget*> units;
    for (const auto& u : channel.units) units.push_back(dynamic_cast<protocol::TimedTarget*>(u.get()));
    if (!protocol::DirectPool::eligible(*channel.arbiter, units)) return;
    auto direct = std::make_unique<protocol::DirectPool>(*channel.arbiter, std::move(units));
    if (initiator->set_direct_pool(direct.get())) channel.direct = std::move(direct);
}

std::size_t Accelerator::direct_channels() const {
    std::size_t n = 0;
    for (const UnitPool& p : pools_)
        for (const PoolChannel& c : p.channels) n += c.direct != nullptr;
    return n;
}

void Accelerator::build_pools() {
    const std::size_t n = robots_;
    ControlPlane& control = *control_;
    const std::size_t nc = control.controllers();  // the pools' clients, one per robot or the shared controllers
    const bool shared_ctrl = arch_.controllers != 0;
    if (trace_ != nullptr) {
        TraceRecorder* tr = trace_;
        TraceRecorder::Track* track = tr->track("scheduler", control.target().name());
        control.target().set_observer([tr, track](const protocol::TransactionTiming& x) {
            tr->record(*track, x.accept.value(), (x.ready - x.accept).value(), x.tuser);
        });
    }
    // The pools of a unit kind whose clients are the controllers: one shared
    // pool with every controller as a client, or one private pool per
    // controller ("per_robot": a shared controller's units serve its robots).
    // Returns the index of the first.
    auto controller_pools = [&](const char* kind, axis::Unit unit, ControlChannel channel) {
        const UnitConfig& u = unit_config(arch_, unit);
        const bool shared = u.mapping == Mapping::shared;
        const std::size_t first = pools_.size();
        for (std::size_t p = 0; p < (shared ? 1 : nc); ++p) {
            std::vector<tlm::tlm_initiator_socket<>*> clients;
            for (std::size_t i = 0; i < nc; ++i)
                if (shared || i == p) clients.push_back(&control.port(i, channel));
            add_pool(kind, pool_name(kind, u.mapping, p, shared_ctrl), {{unit, "", clients}},
                     u.units(static_cast<unsigned>(n)), shared);
        }
        return first;
    };
    controller_pools("update_unit", axis::Unit::update_unit, ControlChannel::um);
    controller_pools("collision_unit", axis::Unit::collision_unit, ControlChannel::cd);
    const std::size_t vs_first = controller_pools("velocity_selector", axis::Unit::velocity_selector, ControlChannel::vs);
    const std::size_t vs_count = pools_.size() - vs_first;

    // CORDIC: clients are the controllers' path planners and, with a
    // per_robot CORDIC, the robot's TLM selectors. A shared CORDIC pool
    // serves the path planners only: each TLM selector then gets a translate
    // and a rotate unit of its own (a pool of one unit and one client), as
    // the RTL selector holds its own two cores (rtl/src/velocity_selector.v)
    // and rtl/src/accelerator.v's CORDIC pools have the controllers as their
    // only clients (docs/rtl_accelerator.md "Shared pools"). With a per_robot
    // CORDIC a robot's controller and selector never use it at once (the
    // controller waits for the selection), so borrowing the robot's units
    // times the same as owning them. The RTL selector has no CORDIC clients.
    auto tlm_selector = [this](std::size_t pool, std::size_t j) {
        return dynamic_cast<blocks::VelocitySelector*>(pools_[pool].channels[0].units[j].get());
    };
    const UnitConfig& u = arch_.cordic;
    const bool shared = u.mapping == Mapping::shared;
    for (std::size_t p = 0; p < (shared ? 1 : nc); ++p) {
        // The controller(s) first, then (per_robot) the selectors of this controller.
        std::vector<tlm::tlm_initiator_socket<>*> tr, rot;
        for (std::size_t i = 0; i < nc; ++i) {
            if (!shared && i != p) continue;
            tr.push_back(&control.port(i, ControlChannel::translate));
            rot.push_back(&control.port(i, ControlChannel::rotate));
        }
        if (!shared) {
            for (std::size_t j = 0; j < pools_[vs_first + p].channels[0].units.size(); ++j) {
                if (blocks::VelocitySelector* sel = tlm_selector(vs_first + p, j)) {
                    tr.push_back(&sel->translate.socket);
                    rot.push_back(&sel->rotate.socket);
                }
            }
        }
        add_pool("cordic", pool_name("cordic", u.mapping, p, shared_ctrl),
                 {{axis::Unit::cordic_translate, "_translate", tr}, {axis::Unit::cordic_rotate, "_rotate", rot}},
                 u.units(static_cast<unsigned>(n)), shared);
    }
    if (shared) {
        for (std::size_t q = 0; q < vs_count; ++q) {
            for (std::size_t j = 0; j < pools_[vs_first + q].channels[0].units.size(); ++j) {
                blocks::VelocitySelector* sel = tlm_selector(vs_first + q, j);
                if (sel == nullptr) continue;
                add_pool("cordic",
                         pool_name("velocity_selector", arch_.velocity_selector.mapping, q, shared_ctrl) +
                             std::to_string(j) +
                             "_cordic",
                         {{axis::Unit::cordic_translate, "_translate", {&sel->translate.socket}},
                          {axis::Unit::cordic_rotate, "_rotate", {&sel->rotate.socket}}},
                         1, false);
            }
        }
    }
}

std::string Accelerator::impl(axis::Unit unit) const {
    for (const UnitPool& p : pools_)
        for (const PoolChannel& c : p.channels)
            if (c.unit == unit && !c.units.empty()) return c.units.front()->impl();
    return "tlm";
}

nlohmann::ordered_json Accelerator::impl_summary() const {
    auto kind = [this](axis::Unit u) { return impl(u).rfind("rtl", 0) == 0 ? "rtl" : "tlm"; };
    return {{"update_unit", kind(axis::Unit::update_unit)},
            {"collision_unit", kind(axis::Unit::collision_unit)},
            {"cordic", kind(axis::Unit::cordic_translate)},
            {"velocity_selector", kind(axis::Unit::velocity_selector)},
            {"robot_controller", control_->impl().rfind("rtl", 0) == 0 ? "rtl" : "tlm"},
            {"scheduler", control_->impl().rfind("rtl", 0) == 0 ? "rtl" : "tlm"}};
}

}  // namespace mrca::system
