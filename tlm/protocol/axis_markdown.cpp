// docs/interfaces.md, rendered from the field tables (axis_fields.cpp): the
// document hardware teams read is generated from the same tables that the
// TLM blocks pack with, so it cannot go stale (a ctest compares the two).
#include <sstream>
#include <string>
#include <vector>

#include "tlm/golden/collision_unit.hpp"
#include "tlm/golden/cordic.hpp"
#include "tlm/golden/update_unit.hpp"
#include "tlm/golden/velocity_selector.hpp"
#include "tlm/protocol/axis_fields.hpp"

namespace mrca::axis {
namespace {

using fixed::Wide;

std::string bit_range(unsigned lsb, unsigned span) {
    if (span == 1) return std::to_string(lsb);
    return std::to_string(lsb + span - 1) + ":" + std::to_string(lsb);
}

std::string pad_of(const PlacedField& p) {
    if (p.is_flag() || p.span == p.field.width) return "-";
    return std::string(p.field.is_signed ? "sign" : "zero") + " [" + bit_range(p.lsb + p.field.width, p.span - p.field.width) + "]";
}

void channel_table(std::ostringstream& md, const Channel& c, const char* direction) {
    md << "**" << c.name << "** (" << direction << "), TDATA " << c.tdata_bits << " bits = " << c.bytes()
       << " bytes\n\n";
    md << "| bits | field | width | signed | pad | format |\n";
    md << "|---|---|---|---|---|---|\n";
    unsigned end = 0;
    for (std::size_t i = 0; i < c.fields.size(); ++i) {
        const PlacedField& p = c.fields[i];
        md << "| " << bit_range(p.lsb, p.span) << " | `" << p.field.name << "` | " << p.field.width << " | "
           << (p.field.is_signed ? "yes" : "no") << " | " << pad_of(p) << " | " << p.field.format << " |\n";
        end = p.lsb + p.span;
        // Unused bits after the last flag of a run are reserved.
        const bool run_ends = p.is_flag() && (i + 1 == c.fields.size() || !c.fields[i + 1].is_flag() ||
                                              c.fields[i + 1].lsb != end);
        if (run_ends && end % 8 != 0) {
            const unsigned next = (end + 7) / 8 * 8;
            md << "| " << bit_range(end, next - end) << " | reserved | " << next - end << " | - | - | 0 on output, ignored on input |\n";
        }
    }
    md << "\n";
}

// Signed hexadecimal, as the thesis' tables print values ("-0x199").
std::string hex(Wide v) {
    const bool neg = v < 0;
    auto u = static_cast<unsigned __int128>(neg ? -v : v);
    std::string digits;
    do {
        digits.insert(digits.begin(), "0123456789abcdef"[static_cast<unsigned>(u & 15u)]);
        u >>= 4;
    } while (u != 0);
    return (neg ? "-0x" : "0x") + digits;
}

std::string values_line(const std::vector<Channel>& channels, const std::vector<Wide>& values) {
    std::ostringstream s;
    std::size_t k = 0;
    for (const Channel& c : channels) {
        for (const PlacedField& p : c.fields) {
            if (k > 0) s << ", ";
            const Wide v = values[k++];
            s << p.field.name << " = " << (p.is_flag() ? fixed::to_string(v) : hex(v));
        }
    }
    return s.str();
}

void beats(std::ostringstream& md, const std::vector<Channel>& channels, const Bytes& bytes) {
    std::size_t off = 0;
    for (const Channel& c : channels) {
        md << "    " << c.name << "_tdata = " << tdata_hex(bytes.data() + off, c.bytes()) << "\n";
        off += c.bytes();
    }
}

void example(std::ostringstream& md, const Interface& i, const std::string& what, const Bytes& in, const Bytes& out) {
    md << "Example (" << what << "):\n\n";
    md << "    request:  " << values_line(i.inputs, unpack_fields(i.inputs, in.data(), in.size())) << "\n";
    beats(md, i.inputs, in);
    md << "    response: " << values_line(i.outputs, unpack_fields(i.outputs, out.data(), out.size())) << "\n";
    beats(md, i.outputs, out);
    md << "\n";
}

fixed::Q5_11 q(int v) { return fixed::Q5_11::from_raw(static_cast<int16_t>(v)); }

void examples_of(std::ostringstream& md, const Interface& i) {
    golden::GoldenCordic cordic;
    switch (i.unit) {
        case Unit::update_unit: {
            const golden::UpdateUnitIn in{q(0x1000), q(0x1800), q(0x333), q(0x333), q(0x14), q(0x14), 1};
            example(md, i, "thesis Table 4.1, t_frac_bits 0", pack(in), pack(golden::update_unit(in)));
            break;
        }
        case Unit::collision_unit: {
            const golden::CollisionUnitIn in{q(0x1000), q(0x1000), q(-0x199), q(-0x199), q(0),
                                             q(0),      q(0x199),  q(0x199),  fixed::Q10_22::from_raw(0x318FC)};
            golden::CollisionUnitParams p;
            p.policy = golden::Policy::thesis;
            example(md, i, "thesis Tables 4.2/4.3, thesis policy", pack(in), pack(golden::collision_unit(in, p)));
            break;
        }
        case Unit::cordic_translate: {
            const CordicTranslateIn in{fixed::Fix16_14::from_raw(0x2000), fixed::Fix16_14::from_raw(0x2000)};
            example(md, i, "(0.5, 0.5) -> (0.7071, pi/4), default CordicParams", pack(in),
                    pack(golden::cordic_translate(in.x, in.y)));
            break;
        }
        case Unit::cordic_rotate: {
            const CordicRotateIn in{fixed::Fix16_14::from_raw(0x4000), fixed::Fix16_14::from_raw(0),
                                    fixed::Fix16_13::from_raw(6434)};
            example(md, i, "(1, 0) rotated by pi/4, default CordicParams", pack(in),
                    pack(golden::cordic_rotate(in.x, in.y, in.phase)));
            break;
        }
        case Unit::velocity_selector: {
            golden::VelocitySelectorIn in;
            in.vx = q(0x333);
            in.vy = q(0x333);
            golden::VelocitySelectorParams p;
            p.policy = golden::Policy::thesis;
            example(md, i, "thesis mode, v = (0.4, 0.4) m/s", pack(in), pack(golden::velocity_selector(in, p, cordic)));
            break;
        }
        case Unit::neighbour_select: {
            // Robot 0 of four; robots 1 and 3 tie at 2.44 m and go by id.
            const std::vector<golden::NeighbourPosition> r = {
                {q(0), q(0)}, {q(3000), q(4000)}, {q(100), q(0)}, {q(-4000), q(3000)}};
            golden::NeighbourSelectParams p;
            p.max_neighbours = 2;
            const NeighbourSelectRobotIn in{r[0], p};
            example(md, i, "robot 0 of (0, 0), (3000, 4000), (100, 0), (-4000, 3000); k = 2, no radius", pack(in),
                    pack(golden::neighbour_select(0, r, p)));
            break;
        }
    }
}

const char* kConventions = R"(## Conventions

Every block speaks AXI4-Stream (TVALID, TREADY, TDATA, TLAST, TUSER), as
Xilinx CORDIC v6.0 (PG105) does.

- **TDATA packing.** Fields are packed little-end first, in the order of the
  tables below: the first field occupies the lowest bits. Every field starts on
  a byte boundary and is padded to a whole number of bytes; the pad bits of a
  signed field repeat its sign bit, those of an unsigned field are 0 (PG105
  sign-extends its outputs the same way). Flags (1-bit fields) that follow each
  other share bytes, first flag in the lowest bit; the unused bits of the last
  flag byte are reserved (0 on output). Receivers ignore pad and reserved bits.
- **TLAST** is 1 on every beat: each beat is a whole packet.
- **TUSER** is 16 bits wide and carries the robot id the beat belongs to; a
  unit copies it from its input beat to its output beat.
- **Several input channels** (CORDIC rotate): the unit takes one beat from each
  input channel in the same transfer, as PG105 does in blocking flow control.
- **Number formats** are those of `docs/design.md` "Number formats": Q5.11 is
  a 16-bit two's complement number with 11 fractional bits (1.0 = 2048);
  Fix16_14 and Fix16_13 are PG105's 1QN and 2QN formats; Q10.22 and Q20.44
  are the collision unit's exact squares and products.
- **Flags beyond PG105.** PG105's dout has no overflow bit; ours adds one flag
  byte after the phase / Y field (nothing saturates silently:
  `docs/design.md` "Number formats").

## The transaction in the TLM model

One AXI4-Stream transfer is one TLM-2.0 generic-payload transaction
(`tlm/protocol/axis_extension.hpp`):

| attribute | value |
|---|---|
| command | `TLM_WRITE_COMMAND` |
| address | 0 (a stream has no address; routing is by socket) |
| data array | request bytes (the input beats, concatenated in table order), then the response bytes (the output beats, written by the unit) |
| data length | request bytes + response bytes (the unit checks it: `TLM_BURST_ERROR_RESPONSE` otherwise) |
| streaming width | data length; no byte enables |
| response status | `TLM_OK_RESPONSE` once the output beats are written |
| extension | `AxisExtension`: `tuser` (robot id), `tlast` (always 1) |

Timing follows the TLM-2.0 base protocol with four phases. For a unit with
clock period T, latency L cycles and initiation interval II cycles
(`tlm/protocol/timed_target.hpp`): END_REQ comes at the first clock edge at or
after BEGIN_REQ that is at least II cycles after the previous acceptance (the
unit took the input: TREADY); BEGIN_RESP comes L cycles after END_REQ (the
output beat: TVALID), or later if the previous response has not ended yet
(END_RESP, or TLM_COMPLETED on the return path: the consumer's TREADY).

)";

}  // namespace

std::string interfaces_markdown() {
    std::ostringstream md;
    md << "# Block interfaces: AXI4-Stream TDATA of every block\n\n";
    md << "<!-- Generated by mrca_axis_spec from tlm/protocol/axis_fields.cpp. Do not edit:\n"
          "     regenerate with `cmake --build build --target axis_spec_doc`. The ctest\n"
          "     axis_spec_doc_up_to_date fails when this file and the tables differ. -->\n\n";
    md << "The field tables in `tlm/protocol/axis_fields.cpp` are the one definition of\n"
          "every block's TDATA: the TLM blocks pack with them, the RTL transactors bridge\n"
          "with them, and this page is printed from them.\n\n";
    md << kConventions;

    md << "## Summary\n\n";
    md << "| block | channel | direction | TDATA bits | fields |\n";
    md << "|---|---|---|---|---|\n";
    for (const Interface& i : all_interfaces()) {
        auto rows = [&](const std::vector<Channel>& chans, const char* dir) {
            for (const Channel& c : chans) {
                md << "| " << i.title() << " | " << c.name << " | " << dir << " | " << c.tdata_bits << " | ";
                for (std::size_t k = 0; k < c.fields.size(); ++k) md << (k ? " " : "") << c.fields[k].field.name;
                md << " |\n";
            }
        };
        rows(i.inputs, "in");
        rows(i.outputs, "out");
    }
    md << "\n";

    for (const Interface& i : all_interfaces()) {
        md << "## " << i.title() << "\n\n";
        if (!i.note.empty()) md << i.note << "\n\n";
        md << "Request " << i.request_bytes() << " bytes, response " << i.response_bytes()
           << " bytes (TLM data length " << i.request_bytes() + i.response_bytes() << ").\n\n";
        for (const Channel& c : i.inputs) channel_table(md, c, "in");
        for (const Channel& c : i.outputs) channel_table(md, c, "out");
        examples_of(md, i);
    }
    return md.str();
}

}  // namespace mrca::axis
