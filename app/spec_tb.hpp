// The self-checking Verilog-2005 testbench `mrca spec` writes per block
// (docs/spec.md "Testbenches"): one template, filled in per block from the
// field tables, the RTL's ports and the timing tables (app/spec.cpp).
#pragma once

#include <string>
#include <utility>
#include <vector>

namespace mrca::app::spec {

// One input or output channel as the testbench drives or watches it.
struct TbChannel {
    std::string prefix;  // port prefix, e.g. "s_axis_state"
    unsigned bits = 0;   // TDATA width
    bool user_last = true;  // has TUSER and TLAST
    std::string file;    // vector file, relative to the package root
};

// One vector set the testbench reads (CORDIC: translate and rotate, chosen by
// a parameter; else one).
struct TbSet {
    std::string condition;  // Verilog condition selecting this set ("" : always)
    std::vector<TbChannel> inputs;
    TbChannel output;
    std::string calls_file;  // velocity selector: CORDIC calls per beat
    std::string second_input_active;  // Verilog condition: the second input channel is used
};

struct TbSpec {
    std::string block;   // tb_<block>, PASS <block>
    std::string module;  // the DUT
    std::vector<std::pair<std::string, long>> parameters;  // DUT parameters and their defaults
    // Timing parameters with their defaults (the first variant's).
    long latency = 0, ii = 0;
    bool selector = false;  // latency = OwnCycles + calls * CordicLatency, II = one selection at a time
    long own_cycles = 0, cordic_latency = 0;
    std::vector<TbSet> sets;  // all with the same channel shapes
    std::vector<std::pair<std::string, std::string>> ports;  // DUT port -> tb signal
    unsigned vectors = 0, full_rate = 0;
    long timeout = 0;
};

// The testbench's text.
std::string testbench(const TbSpec& s);

}  // namespace mrca::app::spec

namespace mrca::app::spec {

// The packet testbench of neighbour_select (docs/spec.md "Testbenches"): one
// packet of n s_axis_robot beats (TLAST on the last) in, n m_axis_neighbours
// beats out; the timing is checked every cycle against the block's reference
// model (docs/rtl_neighbour_select.md "Timing"): robot i's result is due
// 3 + (i + 1) n advancing edges after the TLAST edge, the computation
// freezes only while a finished row waits for the output register.
struct PacketTbSpec {
    std::string block = "neighbour_select", module = "neighbour_select";
    std::vector<std::pair<std::string, long>> parameters;  // DUT parameters and their defaults
    unsigned in_bits = 0, out_bits = 0;                     // TDATA widths
    std::string in_prefix, out_prefix;                      // s_axis_robot, m_axis_neighbours
    std::string in_file, out_file, packets_file;            // relative to the package root
    unsigned packets = 0, beats = 0, full_rate = 0;         // full_rate: packets without gaps or back-pressure
    long timeout = 0;
    // The input beat's fields the spatial grid's timing model reads (LSB
    // places): x, y (16 bits), neighbour_radius (15), radius_none (1).
    unsigned x_lsb = 0, y_lsb = 0, radius_lsb = 0, none_lsb = 0;
};

std::string packet_testbench(const PacketTbSpec& s);

}  // namespace mrca::app::spec
