// scheduler adapter: the Verilated rtl/src/scheduler.v variants (one per
// policy, NMax 8, each policy's default parameters, and rvo with neighbour
// selection; rtl/variants.cmake lists them) behind ControlPins.
// Robot r's channels are byte-aligned slices of flattened ports: its TDATA
// at byte r * W/8, its TVALID/TREADY/TLAST at bit r, its TUSER at bits
// [16r +: 16]. No SystemC here.
#include <cstring>
#include <stdexcept>
#include <type_traits>

#include "mrca_rtl_variants_scheduler.hpp"
#include "rtl/bridge/control_pins.hpp"
#include "rtl/bridge/verilated_pins.hpp"
#include "tlm/golden/velocity_selector.hpp"

namespace mrca::rtl {

namespace {

// Byte k of a port of any Verilator type.
template <std::size_t N>
uint8_t byte_of(const VlWide<N>& w, std::size_t k) {
    return static_cast<uint8_t>(w[k / 4] >> (8 * (k % 4)));
}
template <class T, class = std::enable_if_t<std::is_integral_v<T>>>
uint8_t byte_of(const T& p, std::size_t k) {
    return k < sizeof(T) ? static_cast<uint8_t>(static_cast<uint64_t>(p) >> (8 * k)) : 0;
}
template <std::size_t N>
void set_byte(VlWide<N>& w, std::size_t k, uint8_t b) {
    const unsigned s = 8 * (k % 4);
    w[k / 4] = (w[k / 4] & ~(0xFFu << s)) | (static_cast<uint32_t>(b) << s);
}
template <class T, class = std::enable_if_t<std::is_integral_v<T>>>
void set_byte(T& p, std::size_t k, uint8_t b) {
    const unsigned s = static_cast<unsigned>(8 * k);
    const uint64_t v = (static_cast<uint64_t>(p) & ~(uint64_t{0xFF} << s)) | (uint64_t{b} << s);
    p = static_cast<T>(v);
}
template <class T>
bool bit_of(const T& p, std::size_t r) {
    return (static_cast<uint64_t>(p) >> r) & 1u;
}
template <class T>
void set_bit(T& p, std::size_t r, bool v) {
    const uint64_t m = uint64_t{1} << r;
    p = static_cast<T>(v ? (static_cast<uint64_t>(p) | m) : (static_cast<uint64_t>(p) & ~m));
}

// One channel pair of every robot: request (m_axis_P_*) and result (s_axis_P_*).
#define MRCA_CONTROL_PORT(P, req_bits, res_bits)                                                       \
    case ControlChannel::P:                                                                               \
        return f(m.m_axis_##P##_tvalid, m.m_axis_##P##_tready, m.m_axis_##P##_tdata, m.m_axis_##P##_tuser, \
                 m.m_axis_##P##_tlast, m.s_axis_##P##_tvalid, m.s_axis_##P##_tready, m.s_axis_##P##_tdata, \
                 std::size_t{req_bits / 8}, std::size_t{res_bits / 8});

template <class Model, class F>
auto with_port(Model& m, ControlChannel p, F&& f) {
    switch (p) {
        MRCA_CONTROL_PORT(um, 112, 72)
        MRCA_CONTROL_PORT(cd, 160, 344)
        MRCA_CONTROL_PORT(vs, 80, 40)
        MRCA_CONTROL_PORT(translate, 32, 40)
        MRCA_CONTROL_PORT(rotate, 48, 40)
    }
    throw std::logic_error("unknown control port");
}

constexpr std::size_t kStateBytes = 18, kCommandBytes = 10;

template <class Model>
class SchedulerPins final : public ControlPins {
  public:
    explicit SchedulerPins(std::string variant) : variant_(std::move(variant)), m_(&v_.model()) {
        for (int i = 0; i < 2; ++i) v_.edge();  // reset
        m_->aresetn = 1;
        m_->eval();
    }

    const std::string& variant() const override { return variant_; }
    std::size_t slots() const override { return kControlSlots; }

    void set_step(bool tvalid, const uint8_t* states, std::size_t n) override {
        Model& m = *m_;
        m.s_axis_step_tvalid = tvalid ? 1 : 0;
        m.s_axis_step_tlast = 1;
        m.s_axis_step_tuser = static_cast<uint16_t>(n);
        for (std::size_t k = 0; k < kControlSlots * kStateBytes; ++k)
            set_byte(m.s_axis_step_tdata, k, tvalid && k < n * kStateBytes ? states[k] : 0);
    }
    bool step_ready() override {
        m_->eval();
        return m_->s_axis_step_tready != 0;
    }
    bool commands_valid() const override { return m_->m_axis_commands_tvalid != 0; }
    void read_commands(uint8_t* commands, std::size_t n, uint16_t& overflows) const override {
        for (std::size_t k = 0; k < n * kCommandBytes; ++k) commands[k] = byte_of(m_->m_axis_commands_tdata, k);
        overflows = static_cast<uint16_t>(m_->m_axis_commands_tuser);
    }
    void set_commands_ready(bool tready) override { m_->m_axis_commands_tready = tready ? 1 : 0; }

    std::size_t request_bytes(ControlChannel p) const override {
        return with_port(*m_, p, [](auto&, auto&, auto&, auto&, auto&, auto&, auto&, auto&, std::size_t q,
                                    std::size_t) { return q; });
    }
    std::size_t result_bytes(ControlChannel p) const override {
        return with_port(*m_, p, [](auto&, auto&, auto&, auto&, auto&, auto&, auto&, auto&, std::size_t,
                                    std::size_t s) { return s; });
    }
    bool request_valid(std::size_t r, ControlChannel p) const override {
        return with_port(*m_, p, [r](auto& v, auto&, auto&, auto&, auto&, auto&, auto&, auto&, std::size_t,
                                     std::size_t) { return bit_of(v, r); });
    }
    void read_request(std::size_t r, ControlChannel p, uint8_t* tdata, uint16_t& tuser, bool& tlast) const override {
        with_port(*m_, p, [&](auto&, auto&, auto& d, auto& u, auto& l, auto&, auto&, auto&, std::size_t q,
                              std::size_t) {
            for (std::size_t k = 0; k < q; ++k) tdata[k] = byte_of(d, r * q + k);
            tuser = static_cast<uint16_t>(byte_of(u, 2 * r) | (byte_of(u, 2 * r + 1) << 8));
            tlast = bit_of(l, r);
            return 0;
        });
    }
    void set_request_ready(std::size_t r, ControlChannel p, bool tready) override {
        with_port(*m_, p, [&](auto&, auto& rd, auto&, auto&, auto&, auto&, auto&, auto&, std::size_t, std::size_t) {
            set_bit(rd, r, tready);
            return 0;
        });
    }
    void set_result(std::size_t r, ControlChannel p, bool tvalid, const uint8_t* tdata) override {
        with_port(*m_, p, [&](auto&, auto&, auto&, auto&, auto&, auto& v, auto&, auto& d, std::size_t,
                              std::size_t s) {
            set_bit(v, r, tvalid);
            if (tvalid)
                for (std::size_t k = 0; k < s; ++k) set_byte(d, r * s + k, tdata[k]);
            return 0;
        });
    }
    bool result_ready(std::size_t r, ControlChannel p) override {
        m_->eval();
        return with_port(*m_, p, [r](auto&, auto&, auto&, auto&, auto&, auto&, auto& rd, auto&, std::size_t,
                                     std::size_t) { return bit_of(rd, r); });
    }

    void tick(uint64_t edge_ps) override {
        v_.tick(edge_ps);
        ++cycles_;
    }
    void open_trace(const std::string& path, uint64_t period_ps) override { v_.open_trace(path, period_ps); }
    uint64_t cycles() const override { return cycles_; }

  private:
    std::string variant_;
    detail::VerilatedModel<Model> v_;
    Model* m_;  // v_'s model
    uint64_t cycles_ = 0;
};

// A run's choice among the Verilated schedulers: the policy and the neighbour
// selection, as the scheduler's parameters spell it.
struct SchedulerKey {
    int rvo, select, k, radius, none;
    explicit SchedulerKey(const golden::ControllerParams& p)
        : rvo(p.policy == golden::Policy::rvo ? 1 : 0),
          select(golden::selects_all(p.nbr) ? 0 : 1),
          k(select ? p.nbr.max_neighbours : 8),
          radius(select && p.nbr.limit_radius ? p.nbr.radius.raw() : 0),
          none(select && p.nbr.limit_radius ? 0 : 1) {}
    bool is(int policy, int nbr_select, int nbr_k, int nbr_radius, int nbr_none) const {
        return rvo == policy && select == nbr_select && k == nbr_k && radius == nbr_radius && none == nbr_none;
    }
};

bool built(const SchedulerKey& key) {
#define MRCA_BUILT(Model, Root, params, Policy, NbrSelect, NbrK, NbrRadius, NbrNone) \
    if (key.is(Policy, NbrSelect, NbrK, NbrRadius, NbrNone)) return true;
    MRCA_RTL_VARIANTS_scheduler(MRCA_BUILT)
#undef MRCA_BUILT
    return false;
}

}  // namespace

std::string control_params_difference(const golden::ControllerParams& given) {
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
    if (p.free_steps_k != d.free_steps_k) return differs("free_steps_k", p.free_steps_k, d.free_steps_k);
    if (p.max_iterations != d.max_iterations) return differs("max_iterations", p.max_iterations, d.max_iterations);
    if (p.candidates_per_batch != 1) return differs("candidates_per_batch", p.candidates_per_batch, 1);
    if (p.right_hand_rule != d.right_hand_rule) return differs("right_hand_rule", p.right_hand_rule, d.right_hand_rule);
    if (p.target_tolerance.raw() != d.target_tolerance.raw())
        return differs("target_tolerance", p.target_tolerance.raw(), d.target_tolerance.raw());
    if (p.planner.v_max.raw() != d.planner.v_max.raw()) return differs("v_max", p.planner.v_max.raw(), d.planner.v_max.raw());
    if (p.planner.gain_q8_8 != d.planner.gain_q8_8) return differs("gain_q8_8", p.planner.gain_q8_8, d.planner.gain_q8_8);
    if (p.planner.bias.raw() != d.planner.bias.raw()) return differs("bias", p.planner.bias.raw(), d.planner.bias.raw());
    if (golden::rvo_candidate_rom(p.vs.rvo).size() != golden::rvo_candidate_rom(d.vs.rvo).size())
        return "the rvo candidate table (the RTL scheduler is verilated with the default one)";
    const SchedulerKey key(p);
    if (key.select && !built(key))
        return "neighbour selection max_neighbours " + std::to_string(key.k) + ", neighbour_radius " +
               (key.none ? std::string("none") : std::to_string(key.radius)) + " with policy " +
               (key.rvo ? "rvo" : "thesis") + ": no Verilated scheduler has it (built: " +
               MRCA_RTL_VARIANTS_scheduler_BUILT + ")";
    return {};
}

std::unique_ptr<ControlPins> make_control_pins(const golden::ControllerParams& p) {
    const std::string why = control_params_difference(p);
    if (!why.empty()) throw std::invalid_argument(why);
    const SchedulerKey key(p);
#define MRCA_PICK(Model, Root, params, Policy, NbrSelect, NbrK, NbrRadius, NbrNone) \
    if (key.is(Policy, NbrSelect, NbrK, NbrRadius, NbrNone))                        \
        return std::make_unique<SchedulerPins<Model>>(std::string(#Model).substr(1));
    MRCA_RTL_VARIANTS_scheduler(MRCA_PICK)
#undef MRCA_PICK
    throw std::invalid_argument("scheduler RTL: no Verilated model for this policy (built: " MRCA_RTL_VARIANTS_scheduler_BUILT ")");
}

}  // namespace mrca::rtl
