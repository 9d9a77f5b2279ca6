// axis_unit_pipe's optional register slice (OutSlice = 1), through
// update_unit: the same beats through a unit without and one with the slice,
// each under its own random output back-pressure, give the same output
// beats in the same order; with the slice, s_axis_state_tready does not
// follow m_axis_prediction_tready within a cycle. The models are built with
// --assert, so the AXI4-Stream checker (rtl/src/axis_checker.v) watches both
// outputs too. Iterative and pipelined.
#include <gtest/gtest.h>

#include <array>
#include <cstdint>
#include <random>
#include <utility>
#include <vector>

#include "Vupdate_unit_iter_slice0.h"
#include "Vupdate_unit_iter_slice1.h"
#include "Vupdate_unit_pipe_slice0.h"
#include "Vupdate_unit_pipe_slice1.h"
#include "verilated.h"

namespace {

using Beat = std::pair<uint16_t, uint64_t>;  // TUSER, TDATA[63:0]

template <class M>
struct Side {
    M m;
    std::size_t next = 0;  // beats taken
    std::vector<Beat> out;
    explicit Side(VerilatedContext* ctx) : m{ctx, "dut"} {}
};

template <class M0, class M1>
void run(uint32_t seed) {
    VerilatedContext ctx;
    Side<M0> a{&ctx};
    Side<M1> b{&ctx};
    std::mt19937 rng(seed);
    std::vector<std::array<uint32_t, 4>> in(2000);
    for (std::size_t k = 0; k < in.size(); ++k) {
        for (uint32_t& w : in[k]) w = rng();
        in[k][3] = (in[k][3] & 0xffff0000u) | static_cast<uint32_t>(k % 300);  // t: bits 96..111
    }
    auto drive = [&](auto& s, bool reset) {
        const std::size_t k = s.next < in.size() ? s.next : 0;
        s.m.aclk = 0;
        s.m.aresetn = !reset;
        s.m.s_axis_state_tvalid = !reset && s.next < in.size() && rng() % 4 != 0;
        for (int i = 0; i < 4; ++i) s.m.s_axis_state_tdata[i] = in[k][i];
        s.m.s_axis_state_tuser = static_cast<uint16_t>(k);
        s.m.s_axis_state_tlast = 0;
        s.m.m_axis_prediction_tready = rng() & 1;
        s.m.eval();
    };
    auto sample_and_clock = [&](auto& s, bool reset) {
        if (!reset) {
            if (s.m.s_axis_state_tvalid && s.m.s_axis_state_tready) ++s.next;
            if (s.m.m_axis_prediction_tvalid && s.m.m_axis_prediction_tready)
                s.out.push_back({s.m.m_axis_prediction_tuser, (uint64_t{s.m.m_axis_prediction_tdata[1]} << 32) |
                                                                  s.m.m_axis_prediction_tdata[0]});
        }
        s.m.aclk = 1;
        s.m.eval();
    };
    for (int c = 0; c < 30000; ++c) {
        const bool reset = c < 4;
        drive(a, reset);
        drive(b, reset);
        if (!reset) {
            // The slice cuts the path: flipping m_tready leaves s_tready.
            const bool r = b.m.s_axis_state_tready;
            b.m.m_axis_prediction_tready = !b.m.m_axis_prediction_tready;
            b.m.eval();
            ASSERT_EQ(bool(b.m.s_axis_state_tready), r) << "cycle " << c;
            b.m.m_axis_prediction_tready = !b.m.m_axis_prediction_tready;
            b.m.eval();
        }
        sample_and_clock(a, reset);
        sample_and_clock(b, reset);
    }
    ASSERT_EQ(a.out.size(), in.size());
    ASSERT_EQ(b.out.size(), in.size());
    for (std::size_t k = 0; k < in.size(); ++k) {
        EXPECT_EQ(a.out[k].first, static_cast<uint16_t>(k)) << k;
        EXPECT_EQ(a.out[k], b.out[k]) << k;
    }
}

TEST(OutSlice, IterativeSameBeatsAndCutPath) { run<Vupdate_unit_iter_slice0, Vupdate_unit_iter_slice1>(0x51ce); }
TEST(OutSlice, PipelinedSameBeatsAndCutPath) { run<Vupdate_unit_pipe_slice0, Vupdate_unit_pipe_slice1>(0x51cf); }

}  // namespace
