// Field tables of every block and the generic packer they drive.
#include "tlm/protocol/axis_fields.hpp"

#include <cstdio>
#include <sstream>
#include <stdexcept>
#include <utility>

namespace mrca::axis {

const char* to_string(Unit unit) {
    switch (unit) {
        case Unit::update_unit: return "update_unit";
        case Unit::collision_unit: return "collision_unit";
        case Unit::cordic_translate: return "cordic_translate";
        case Unit::cordic_rotate: return "cordic_rotate";
        case Unit::velocity_selector: return "velocity_selector";
        case Unit::neighbour_select: break;
    }
    return "neighbour_select";
}
namespace {

using fixed::Wide;
using UWide = unsigned __int128;

unsigned round_up_to_byte(unsigned bits) { return (bits + 7u) / 8u * 8u; }

bool is_flag(const Field& f) { return f.width == 1 && !f.is_signed; }

// --- the tables ---------------------------------------------------------------

Field s16(const char* name, const char* format) { return {name, 16, true, format}; }
Field u16(const char* name, const char* format) { return {name, 16, false, format}; }
Field flag(const char* name, const char* meaning) { return {name, 1, false, meaning}; }

std::vector<Interface> build_interfaces() {
    std::vector<Interface> all;

    all.push_back({Unit::update_unit, "update_unit", "",
                   {make_channel("s_axis_state",
                                 {s16("x", "Q5.11 m"), s16("y", "Q5.11 m"), s16("vx", "Q5.11 m/s"),
                                  s16("vy", "Q5.11 m/s"), s16("ax", "Q5.11 m/s^2"), s16("ay", "Q5.11 m/s^2"),
                                  u16("t", "unsigned, t_frac_bits fractional bits, s")})},
                   {make_channel("m_axis_prediction",
                                 {s16("xnew", "Q5.11 m"), s16("ynew", "Q5.11 m"), s16("vxnew", "Q5.11 m/s"),
                                  s16("vynew", "Q5.11 m/s"), flag("overflow", "a result saturated")})}});

    all.push_back(
        {Unit::collision_unit, "collision_unit", "",
         {make_channel("s_axis_pair",
                       {s16("x1", "Q5.11 m"), s16("y1", "Q5.11 m"), s16("vx1", "Q5.11 m/s"),
                        s16("vy1", "Q5.11 m/s"), s16("x2", "Q5.11 m"), s16("y2", "Q5.11 m"),
                        s16("vx2", "Q5.11 m/s"), s16("vy2", "Q5.11 m/s"),
                        {"r2", 32, false, "Q10.22 m^2, squared combined radius"}})},
         {make_channel("m_axis_result",
                       {{"r_sq", 34, false, "Q10.22 m^2"},
                        {"vab_sq", 34, false, "Q10.22 (m/s)^2"},
                        {"dot", 35, true, "Q10.22 m^2/s"},
                        {"dot_sq", 68, false, "Q20.44"},
                        {"lhs", 68, false, "Q20.44, r_sq*vab_sq - dot_sq (>= 0)"},
                        {"rhs", 66, false, "Q20.44, vab_sq*r2"},
                        flag("in_cone", "lhs < rhs"),
                        flag("overlap", "r_sq < r2"),
                        flag("approaching", "dot < 0"),
                        flag("within_horizon", "-dot <= tau*vab_sq"),
                        flag("collision", "decision under the unit's policy")})}});

    const Channel cartesian =
        make_channel("s_axis_cartesian", {s16("x", "Fix16_14 (1QN), [-1, 1]"), s16("y", "Fix16_14 (1QN), [-1, 1]")});
    all.push_back({Unit::cordic_translate, "cordic", "translate",
                   {cartesian},
                   {make_channel("m_axis_dout",
                                 {s16("magnitude", "Fix16_14, gain compensated"),
                                  s16("phase", "Fix16_13 (2QN) rad, [-pi, pi]"),
                                  flag("overflow", "magnitude saturated (mrca addition to PG105)")})}});
    all.push_back({Unit::cordic_rotate, "cordic", "rotate",
                   {cartesian, make_channel("s_axis_phase", {s16("phase", "Fix16_13 (2QN) rad, [-pi, pi]")})},
                   {make_channel("m_axis_dout",
                                 {s16("x", "Fix16_14"), s16("y", "Fix16_14"),
                                  flag("overflow", "a result saturated (mrca addition to PG105)")})}});

    all.push_back({Unit::velocity_selector, "velocity_selector", "",
                   {make_channel("s_axis_candidate",
                                 {s16("vx", "Q5.11 m/s, thesis mode (rvo: ignored)"),
                                  s16("vy", "Q5.11 m/s, thesis mode (rvo: ignored)"),
                                  s16("speed", "Fix16_14 m/s, [0, 1], rvo mode (thesis: ignored)"),
                                  s16("phase", "Fix16_13 rad, [-pi, pi], rvo mode (thesis: ignored)"),
                                  u16("index", "unsigned, rvo candidate index (thesis: ignored)")})},
                   {make_channel("m_axis_velocity",
                                 {s16("vx", "Q5.11 m/s"), s16("vy", "Q5.11 m/s"),
                                  flag("overflow", "saturated at the CORDIC boundary or in a result"),
                                  flag("valid", "0: rvo index beyond the table")})}});

    std::vector<Field> nbr_out = {u16("count", "unsigned, neighbours in the list, 0..8")};
    for (std::size_t s = 0; s < kNeighbourSlots; ++s) {
        nbr_out.push_back({"id" + std::to_string(s), 16, false,
                           s == 0 ? "unsigned, robot id of the nearest neighbour; 0 beyond count"
                                  : "unsigned, robot id of neighbour " + std::to_string(s) + "; 0 beyond count"});
    }
    all.push_back({Unit::neighbour_select, "neighbour_select", "",
                   {make_channel("s_axis_robot",
                                 {s16("x", "Q5.11 m"), s16("y", "Q5.11 m"),
                                  u16("max_neighbours", "unsigned, k; 0: all (the RTL keeps 8)"),
                                  {"neighbour_radius", 15, false, "Q5.11 m, [0, 16); ignored when radius_none"},
                                  flag("radius_none", "1: no radius, every robot in range")})},
                   {make_channel("m_axis_neighbours", nbr_out)},
                   "Packets, not single beats: the request is one `s_axis_robot` beat per robot of the step "
                   "(robot id = place in the packet, TLAST on the last; every beat carries the same parameters, "
                   "the RTL reads the first beat's), the response one `m_axis_neighbours` beat per robot, in "
                   "robot order (TUSER = robot id, TLAST on the last). The byte counts below are one beat of "
                   "each. docs/rtl_neighbour_select.md has the timing."});
    return all;
}

// --- generic packing ----------------------------------------------------------

std::size_t total_bytes(const std::vector<Channel>& channels) {
    std::size_t n = 0;
    for (const Channel& c : channels) n += c.bytes();
    return n;
}

std::size_t total_fields(const std::vector<Channel>& channels) {
    std::size_t n = 0;
    for (const Channel& c : channels) n += c.fields.size();
    return n;
}

void check_range(const Channel& c, const PlacedField& p, Wide v) {
    const unsigned w = p.field.width;
    const Wide lo = p.field.is_signed ? -(Wide{1} << (w - 1)) : Wide{0};
    const Wide hi = p.field.is_signed ? (Wide{1} << (w - 1)) - 1 : (Wide{1} << w) - 1;
    if (v < lo || v > hi) {
        throw std::out_of_range("axis: value " + fixed::to_string(v) + " does not fit field " + c.name + "." +
                                p.field.name + " (" + std::to_string(w) + " bits, " +
                                (p.field.is_signed ? "signed" : "unsigned") + ")");
    }
}

// Writes the low `bits` bits of v at bit position lsb of the byte array.
void put_bits(uint8_t* out, unsigned lsb, unsigned bits, UWide v) {
    // Whole bytes at a time where the field is byte aligned (every field but
    // the flags): this runs for every transaction of the timed model.
    unsigned i = 0;
    if (lsb % 8 == 0) {
        for (; i + 8 <= bits; i += 8) out[(lsb + i) / 8] = static_cast<uint8_t>(out[(lsb + i) / 8] | static_cast<uint8_t>(v >> i));
    }
    for (; i < bits; ++i) {
        const unsigned pos = lsb + i;
        if ((v >> i) & 1u) out[pos / 8] = static_cast<uint8_t>(out[pos / 8] | (1u << (pos % 8)));
    }
}
UWide get_bits(const uint8_t* in, unsigned lsb, unsigned bits) {
    UWide v = 0;
    unsigned i = 0;
    if (lsb % 8 == 0) {
        for (; i + 8 <= bits; i += 8) v |= UWide{in[(lsb + i) / 8]} << i;
    }
    for (; i < bits; ++i) {
        const unsigned pos = lsb + i;
        if ((in[pos / 8] >> (pos % 8)) & 1u) v |= UWide{1} << i;
    }
    return v;
}

Wide sign_extend(UWide v, unsigned width, bool is_signed) {
    const UWide mask = (UWide{1} << width) - 1;
    v &= mask;
    if (is_signed && ((v >> (width - 1)) & 1u)) v |= ~mask;
    return static_cast<Wide>(v);
}

void check_size(const std::vector<Channel>& channels, std::size_t n, const char* what) {
    const std::size_t want = total_bytes(channels);
    if (n != want) {
        throw std::invalid_argument(std::string("axis: ") + what + " needs " + std::to_string(want) +
                                    " TDATA bytes, got " + std::to_string(n));
    }
}

// --- the structs as value lists -------------------------------------------------

using fixed::Fix16_13;
using fixed::Fix16_14;
using fixed::Q10_22;
using fixed::Q5_11;

Wide b(bool v) { return v ? 1 : 0; }
// Raw values of fields come back range-checked by their width, so the
// narrowing casts below are exact.
Q5_11 q(Wide v) { return Q5_11::from_raw(static_cast<int16_t>(v)); }
Fix16_14 f14(Wide v) { return Fix16_14::from_raw(static_cast<int16_t>(v)); }
Fix16_13 f13(Wide v) { return Fix16_13::from_raw(static_cast<int16_t>(v)); }

const std::vector<Channel>& in_of(Unit u) { return interface_of(u).inputs; }
const std::vector<Channel>& out_of(Unit u) { return interface_of(u).outputs; }

std::vector<Wide> unpack_checked(const std::vector<Channel>& channels, const uint8_t* data, std::size_t n,
                                 const std::string& what) {
    check_size(channels, n, what.c_str());
    return unpack_fields(channels, data, n);
}

}  // namespace

// --- layout ----------------------------------------------------------------------

Channel make_channel(std::string name, const std::vector<Field>& fields) {
    Channel c;
    c.name = std::move(name);
    unsigned pos = 0;
    bool in_flag_run = false;
    for (const Field& f : fields) {
        if (f.width == 0 || f.width > 127) throw std::invalid_argument("axis: bad width of field " + f.name);
        PlacedField p{f, 0, 0};
        if (is_flag(f)) {
            // A flag continues the current run while its byte has room.
            if (!in_flag_run || pos % 8 == 0) pos = round_up_to_byte(pos);
            p.lsb = pos;
            p.span = 1;
            pos += 1;
            in_flag_run = true;
        } else {
            pos = round_up_to_byte(pos);
            p.lsb = pos;
            p.span = round_up_to_byte(f.width);
            pos += p.span;
            in_flag_run = false;
        }
        c.fields.push_back(p);
    }
    c.tdata_bits = round_up_to_byte(pos);
    return c;
}

std::size_t Interface::request_bytes() const { return total_bytes(inputs); }
std::size_t Interface::response_bytes() const { return total_bytes(outputs); }
std::string Interface::title() const { return function.empty() ? block : block + " " + function; }

const std::vector<Interface>& all_interfaces() {
    static const std::vector<Interface> all = build_interfaces();
    return all;
}

const Interface& interface_of(Unit unit) {
    for (const Interface& i : all_interfaces()) {
        if (i.unit == unit) return i;
    }
    throw std::invalid_argument("axis: unknown unit");
}

std::size_t request_bytes(Unit unit) { return interface_of(unit).request_bytes(); }
std::size_t response_bytes(Unit unit) { return interface_of(unit).response_bytes(); }

Bytes pack_fields(const std::vector<Channel>& channels, const std::vector<Wide>& values) {
    if (values.size() != total_fields(channels)) {
        throw std::invalid_argument("axis: " + std::to_string(values.size()) + " values for " +
                                    std::to_string(total_fields(channels)) + " fields");
    }
    Bytes out(total_bytes(channels), 0);
    std::size_t k = 0;
    std::size_t base = 0;  // first byte of the current channel
    for (const Channel& c : channels) {
        for (const PlacedField& p : c.fields) {
            const Wide v = values[k++];
            check_range(c, p, v);
            // Two's complement of the 128-bit value: its low `span` bits are
            // the field sign- (or zero-) extended into its pad.
            put_bits(out.data() + base, p.lsb, p.span, static_cast<UWide>(v));
        }
        base += c.bytes();
    }
    return out;
}

std::vector<Wide> unpack_fields(const std::vector<Channel>& channels, const uint8_t* data, std::size_t n) {
    check_size(channels, n, "unpack");
    std::vector<Wide> values;
    values.reserve(total_fields(channels));
    std::size_t base = 0;
    for (const Channel& c : channels) {
        for (const PlacedField& p : c.fields) {
            values.push_back(sign_extend(get_bits(data + base, p.lsb, p.field.width), p.field.width,
                                         p.field.is_signed));
        }
        base += c.bytes();
    }
    return values;
}

// --- typed packing ------------------------------------------------------------------

Bytes pack(const golden::UpdateUnitIn& v) {
    return pack_fields(in_of(Unit::update_unit),
                       {v.x.raw(), v.y.raw(), v.vx.raw(), v.vy.raw(), v.ax.raw(), v.ay.raw(), v.t});
}
Bytes pack(const golden::UpdateUnitOut& v) {
    return pack_fields(out_of(Unit::update_unit),
                       {v.xnew.raw(), v.ynew.raw(), v.vxnew.raw(), v.vynew.raw(), b(v.overflow)});
}
Bytes pack(const golden::CollisionUnitIn& v) {
    return pack_fields(in_of(Unit::collision_unit), {v.x1.raw(), v.y1.raw(), v.vx1.raw(), v.vy1.raw(), v.x2.raw(),
                                                     v.y2.raw(), v.vx2.raw(), v.vy2.raw(), v.r2.raw()});
}
Bytes pack(const golden::CollisionUnitOut& v) {
    return pack_fields(out_of(Unit::collision_unit),
                       {v.r_sq, v.vab_sq, v.dot, v.dot_sq, v.lhs, v.rhs, b(v.in_cone), b(v.overlap),
                        b(v.approaching), b(v.within_horizon), b(v.collision)});
}
Bytes pack(const CordicTranslateIn& v) { return pack_fields(in_of(Unit::cordic_translate), {v.x.raw(), v.y.raw()}); }
Bytes pack(const golden::CordicTranslateOut& v) {
    return pack_fields(out_of(Unit::cordic_translate), {v.magnitude.raw(), v.phase.raw(), b(v.overflow)});
}
Bytes pack(const CordicRotateIn& v) {
    return pack_fields(in_of(Unit::cordic_rotate), {v.x.raw(), v.y.raw(), v.phase.raw()});
}
Bytes pack(const golden::CordicRotateOut& v) {
    return pack_fields(out_of(Unit::cordic_rotate), {v.x.raw(), v.y.raw(), b(v.overflow)});
}
Bytes pack(const golden::VelocitySelectorIn& v) {
    return pack_fields(in_of(Unit::velocity_selector),
                       {v.vx.raw(), v.vy.raw(), v.speed.raw(), v.phase.raw(), v.index});
}
Bytes pack(const golden::VelocitySelectorOut& v) {
    return pack_fields(out_of(Unit::velocity_selector), {v.vx.raw(), v.vy.raw(), b(v.overflow), b(v.valid)});
}

Bytes pack(const NeighbourSelectRobotIn& v) {
    const golden::NeighbourSelectParams& p = v.params;
    return pack_fields(in_of(Unit::neighbour_select),
                       {v.position.x.raw(), v.position.y.raw(), p.max_neighbours, p.limit_radius ? p.radius.raw() : 0,
                        b(!p.limit_radius)});
}
Bytes pack(const golden::NeighbourList& v) {
    if (v.count() > kNeighbourSlots) {
        throw std::out_of_range("axis: " + std::to_string(v.count()) + " neighbours do not fit the " +
                                std::to_string(kNeighbourSlots) + " slots of m_axis_neighbours");
    }
    std::vector<Wide> values(1 + kNeighbourSlots, 0);
    values[0] = static_cast<Wide>(v.count());
    for (std::size_t s = 0; s < v.count(); ++s) values[1 + s] = v.ids[s];
    return pack_fields(out_of(Unit::neighbour_select), values);
}

golden::UpdateUnitIn unpack_update_unit_in(const uint8_t* data, std::size_t n) {
    const auto f = unpack_checked(in_of(Unit::update_unit), data, n, "update_unit request");
    golden::UpdateUnitIn v;
    v.x = q(f[0]);
    v.y = q(f[1]);
    v.vx = q(f[2]);
    v.vy = q(f[3]);
    v.ax = q(f[4]);
    v.ay = q(f[5]);
    v.t = static_cast<uint16_t>(f[6]);
    return v;
}
golden::UpdateUnitOut unpack_update_unit_out(const uint8_t* data, std::size_t n) {
    const auto f = unpack_checked(out_of(Unit::update_unit), data, n, "update_unit response");
    golden::UpdateUnitOut v;
    v.xnew = q(f[0]);
    v.ynew = q(f[1]);
    v.vxnew = q(f[2]);
    v.vynew = q(f[3]);
    v.overflow = f[4] != 0;
    return v;
}
golden::CollisionUnitIn unpack_collision_unit_in(const uint8_t* data, std::size_t n) {
    const auto f = unpack_checked(in_of(Unit::collision_unit), data, n, "collision_unit request");
    golden::CollisionUnitIn v;
    v.x1 = q(f[0]);
    v.y1 = q(f[1]);
    v.vx1 = q(f[2]);
    v.vy1 = q(f[3]);
    v.x2 = q(f[4]);
    v.y2 = q(f[5]);
    v.vx2 = q(f[6]);
    v.vy2 = q(f[7]);
    v.r2 = Q10_22::from_raw(static_cast<uint32_t>(f[8]));
    return v;
}
golden::CollisionUnitOut unpack_collision_unit_out(const uint8_t* data, std::size_t n) {
    const auto f = unpack_checked(out_of(Unit::collision_unit), data, n, "collision_unit response");
    golden::CollisionUnitOut v;
    v.r_sq = static_cast<int64_t>(f[0]);
    v.vab_sq = static_cast<int64_t>(f[1]);
    v.dot = static_cast<int64_t>(f[2]);
    v.dot_sq = f[3];
    v.lhs = f[4];
    v.rhs = f[5];
    v.in_cone = f[6] != 0;
    v.overlap = f[7] != 0;
    v.approaching = f[8] != 0;
    v.within_horizon = f[9] != 0;
    v.collision = f[10] != 0;
    return v;
}
CordicTranslateIn unpack_cordic_translate_in(const uint8_t* data, std::size_t n) {
    const auto f = unpack_checked(in_of(Unit::cordic_translate), data, n, "cordic translate request");
    return {f14(f[0]), f14(f[1])};
}
golden::CordicTranslateOut unpack_cordic_translate_out(const uint8_t* data, std::size_t n) {
    const auto f = unpack_checked(out_of(Unit::cordic_translate), data, n, "cordic translate response");
    golden::CordicTranslateOut v;
    v.magnitude = f14(f[0]);
    v.phase = f13(f[1]);
    v.overflow = f[2] != 0;
    return v;
}
CordicRotateIn unpack_cordic_rotate_in(const uint8_t* data, std::size_t n) {
    const auto f = unpack_checked(in_of(Unit::cordic_rotate), data, n, "cordic rotate request");
    return {f14(f[0]), f14(f[1]), f13(f[2])};
}
golden::CordicRotateOut unpack_cordic_rotate_out(const uint8_t* data, std::size_t n) {
    const auto f = unpack_checked(out_of(Unit::cordic_rotate), data, n, "cordic rotate response");
    golden::CordicRotateOut v;
    v.x = f14(f[0]);
    v.y = f14(f[1]);
    v.overflow = f[2] != 0;
    return v;
}
golden::VelocitySelectorIn unpack_velocity_selector_in(const uint8_t* data, std::size_t n) {
    const auto f = unpack_checked(in_of(Unit::velocity_selector), data, n, "velocity_selector request");
    golden::VelocitySelectorIn v;
    v.vx = q(f[0]);
    v.vy = q(f[1]);
    v.speed = f14(f[2]);
    v.phase = f13(f[3]);
    v.index = static_cast<uint16_t>(f[4]);
    return v;
}
golden::VelocitySelectorOut unpack_velocity_selector_out(const uint8_t* data, std::size_t n) {
    const auto f = unpack_checked(out_of(Unit::velocity_selector), data, n, "velocity_selector response");
    golden::VelocitySelectorOut v;
    v.vx = q(f[0]);
    v.vy = q(f[1]);
    v.overflow = f[2] != 0;
    v.valid = f[3] != 0;
    return v;
}

NeighbourSelectRobotIn unpack_neighbour_select_in(const uint8_t* data, std::size_t n) {
    const auto f = unpack_checked(in_of(Unit::neighbour_select), data, n, "neighbour_select request");
    NeighbourSelectRobotIn v;
    v.position = {q(f[0]), q(f[1])};
    v.params.max_neighbours = static_cast<uint16_t>(f[2]);
    v.params.limit_radius = f[4] == 0;
    v.params.radius = v.params.limit_radius ? q(f[3]) : Q5_11{};
    return v;
}
golden::NeighbourList unpack_neighbour_select_out(const uint8_t* data, std::size_t n) {
    const auto f = unpack_checked(out_of(Unit::neighbour_select), data, n, "neighbour_select response");
    if (f[0] > static_cast<Wide>(kNeighbourSlots)) {
        throw std::invalid_argument("axis: neighbour_select count " + fixed::to_string(f[0]) + " exceeds " +
                                    std::to_string(kNeighbourSlots) + " slots");
    }
    golden::NeighbourList v;
    for (Wide s = 0; s < f[0]; ++s) v.ids.push_back(static_cast<uint16_t>(f[1 + static_cast<std::size_t>(s)]));
    return v;
}

std::string tdata_hex(const uint8_t* data, std::size_t n) {
    std::string s = "0x";
    for (std::size_t i = n; i-- > 0;) {
        char buf[3];
        std::snprintf(buf, sizeof buf, "%02x", data[i]);
        s += buf;
        if (i > 0 && i % 2 == 0) s += '_';
    }
    return s;
}

}  // namespace mrca::axis
