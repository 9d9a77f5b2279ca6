// scheduler adapter: the Verilated rtl/src/scheduler.v variants (one per
// policy, NMax 8, each policy's default parameters, rvo with neighbour
// selection and rvo with make way; rtl/variants.cmake lists them) behind ControlPins.
// Robot r's channels are byte-aligned slices of flattened ports: its TDATA
// at byte r * W/8, its TVALID/TREADY/TLAST at bit r, its TUSER at bits
// [16r +: 16] (control_port_bits.hpp). No SystemC here. With shared
// controllers the pins are scheduler_shared_pins.cpp's.
#include <cstring>
#include <stdexcept>
#include <type_traits>

#include "mrca_rtl_variants_scheduler.hpp"
#include "rtl/bridge/control_pins.hpp"
#include "rtl/bridge/control_port_bits.hpp"
#include "tlm/golden/velocity_selector.hpp"

namespace mrca::rtl {

namespace {

using detail::bit_of;
using detail::byte_of;
using detail::set_byte;

constexpr std::size_t kStateBytes = 18, kCommandBytes = 10;

template <class Model>
class SchedulerPins final : public detail::ControlPinsOver<Model> {
  public:
    using detail::ControlPinsOver<Model>::ControlPinsOver;
    using detail::ControlPinsOver<Model>::model;

    std::size_t slots() const override { return kControlSlots; }
    std::size_t channel_slots(std::size_t n) const override { return n; }

    void set_step(bool tvalid, const uint8_t* states, std::size_t n, uint64_t) override {
        Model& m = model();
        m.s_axis_step_tvalid = tvalid ? 1 : 0;
        m.s_axis_step_tlast = 1;
        m.s_axis_step_tuser = static_cast<uint16_t>(n);
        for (std::size_t k = 0; k < kControlSlots * kStateBytes; ++k)
            set_byte(m.s_axis_step_tdata, k, tvalid && k < n * kStateBytes ? states[k] : 0);
    }
    bool step_ready() override {
        model().eval();
        return model().s_axis_step_tready != 0;
    }
    bool commands_valid() const override { return model().m_axis_commands_tvalid != 0; }
    // One beat with every robot's command; its handshake at edge_ps.
    void take_commands(uint8_t* commands, std::size_t n, uint16_t& overflows, uint64_t edge_ps, uint64_t) override {
        Model& m = model();
        for (std::size_t k = 0; k < n * kCommandBytes; ++k) commands[k] = byte_of(m.m_axis_commands_tdata, k);
        overflows = static_cast<uint16_t>(m.m_axis_commands_tuser);
        m.m_axis_commands_tready = 1;
        this->tick(edge_ps);
        m.m_axis_commands_tready = 0;
    }
};

// A run's choice among the Verilated schedulers: the policy, the neighbour
// selection and make way, as the scheduler's parameters spell them.
struct SchedulerKey {
    int rvo, select, k, radius, none, make_way;
    explicit SchedulerKey(const golden::ControllerParams& p)
        : rvo(p.policy == golden::Policy::rvo ? 1 : 0),
          select(golden::selects_all(p.nbr) ? 0 : 1),
          k(select ? p.nbr.max_neighbours : 8),
          radius(select && p.nbr.limit_radius ? p.nbr.radius.raw() : 0),
          none(select && p.nbr.limit_radius ? 0 : 1),
          make_way(rvo && p.make_way.enabled ? 1 : 0) {}  // thesis ignores it, as golden does
    bool is(int policy, int nbr_select, int nbr_k, int nbr_radius, int nbr_none, int mw) const {
        return rvo == policy && select == nbr_select && k == nbr_k && radius == nbr_radius && none == nbr_none &&
               make_way == mw;
    }
};

bool built(const SchedulerKey& key) {
#define MRCA_BUILT(Model, Root, params, Policy, NbrSelect, NbrK, NbrRadius, NbrNone, MakeWay) \
    if (key.is(Policy, NbrSelect, NbrK, NbrRadius, NbrNone, MakeWay)) return true;
    MRCA_RTL_VARIANTS_scheduler(MRCA_BUILT)
#undef MRCA_BUILT
    return false;
}

}  // namespace

std::string control_params_difference(const golden::ControllerParams& given, const system::ArchitectureConfig& arch) {
    golden::ControllerParams p = given;
    p.normalise();
    const golden::ControllerParams d = golden::default_params(p.policy);
    auto differs = [](const char* field, long have, long built) {
        return std::string(field) + " " + std::to_string(have) + " (the RTL scheduler is verilated with " +
               std::to_string(built) + ")";
    };
    if (p.t != d.t) return differs("t", p.t, d.t);
    if (p.r2.raw() != d.r2.raw()) return differs("r2", p.r2.raw(), d.r2.raw());
    if (p.r2_reached.raw() != d.r2_reached.raw())
        return differs("r2_reached", p.r2_reached.raw(), d.r2_reached.raw());
    if (p.near_r2.raw() != d.near_r2.raw()) return differs("near_r2", p.near_r2.raw(), d.near_r2.raw());
    if (p.policy == golden::Policy::rvo && p.r2_levels != d.r2_levels)
        return "r2_levels (the RTL scheduler is verilated with the default ones)";
    if (p.free_steps_k != d.free_steps_k) return differs("free_steps_k", p.free_steps_k, d.free_steps_k);
    if (p.max_iterations != d.max_iterations) return differs("max_iterations", p.max_iterations, d.max_iterations);
    if (p.candidates_per_batch != 1) return differs("candidates_per_batch", p.candidates_per_batch, 1);
    if (p.right_hand_rule != d.right_hand_rule) return differs("right_hand_rule", p.right_hand_rule, d.right_hand_rule);
    if (p.target_tolerance.raw() != d.target_tolerance.raw())
        return differs("target_tolerance", p.target_tolerance.raw(), d.target_tolerance.raw());
    if (p.planner.v_max.raw() != d.planner.v_max.raw()) return differs("v_max", p.planner.v_max.raw(), d.planner.v_max.raw());
    if (p.planner.gain_q8_8 != d.planner.gain_q8_8) return differs("gain_q8_8", p.planner.gain_q8_8, d.planner.gain_q8_8);
    if (p.planner.bias.raw() != d.planner.bias.raw()) return differs("bias", p.planner.bias.raw(), d.planner.bias.raw());
    if (p.policy == golden::Policy::rvo) {  // the detour (thesis has none)
        if (p.wait_steps != d.wait_steps) return differs("wait_steps", p.wait_steps, d.wait_steps);
        if (p.detour_steps != d.detour_steps) return differs("detour_steps", p.detour_steps, d.detour_steps);
        if (p.planner.detour_bias.raw() != d.planner.detour_bias.raw())
            return differs("detour_bias", p.planner.detour_bias.raw(), d.planner.detour_bias.raw());
        if (p.make_way.enabled) {  // the variants with MakeWay = 1 take its defaults
            const golden::MakeWayParams& mw = d.make_way;
            if (p.make_way.reach_r2.raw() != mw.reach_r2.raw())
                return differs("make_way.reach_r2", p.make_way.reach_r2.raw(), mw.reach_r2.raw());
            if (p.make_way.line_r2.raw() != mw.line_r2.raw())
                return differs("make_way.line_r2", p.make_way.line_r2.raw(), mw.line_r2.raw());
            if (p.make_way.offset.raw() != mw.offset.raw())
                return differs("make_way.offset", p.make_way.offset.raw(), mw.offset.raw());
        }
    }
    if (golden::rvo_candidate_rom(p.vs.rvo).size() != golden::rvo_candidate_rom(d.vs.rvo).size())
        return "the rvo candidate table (the RTL scheduler is verilated with the default one)";
    const SchedulerKey key(p);
    if (arch.controllers == 0 && (key.select || key.make_way) && !built(key))
        return (key.select ? "neighbour selection max_neighbours " + std::to_string(key.k) + ", neighbour_radius " +
                                 (key.none ? std::string("none") : std::to_string(key.radius)) + " with policy " +
                                 (key.rvo ? "rvo" : "thesis")
                           : std::string("policy rvo")) +
               (key.make_way ? " with make_way" : "") + ": no Verilated scheduler has it (built: " +
               MRCA_RTL_VARIANTS_scheduler_BUILT + ")";
    return {};
}

std::unique_ptr<ControlPins> make_control_pins(const golden::ControllerParams& p,
                                               const system::ArchitectureConfig& arch, std::size_t n) {
    const std::string why = control_params_difference(p, arch);
    if (!why.empty()) throw std::invalid_argument(why);
    if (arch.controllers != 0) return make_shared_control_pins(p, arch, n);
    const SchedulerKey key(p);
#define MRCA_PICK(Model, Root, params, Policy, NbrSelect, NbrK, NbrRadius, NbrNone, MakeWay) \
    if (key.is(Policy, NbrSelect, NbrK, NbrRadius, NbrNone, MakeWay))                        \
        return std::make_unique<SchedulerPins<Model>>(std::string(#Model).substr(1));
    MRCA_RTL_VARIANTS_scheduler(MRCA_PICK)
#undef MRCA_PICK
    throw std::invalid_argument("scheduler RTL: no Verilated model for this policy (built: " MRCA_RTL_VARIANTS_scheduler_BUILT ")");
}

}  // namespace mrca::rtl
