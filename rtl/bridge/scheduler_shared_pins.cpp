// scheduler_shared adapter: the Verilated rtl/src/scheduler_shared.v
// variants (C controllers sharing up to NMax robots through a state memory;
// rtl/variants.cmake lists them) behind ControlPins. Controller c's channels
// are slices of the flattened ports as robot r's are in scheduler_pins.cpp.
// The step goes in as one beat per robot and the commands come out as one
// beat per robot (docs/rtl_scheduler_shared.md); the load and the drain are
// clocked here, outside the step's latency (docs/bridge.md "The control
// plane"). No SystemC here.
#include <stdexcept>
#include <string>

#include "mrca_rtl_variants_scheduler_shared.hpp"
#include "rtl/bridge/control_pins.hpp"
#include "rtl/bridge/control_port_bits.hpp"

namespace mrca::rtl {

namespace {

using detail::byte_of;
using detail::set_byte;

constexpr std::size_t kStateBytes = 18, kCommandBytes = 10;

template <class Model>
class SharedSchedulerPins final : public detail::ControlPinsOver<Model> {
  public:
    SharedSchedulerPins(std::string variant, std::size_t nmax, std::size_t controllers)
        : detail::ControlPinsOver<Model>(std::move(variant)), nmax_(nmax), controllers_(controllers) {}
    using detail::ControlPinsOver<Model>::model;

    std::size_t slots() const override { return nmax_; }
    std::size_t channel_slots(std::size_t n) const override { return n < controllers_ ? n : controllers_; }

    // Beats 0 .. n-2 are clocked in now, at edges drawn before edge_ps; the
    // last one waits for the plane's edge (A).
    void set_step(bool tvalid, const uint8_t* states, std::size_t n, uint64_t edge_ps) override {
        Model& m = model();
        if (!tvalid) {
            m.s_axis_step_tvalid = 0;
            return;
        }
        m.s_axis_step_tuser = static_cast<uint16_t>(n);
        for (std::size_t r = 0; r < n; ++r) {
            m.s_axis_step_tvalid = 1;
            m.s_axis_step_tlast = r + 1 == n ? 1 : 0;
            for (std::size_t k = 0; k < kStateBytes; ++k) set_byte(m.s_axis_step_tdata, k, states[r * kStateBytes + k]);
            if (r + 1 == n) break;
            m.eval();
            if (m.s_axis_step_tready == 0)
                throw std::logic_error("scheduler_shared: not idle while its step loads");
            this->tick(edge_ps);
        }
    }
    bool step_ready() override {
        model().eval();
        return model().s_axis_step_tready != 0;
    }
    bool commands_valid() const override { return model().m_axis_commands_tvalid != 0; }
    // One beat per robot, in robot order, one edge each.
    void take_commands(uint8_t* commands, std::size_t n, uint16_t& overflows, uint64_t edge_ps,
                       uint64_t period_ps) override {
        Model& m = model();
        m.m_axis_commands_tready = 1;
        for (std::size_t r = 0; r < n; ++r) {
            m.eval();
            if (m.m_axis_commands_tvalid == 0)
                throw std::logic_error("scheduler_shared: the commands stream stopped at robot " + std::to_string(r));
            for (std::size_t k = 0; k < kCommandBytes; ++k)
                commands[r * kCommandBytes + k] = byte_of(m.m_axis_commands_tdata, k);
            if (r == 0) overflows = static_cast<uint16_t>(m.m_axis_commands_tuser);
            const bool last = m.m_axis_commands_tlast != 0;
            if (last != (r + 1 == n))
                throw std::logic_error("scheduler_shared: commands TLAST at robot " + std::to_string(r) + " of " +
                                       std::to_string(n));
            this->tick(edge_ps + r * period_ps);
        }
        m.m_axis_commands_tready = 0;
    }

  private:
    std::size_t nmax_, controllers_;
};

// The shape a run asks for: policy, controllers, read cycles, and the
// neighbour selection as the scheduler's parameters spell it.
struct SharedKey {
    int rvo;
    unsigned controllers, read;
    int select, k, radius, none;
    unsigned lanes, grid;
    int next_free, make_way;
    SharedKey(const golden::ControllerParams& p, const system::ArchitectureConfig& arch)
        : rvo(p.policy == golden::Policy::rvo ? 1 : 0),
          controllers(arch.controllers),
          read(arch.state_read_cycles),
          select(golden::selects_all(p.nbr) ? 0 : 1),
          k(select ? p.nbr.max_neighbours : 8),
          radius(select && p.nbr.limit_radius ? p.nbr.radius.raw() : 0),
          none(select && p.nbr.limit_radius ? 0 : 1),
          lanes(select ? arch.neighbour_lanes : 1),
          grid(select ? arch.neighbour_grid_bits : 0),
          next_free(arch.dispatch_next_free ? 1 : 0),
          make_way(rvo && p.make_way.enabled ? 1 : 0) {}  // (its parameters: control_params_difference)
    bool is(int policy, unsigned c, unsigned r, int s, int nk, int nr, int nn, unsigned nl, unsigned ng,
            int nf, int mw) const {
        return rvo == policy && controllers == c && read == r && select == s && k == nk && radius == nr &&
               none == nn && lanes == nl && grid == ng && next_free == nf && make_way == mw;
    }
};
#define MRCA_SHARED_IS(Policy, Controllers, ReadCycles, Sel, K, Rad, None, Lanes, Grid, NextFree, MakeWay) \
    key.is(Policy, Controllers, ReadCycles, Sel, K, Rad, None, Lanes, Grid, NextFree, MakeWay)

// The largest NMax built with this shape (0: none).
std::size_t largest(const SharedKey& key) {
    std::size_t best = 0;
#define MRCA_LARGEST(Model, Root, params, Policy, NMax, Controllers, ReadCycles, Sel, K, Rad, None, Lanes, Grid, NextFree, MakeWay) \
    if (MRCA_SHARED_IS(Policy, Controllers, ReadCycles, Sel, K, Rad, None, Lanes, Grid, NextFree, MakeWay) && NMax > best) best = NMax;
    MRCA_RTL_VARIANTS_scheduler_shared(MRCA_LARGEST)
#undef MRCA_LARGEST
    return best;
}

}  // namespace

std::string shared_control_difference(const golden::ControllerParams& given, const system::ArchitectureConfig& arch,
                                      std::size_t n) {
    golden::ControllerParams p = given;
    p.normalise();
    const SharedKey key(p, arch);
    const std::size_t most = largest(key);
    std::string shape = "controllers " + std::to_string(arch.controllers) + ", state_read_cycles " +
                        std::to_string(arch.state_read_cycles) + ", policy " + (key.rvo ? "rvo" : "thesis");
    if (key.select)
        shape += ", neighbour selection max_neighbours " + std::to_string(key.k) + ", neighbour_radius " +
                 (key.none ? std::string("none") : std::to_string(key.radius)) + ", " +
                 (key.grid ? "grid_bits " + std::to_string(key.grid) : "lanes " + std::to_string(key.lanes));
    shape += std::string(", controller_dispatch ") + (key.next_free ? "next_free" : "interleaved");
    if (key.make_way) shape += ", make_way";
    if (most == 0)
        return shape + ": no Verilated shared scheduler has it (built: " MRCA_RTL_VARIANTS_scheduler_shared_BUILT ")";
    if (n > most)
        return std::to_string(n) + " robots; the RTL shared scheduler with " + shape + " holds at most " +
               std::to_string(most) + " (rtl/variants.cmake NMax)";
    return {};
}

std::size_t control_slots(const golden::ControllerParams& p, const system::ArchitectureConfig& arch) {
    return arch.controllers == 0 ? kControlSlots : largest(SharedKey(p, arch));
}

std::unique_ptr<ControlPins> make_shared_control_pins(const golden::ControllerParams& p,
                                                      const system::ArchitectureConfig& arch, std::size_t n) {
    const std::string why = shared_control_difference(p, arch, n);
    if (!why.empty()) throw std::invalid_argument(why);
    const SharedKey key(p, arch);
    // The smallest model that holds n robots: the least to simulate.
    std::size_t best = 0;
#define MRCA_FIT(Model, Root, params, Policy, NMax, Controllers, ReadCycles, Sel, K, Rad, None, Lanes, Grid, NextFree, MakeWay) \
    if (MRCA_SHARED_IS(Policy, Controllers, ReadCycles, Sel, K, Rad, None, Lanes, Grid, NextFree, MakeWay) && NMax >= n &&      \
        (best == 0 || NMax < best))                                                                       \
        best = NMax;
    MRCA_RTL_VARIANTS_scheduler_shared(MRCA_FIT)
#undef MRCA_FIT
#define MRCA_PICK(Model, Root, params, Policy, NMax, Controllers, ReadCycles, Sel, K, Rad, None, Lanes, Grid, NextFree, MakeWay) \
    if (MRCA_SHARED_IS(Policy, Controllers, ReadCycles, Sel, K, Rad, None, Lanes, Grid, NextFree, MakeWay) && NMax == best)   \
        return std::make_unique<SharedSchedulerPins<Model>>(std::string(#Model).substr(1), NMax, Controllers);
    MRCA_RTL_VARIANTS_scheduler_shared(MRCA_PICK)
#undef MRCA_PICK
    throw std::logic_error("scheduler_shared: no model picked");
}

}  // namespace mrca::rtl
