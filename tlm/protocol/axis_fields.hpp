// AXI4-Stream TDATA of every block: the ONE definition of each channel's
// fields and of their packing (docs/design.md, Interfaces). The TLM blocks, the RTL
// transactors and docs/interfaces.md are all generated from these tables, so
// the three cannot drift apart.
//
// Packing rules (PG105 style), applied by make_channel():
//   - fields are placed little-end first, in table order: the first field
//     occupies the lowest bits (byte 0 of the TDATA byte vector);
//   - every field starts on a byte boundary and is padded up to a whole
//     number of bytes; a signed field's pad bits repeat its sign bit (PG105
//     sign-extends), an unsigned field's pad bits are 0;
//   - exception for flags: consecutive 1-bit unsigned fields share bytes,
//     one bit each, first flag in the lowest bit; the unused bits of the last
//     byte of such a run are reserved and 0;
//   - a channel's TDATA is a whole number of bytes.
// Unpacking ignores pad and reserved bits (PG105: padding ignored on input).
//
// A transaction of a block carries one beat of each of its input channels,
// concatenated in table order (the request), and returns one beat of each of
// its output channels, concatenated in table order (the response); see
// axis_extension.hpp for how both sit in a tlm_generic_payload.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "tlm/fixed/formats.hpp"
#include "tlm/golden/collision_unit.hpp"
#include "tlm/golden/cordic.hpp"
#include "tlm/golden/neighbour_select.hpp"
#include "tlm/golden/update_unit.hpp"
#include "tlm/golden/velocity_selector.hpp"

namespace mrca::axis {

using Bytes = std::vector<uint8_t>;

// One field of a TDATA word.
struct Field {
    std::string name;    // as in docs/golden.md and docs/eval.md
    unsigned width = 0;  // significant bits, 1..127
    bool is_signed = false;  // two's complement
    std::string format;  // number format and unit, for the docs ("Q5.11 m")
};

// A field at its place in the TDATA word.
struct PlacedField {
    Field field;
    unsigned lsb = 0;   // bit position of the field's bit 0 in TDATA
    unsigned span = 0;  // bits the field occupies, pad included (1 for a flag)
    bool is_flag() const { return field.width == 1 && !field.is_signed; }
};

// One AXI4-Stream channel (one TDATA word).
struct Channel {
    std::string name;  // port prefix, e.g. "s_axis_cartesian"
    std::vector<PlacedField> fields;
    unsigned tdata_bits = 0;  // a multiple of 8
    std::size_t bytes() const { return tdata_bits / 8; }
};

// Places the fields by the rules above.
Channel make_channel(std::string name, const std::vector<Field>& fields);

// The blocks' transaction kinds (CORDIC has two channel sets, one per
// function): the one name of a unit kind in every layer (pools, RTL pins,
// the CLI's evaluators).
enum class Unit { update_unit, collision_unit, cordic_translate, cordic_rotate, velocity_selector, neighbour_select };
// The accelerator's pool units (neighbour_select is a block of its own, not
// yet wired into the accelerator).
constexpr Unit kUnits[] = {Unit::update_unit, Unit::collision_unit, Unit::cordic_translate, Unit::cordic_rotate,
                           Unit::velocity_selector};
// "update_unit", "collision_unit", "cordic_translate", "cordic_rotate", "velocity_selector",
// "neighbour_select".
const char* to_string(Unit unit);

struct Interface {
    Unit unit;
    std::string block;     // block name everywhere (docs/design.md, Blocks)
    std::string function;  // "" or the CORDIC function ("translate", "rotate")
    std::vector<Channel> inputs;   // request: one beat of each, in this order
    std::vector<Channel> outputs;  // response: one beat of each, in this order
    std::string note = "";         // for the docs: how the block's transfers differ, if they do
    std::size_t request_bytes() const;
    std::size_t response_bytes() const;
    std::string title() const;  // "cordic translate", "update_unit"
};

// The field tables (built once).
const Interface& interface_of(Unit unit);
const std::vector<Interface>& all_interfaces();

// Bytes of a request / response of a unit (sum over its channels).
std::size_t request_bytes(Unit unit);
std::size_t response_bytes(Unit unit);

// --- generic packer, driven by a field table -------------------------------
// values[] holds one raw integer per field over all channels, in table order
// (a flag is 0 or 1). pack_fields throws std::out_of_range, naming the field,
// if a value does not fit its width and signedness; unpack_fields throws
// std::invalid_argument unless n is exactly the channels' total byte count.
Bytes pack_fields(const std::vector<Channel>& channels, const std::vector<fixed::Wide>& values);
std::vector<fixed::Wide> unpack_fields(const std::vector<Channel>& channels, const uint8_t* data,
                                       std::size_t n);

// --- typed packing between the golden structs and TDATA bytes --------------
// The CORDIC's golden functions take scalars; these are their input beats.
struct CordicTranslateIn {
    fixed::Fix16_14 x, y;  // s_axis_cartesian, [-1, 1]
};
struct CordicRotateIn {
    fixed::Fix16_14 x, y;   // s_axis_cartesian, [-1, 1]
    fixed::Fix16_13 phase;  // s_axis_phase, radians, [-pi, pi]
};

Bytes pack(const golden::UpdateUnitIn& v);
Bytes pack(const golden::UpdateUnitOut& v);
Bytes pack(const golden::CollisionUnitIn& v);
Bytes pack(const golden::CollisionUnitOut& v);
Bytes pack(const CordicTranslateIn& v);
Bytes pack(const golden::CordicTranslateOut& v);
Bytes pack(const CordicRotateIn& v);
Bytes pack(const golden::CordicRotateOut& v);
Bytes pack(const golden::VelocitySelectorIn& v);
Bytes pack(const golden::VelocitySelectorOut& v);
// The same beats written into out (exactly request_bytes / response_bytes of
// the unit, overwritten), without a heap allocation: the timed model packs
// straight into its payloads.
void pack_into(const golden::UpdateUnitIn& v, uint8_t* out);
void pack_into(const golden::UpdateUnitOut& v, uint8_t* out);
void pack_into(const golden::CollisionUnitIn& v, uint8_t* out);
void pack_into(const golden::CollisionUnitOut& v, uint8_t* out);
void pack_into(const CordicTranslateIn& v, uint8_t* out);
void pack_into(const golden::CordicTranslateOut& v, uint8_t* out);
void pack_into(const CordicRotateIn& v, uint8_t* out);
void pack_into(const golden::CordicRotateOut& v, uint8_t* out);
void pack_into(const golden::VelocitySelectorIn& v, uint8_t* out);
void pack_into(const golden::VelocitySelectorOut& v, uint8_t* out);

// neighbour_select moves packets: one s_axis_robot beat per robot of the
// step (TLAST on the last), then one m_axis_neighbours beat per robot
// (TUSER = its id, TLAST on the last), kNeighbourSlots id slots each (the
// RTL's MaxNeighbours). The parameters ride on every input beat; the RTL
// reads the first beat's.
constexpr std::size_t kNeighbourSlots = 8;
// Why the block cannot hold p's selection ("" when it can, or when p selects
// every robot): max_neighbours "all" with a radius, or above the slots. The
// text starts with the value, for a message about `max_neighbours`.
std::string neighbour_slots_problem(const golden::NeighbourSelectParams& p);
struct NeighbourSelectRobotIn {
    golden::NeighbourPosition position;  // Q5.11 m
    golden::NeighbourSelectParams params;  // max_neighbours 0 = all
};
Bytes pack(const NeighbourSelectRobotIn& v);
// Throws std::out_of_range when the list has more than kNeighbourSlots ids.
Bytes pack(const golden::NeighbourList& v);

// Each reads exactly n == request/response_bytes(unit) bytes (else
// std::invalid_argument).
golden::UpdateUnitIn unpack_update_unit_in(const uint8_t* data, std::size_t n);
golden::UpdateUnitOut unpack_update_unit_out(const uint8_t* data, std::size_t n);
golden::CollisionUnitIn unpack_collision_unit_in(const uint8_t* data, std::size_t n);
golden::CollisionUnitOut unpack_collision_unit_out(const uint8_t* data, std::size_t n);
CordicTranslateIn unpack_cordic_translate_in(const uint8_t* data, std::size_t n);
golden::CordicTranslateOut unpack_cordic_translate_out(const uint8_t* data, std::size_t n);
CordicRotateIn unpack_cordic_rotate_in(const uint8_t* data, std::size_t n);
golden::CordicRotateOut unpack_cordic_rotate_out(const uint8_t* data, std::size_t n);
golden::VelocitySelectorIn unpack_velocity_selector_in(const uint8_t* data, std::size_t n);
golden::VelocitySelectorOut unpack_velocity_selector_out(const uint8_t* data, std::size_t n);
NeighbourSelectRobotIn unpack_neighbour_select_in(const uint8_t* data, std::size_t n);
// The ids of the first `count` slots (count above kNeighbourSlots: invalid_argument).
golden::NeighbourList unpack_neighbour_select_out(const uint8_t* data, std::size_t n);

// Compile-time map from a request struct to its unit and response struct, for
// typed callers (TimedInitiator::call).
template <class In>
struct UnitTraits;
template <>
struct UnitTraits<golden::UpdateUnitIn> {
    using Out = golden::UpdateUnitOut;
    static constexpr Unit unit = Unit::update_unit;
    static Out unpack_out(const uint8_t* d, std::size_t n) { return unpack_update_unit_out(d, n); }
};
template <>
struct UnitTraits<golden::CollisionUnitIn> {
    using Out = golden::CollisionUnitOut;
    static constexpr Unit unit = Unit::collision_unit;
    static Out unpack_out(const uint8_t* d, std::size_t n) { return unpack_collision_unit_out(d, n); }
};
template <>
struct UnitTraits<CordicTranslateIn> {
    using Out = golden::CordicTranslateOut;
    static constexpr Unit unit = Unit::cordic_translate;
    static Out unpack_out(const uint8_t* d, std::size_t n) { return unpack_cordic_translate_out(d, n); }
};
template <>
struct UnitTraits<CordicRotateIn> {
    using Out = golden::CordicRotateOut;
    static constexpr Unit unit = Unit::cordic_rotate;
    static Out unpack_out(const uint8_t* d, std::size_t n) { return unpack_cordic_rotate_out(d, n); }
};
template <>
struct UnitTraits<golden::VelocitySelectorIn> {
    using Out = golden::VelocitySelectorOut;
    static constexpr Unit unit = Unit::velocity_selector;
    static Out unpack_out(const uint8_t* d, std::size_t n) { return unpack_velocity_selector_out(d, n); }
};

// --- documentation ----------------------------------------------------------
// TDATA as one hexadecimal word, most significant byte first ("0x0001_0014"),
// with an underscore every 16 bits: how a waveform viewer shows it.
std::string tdata_hex(const uint8_t* data, std::size_t n);

// docs/interfaces.md: the conventions and every block's field tables, with
// example beats computed by the golden model.
std::string interfaces_markdown();

}  // namespace mrca::axis
