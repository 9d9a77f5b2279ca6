// The snapshot behind RtlUnit's replay of a late arrival (rtl_unit.cpp,
// docs/bridge.md): AxisPins::save() copies the Verilated model's state
// object byte for byte and restore() writes it back. That is sound only
// while Verilator keeps the whole state of a model in that object as plain
// values (no heap-owning members, as --timing's schedulers would add). A
// Verilator that breaks this must fail here, loudly, not by shifting cycles
// in a closed loop: for every Verilated variant of the build, model A
// evaluates each edge at which a new beat arrives twice (first without the
// beat, then restored and with it, as a replay does) and model B once, on
// the same seeded traffic with random TVALID gaps and TREADY back-pressure;
// every handshake, output beat and cycle count must agree, edge by edge.
#include <gtest/gtest.h>

#include <cstdint>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "regress/common/rtl_variants.hpp"
#include "rtl/bridge/axis_pins.hpp"

namespace {

struct Edge {
    bool took = false, out_valid = false;
    std::vector<uint8_t> out;
    uint16_t user = 0;
    bool last = false;
    bool operator==(const Edge& o) const {
        return took == o.took && out_valid == o.out_valid && user == o.user && last == o.last && out == o.out;
    }
};

// One edge: drive the beat (if any) and TREADY, sample, clock, read.
Edge clock_edge(mrca::rtl::AxisPins& pins, bool valid, const std::vector<uint8_t>& beat, uint16_t user, bool ready,
                uint64_t edge_ps) {
    Edge e;
    pins.set_input(valid, valid ? beat.data() : nullptr, user, true);
    pins.set_output_ready(ready);
    e.took = valid && pins.input_ready();
    pins.tick(edge_ps);
    e.out_valid = pins.output_valid();
    if (e.out_valid) {
        e.out.resize(pins.output_bytes());
        pins.read_output(e.out.data(), e.user, e.last);
    }
    return e;
}

TEST(Snapshot, ReplayedEdgeEqualsOneEvaluationForEveryVerilatedVariant) {
    constexpr int kEdges = 3000;
    std::size_t checked = 0, replays = 0;
    for (const mrca::test::RtlVariant& v : mrca::test::rtl_variants()) {
        std::unique_ptr<mrca::rtl::AxisPins> a, b;
        try {
            a = mrca::test::make_variant_pins(v);
            b = mrca::test::make_variant_pins(v);
        } catch (const std::invalid_argument&) {
            continue;  // not built for this policy's parameters
        }
        const std::string what = a->variant();
        std::mt19937_64 rng(0x5eed + checked);
        std::vector<uint8_t> beat(a->input_bytes());
        bool pending = false;  // a beat is offered and not yet taken (it must stay, AXI4-Stream)
        uint16_t user = 0;
        for (int k = 0; k < kEdges; ++k) {
            const bool fresh = !pending && rng() % 2 == 0;
            if (fresh) {
                for (uint8_t& x : beat) x = static_cast<uint8_t>(rng());
                user = static_cast<uint16_t>(rng());
                pending = true;
            }
            const bool ready = rng() % 4 != 0;
            const uint64_t t = 10'000ull * static_cast<uint64_t>(k + 1);
            if (fresh || !pending) {
                // The edge as the transactor first evaluates it (no beat yet), then again.
                a->save();
                (void)clock_edge(*a, false, beat, 0, ready, t);
                a->restore();
                ++replays;
            }
            const Edge ea = clock_edge(*a, pending, beat, user, ready, t);
            const Edge eb = clock_edge(*b, pending, beat, user, ready, t);
            ASSERT_TRUE(ea == eb) << what << ": edge " << k << " differs after a restore (took " << ea.took << "/"
                                  << eb.took << ", output valid " << ea.out_valid << "/" << eb.out_valid
                                  << "): this Verilator keeps model state outside the root object; the replay in "
                                     "rtl/bridge/verilated_pins.hpp is unsound with it";
            ASSERT_EQ(a->cycles(), b->cycles()) << what << ": edge " << k;
            if (ea.took) pending = false;
        }
        ++checked;
    }
    // Every variant of the default build: 4 UM, 4 CD, 4 CORDIC, 4 VS (thesis and rvo defaults).
    EXPECT_GE(checked, 16u);
    EXPECT_GT(replays, checked * 1000u);
}

}  // namespace
