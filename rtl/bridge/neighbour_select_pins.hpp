// The Verilated rtl/src/neighbour_select.v (rtl/variants.cmake's bridge
// variant) driven at its pins, one packet at a time: for `mrca eval nbr
// --impl rtl`. No SystemC: the block moves whole packets, which the
// single-beat AT transactor (rtl_unit.hpp) does not carry.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace mrca::rtl {

// One packet through the block.
struct NeighbourPacket {
    std::vector<std::vector<uint8_t>> lists;  // m_axis_neighbours TDATA, robot i's at [i]
    uint64_t latency_cycles = 0;  // first input beat's edge to the last list's TVALID edge
    uint64_t ii_cycles = 0;       // first input beat's edge to the edge the next packet's first beat may take
};

class NeighbourSelectPins {
  public:
    virtual ~NeighbourSelectPins() = default;
    virtual const std::string& variant() const = 0;
    virtual std::size_t max_robots() const = 0;  // the model's NMax
    // beats: s_axis_robot TDATA, one per robot (1..max_robots()); the output
    // is always ready. Throws std::runtime_error if the block stops answering.
    virtual NeighbourPacket run(const std::vector<std::vector<uint8_t>>& beats) = 0;
    // Waveforms from now on (FST, time in ps at period_ps per cycle).
    virtual void open_trace(const std::string& path, uint64_t period_ps) = 0;
};

// The built variant with `lanes` distance lanes, or the spatial grid of
// 2^grid_bits cells a side when grid_bits > 0 (MaxNeighbours = the field
// tables' 8 slots); std::invalid_argument naming the built ones if none is.
std::unique_ptr<NeighbourSelectPins> make_neighbour_select_pins(unsigned lanes = 1, unsigned grid_bits = 0);

}  // namespace mrca::rtl
