// velocity_selector adapter: the Verilated variants of
// rtl/src/velocity_selector.v (rtl/variants.cmake lists them) behind
// AxisPins. The RTL selector holds its own CORDIC cores (as the thesis' two
// IPs); the step counters want its CORDIC operations, which the pins count
// per accepted selection from the request, by the rule the RTL implements
// (docs/rtl_velocity_selector.md): thesis translate + rotate; rvo one rotate,
// none for the stop entry or an index past the table. No SystemC here.
#include <stdexcept>
#include <vector>

#include "mrca_rtl_variants_velocity_selector.hpp"
#include "rtl/bridge/verilated_pins.hpp"
#include "tlm/golden/velocity_selector.hpp"
#include "tlm/protocol/axis_fields.hpp"

namespace mrca::rtl {

namespace {
MRCA_AXIS_PORTS(SelectorPorts, s_axis_candidate, m_axis_velocity);

// Forwards to the model's pins and counts the CORDIC operations of every
// selection the model accepts.
class SelectorPins final : public AxisPins {
  public:
    SelectorPins(std::unique_ptr<AxisPins> inner, golden::VelocitySelectorParams p)
        : inner_(std::move(inner)), p_(std::move(p)), in_(inner_->input_bytes()) {}

    const std::string& variant() const override { return inner_->variant(); }
    std::size_t input_bytes() const override { return inner_->input_bytes(); }
    std::size_t output_bytes() const override { return inner_->output_bytes(); }
    void set_input(bool tvalid, const uint8_t* tdata, uint16_t tuser, bool tlast) override {
        valid_ = tvalid;
        if (tvalid) in_.assign(tdata, tdata + in_.size());
        inner_->set_input(tvalid, tdata, tuser, tlast);
    }
    void set_output_ready(bool tready) override { inner_->set_output_ready(tready); }
    bool input_ready() override { return inner_->input_ready(); }
    bool output_valid() const override { return inner_->output_valid(); }
    void read_output(uint8_t* tdata, uint16_t& tuser, bool& tlast) const override {
        inner_->read_output(tdata, tuser, tlast);
    }
    void tick(uint64_t edge_ps) override {
        if (valid_ && inner_->input_ready()) ops_ += operations(in_);
        inner_->tick(edge_ps);
    }
    void open_trace(const std::string& path, uint64_t period_ps) override { inner_->open_trace(path, period_ps); }
    void reset(unsigned cycles) override { inner_->reset(cycles); }
    uint64_t cycles() const override { return inner_->cycles(); }
    void save() override {
        inner_->save();
        saved_ops_ = ops_;
    }
    void restore() override {
        inner_->restore();
        ops_ = saved_ops_;
    }
    uint64_t inner_operations() const override { return ops_; }

  private:
    unsigned operations(const std::vector<uint8_t>& in) const {
        if (p_.policy == golden::Policy::thesis) return 2;
        const golden::VelocitySelectorIn v = axis::unpack_velocity_selector_in(in.data(), in.size());
        const std::vector<golden::RvoCandidate>& rom = golden::rvo_candidate_rom(p_.rvo);
        return v.index < rom.size() && rom[v.index].speed_num != 0 ? 1 : 0;
    }

    std::unique_ptr<AxisPins> inner_;
    golden::VelocitySelectorParams p_;
    std::vector<uint8_t> in_;
    bool valid_ = false;
    uint64_t ops_ = 0, saved_ops_ = 0;
};

template <class Model, class Root>
std::unique_ptr<AxisPins> make(const std::string& variant, const golden::VelocitySelectorParams& p) {
    using axis::Unit;
    return std::make_unique<SelectorPins>(
        std::make_unique<detail::VerilatedPins<Model, Root, SelectorPorts>>(
            "velocity_selector " + variant, axis::request_bytes(Unit::velocity_selector),
            axis::response_bytes(Unit::velocity_selector)),
        p);
}

bool defaults(const golden::VelocitySelectorParams& p) {
    const golden::VelocitySelectorParams d;
    return p.thesis.magnitude_step == d.thesis.magnitude_step && p.thesis.magnitude_min == d.thesis.magnitude_min &&
           p.thesis.magnitude_reset == d.thesis.magnitude_reset && p.thesis.phase_step == d.thesis.phase_step &&
           p.rvo.speeds == d.rvo.speeds && p.rvo.headings == d.rvo.headings;
}
}  // namespace

std::unique_ptr<AxisPins> make_velocity_selector_pins(const std::string& cordic_micro_architecture,
                                                      const golden::VelocitySelectorParams& p,
                                                      const golden::CordicParams& cordic,
                                                      unsigned rotations_per_stage) {
    const bool serial = cordic_micro_architecture == "word_serial";
    const unsigned r = rotations_per_stage;
    if (defaults(p) && cordic_rtl_built(cordic) && (serial || cordic_micro_architecture == "parallel")) {
        const std::string v = std::string(golden::to_string(p.policy)) + ", cordic " + cordic_micro_architecture +
                              (r != 1 ? " x" + std::to_string(r) + " per stage" : std::string());
        const int rvo = p.policy == golden::Policy::rvo ? 1 : 0;
#define MRCA_PICK(Model, Root, params, Policy, Serial, PerStage) \
    if (rvo == (Policy) && (serial ? 1 : 0) == (Serial) && r == (PerStage)) return make<Model, Root>(v, p);
        MRCA_RTL_VARIANTS_velocity_selector(MRCA_PICK)
#undef MRCA_PICK
    }
    throw std::invalid_argument("velocity_selector RTL: no Verilated model for these parameters (built: thesis and rvo "
                                "selector defaults, 4 x 16 rvo table, CORDIC parallel (1 or 4 rotations per "
                                "stage) or word_serial at 16 iterations, 13 guard bits)");
}

}  // namespace mrca::rtl
