// neighbour_select adapter: rtl/variants.cmake's bridge variant behind
// NeighbourSelectPins, clocked directly (no SystemC here).
#include "rtl/bridge/neighbour_select_pins.hpp"

#include <stdexcept>

#include "mrca_rtl_variants_neighbour_select.hpp"
#include "rtl/bridge/verilated_pins.hpp"
#include "tlm/protocol/axis_fields.hpp"

namespace mrca::rtl {

namespace {

constexpr uint64_t kPeriodPs = 10000;  // the traces' time base: 100 MHz

template <class Model>
class Pins final : public NeighbourSelectPins {
  public:
    Pins(std::string variant, std::size_t nmax) : variant_(std::move(variant)), nmax_(nmax) {
        Model& m = v_.model();
        for (int i = 0; i < 2; ++i) v_.edge();  // reset
        m.aresetn = 1;
        m.s_axis_robot_tvalid = 0;
        m.m_axis_neighbours_tready = 1;
        m.eval();
    }

    const std::string& variant() const override { return variant_; }
    std::size_t max_robots() const override { return nmax_; }

    NeighbourPacket run(const std::vector<std::vector<uint8_t>>& beats) override {
        const std::size_t n = beats.size();
        if (n == 0 || n > nmax_)
            throw std::invalid_argument("neighbour_select RTL: " + std::to_string(n) + " robots; the model holds 1.." +
                                        std::to_string(nmax_));
        Model& m = v_.model();
        NeighbourPacket out;
        // A packet takes about n^2 cycles; far past that, the block is stuck.
        const uint64_t limit = edge_ + 4 * (n * n + n) + 64;
        std::size_t b = 0;
        uint64_t first = 0, last_valid = 0;
        while (b < n || out.lists.size() < n) {
            if (edge_ > limit) throw std::runtime_error("neighbour_select RTL: no answer within " +
                                                        std::to_string(limit) + " cycles");
            m.s_axis_robot_tvalid = b < n ? 1 : 0;
            if (b < n) {
                detail::to_port(m.s_axis_robot_tdata, beats[b].data(), beats[b].size());
                m.s_axis_robot_tuser = static_cast<uint16_t>(b);
                m.s_axis_robot_tlast = b + 1 == n ? 1 : 0;
            }
            m.eval();
            const bool in_hs = b < n && m.s_axis_robot_tready;
            if (m.m_axis_neighbours_tvalid) {
                if (m.m_axis_neighbours_tuser != out.lists.size())
                    throw std::runtime_error("neighbour_select RTL: list of robot " +
                                             std::to_string(m.m_axis_neighbours_tuser) + " where robot " +
                                             std::to_string(out.lists.size()) + "'s was due");
                std::vector<uint8_t> list(axis::response_bytes(axis::Unit::neighbour_select));
                detail::from_port(m.m_axis_neighbours_tdata, list.data(), list.size());
                out.lists.push_back(std::move(list));
                last_valid = edge_;  // valid since the previous edge
            }
            tick();
            if (in_hs) {
                if (b == 0) first = edge_;
                ++b;
            }
        }
        // The next packet's first beat may transfer at the first edge with
        // s_axis_robot_tready high.
        m.s_axis_robot_tvalid = 0;
        for (;;) {
            m.eval();
            if (m.s_axis_robot_tready) break;
            if (edge_ > limit) throw std::runtime_error("neighbour_select RTL: not ready again within the packet's time");
            tick();
        }
        out.latency_cycles = last_valid - first;
        out.ii_cycles = edge_ + 1 - first;
        return out;
    }

    void open_trace(const std::string& path, uint64_t period_ps) override { v_.open_trace(path, period_ps); }

  private:
    void tick() {
        ++edge_;
        v_.tick(edge_ * kPeriodPs);
    }

    std::string variant_;
    std::size_t nmax_;
    detail::VerilatedModel<Model> v_;
    uint64_t edge_ = 0;
};

}  // namespace

std::unique_ptr<NeighbourSelectPins> make_neighbour_select_pins(unsigned lanes, unsigned grid_bits) {
    std::string built;
    // A variant as the architecture file says it: "grid_bits G" or "lanes L".
    auto shape = [](unsigned l, unsigned g) {
        return g != 0 ? "grid_bits " + std::to_string(g) : "lanes " + std::to_string(l);
    };
#define MRCA_NBR(Model, Root, params, NMax, MaxNeighbours, Lanes, GridBits)                          \
    if ((Lanes) == lanes && (GridBits) == grid_bits)                                                 \
        return std::make_unique<Pins<Model>>(std::string(#Model).substr(1), NMax);                   \
    built += (built.empty() ? "" : ", ") + shape(Lanes, GridBits);
    MRCA_RTL_VARIANTS_neighbour_select(MRCA_NBR)
#undef MRCA_NBR
    if (built.empty()) throw std::logic_error("neighbour_select RTL: no bridge variant built (rtl/variants.cmake)");
    throw std::invalid_argument(std::string(grid_bits != 0 ? "neighbour_select.grid_bits" : "neighbour_select.lanes") +
                                " " + std::to_string(grid_bits != 0 ? grid_bits : lanes) +
                                ": this build's Verilated neighbour_select has " + built);
}

}  // namespace mrca::rtl
