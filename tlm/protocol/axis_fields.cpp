// Field tables of every block and the generic packer they drive.
#include "tlm/protocol/axis_fields.hpp"

#include <cstdio>
#include <cstring>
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

Wide sign_extend(UWide v, unsigned width, bool is_signed) {
    const UWide mask = (UWide{1} << width) - 1;
    v &= mask;
    if (is_signed && ((v >> (width - 1)) & 1u)) v |= ~mask;
    return static_cast<Wide>(v);
}

// The packer proper works from a flat plan of the channels (every field's
// byte, bit, width and range, worked out once): the typed pack/unpack below
// run for every transaction of the timed model, where walking the tables
// with 128-bit arithmetic was a quarter of the run. Their plans are cached,
// their values stay on the stack and the bytes are written in place.
struct FieldPlan {
    std::size_t byte = 0;   // first byte of the field in the transaction's TDATA
    unsigned bytes = 0;     // whole bytes (span / 8) of a byte-aligned field
    unsigned bit = 0;       // a flag's bit in its byte
    unsigned width = 0;
    bool is_signed = false;
    bool flag = false;
    Wide lo = 0, hi = 0;    // the values that fit
    const Channel* channel = nullptr;
    const PlacedField* field = nullptr;
};
struct Plan {
    std::vector<FieldPlan> fields;
    std::size_t bytes = 0;
};

Plan make_plan(const std::vector<Channel>& channels) {
    Plan plan;
    std::size_t base = 0;  // first byte of the current channel
    for (const Channel& c : channels) {
        for (const PlacedField& p : c.fields) {
            FieldPlan f;
            const unsigned w = p.field.width;
            f.width = w;
            f.is_signed = p.field.is_signed;
            f.flag = p.span % 8 != 0 || p.lsb % 8 != 0;  // only flags are not whole bytes
            f.byte = base + p.lsb / 8;
            f.bit = p.lsb % 8;
            f.bytes = p.span / 8;
            f.lo = p.field.is_signed ? -(Wide{1} << (w - 1)) : Wide{0};
            f.hi = p.field.is_signed ? (Wide{1} << (w - 1)) - 1 : (Wide{1} << w) - 1;
            f.channel = &c;
            f.field = &p;
            if (f.flag && (p.span != 1 || w != 1)) throw std::logic_error("axis: a field that is neither bytes nor a flag");
            plan.fields.push_back(f);
        }
        base += c.bytes();
    }
    plan.bytes = base;
    return plan;
}

// out: plan.bytes bytes, overwritten.
void pack_values(const Plan& plan, const Wide* values, std::size_t count, uint8_t* out) {
    if (count != plan.fields.size()) {
        throw std::invalid_argument("axis: " + std::to_string(count) + " values for " +
                                    std::to_string(plan.fields.size()) + " fields");
    }
    std::memset(out, 0, plan.bytes);
    for (std::size_t k = 0; k < count; ++k) {
        const FieldPlan& f = plan.fields[k];
        const Wide v = values[k];
        if (v < f.lo || v > f.hi) check_range(*f.channel, *f.field, v);  // throws, naming the field
        if (f.flag) {
            if (v != 0) out[f.byte] = static_cast<uint8_t>(out[f.byte] | (1u << f.bit));
            continue;
        }
        uint8_t* p = out + f.byte;
        if (f.bytes == 2) {  // the 16-bit fields, most of them
            const auto w = static_cast<uint16_t>(static_cast<uint64_t>(v));
            p[0] = static_cast<uint8_t>(w);
            p[1] = static_cast<uint8_t>(w >> 8);
            continue;
        }
        // Two's complement of the 128-bit value: its low bytes are the field
        // sign- (or zero-) extended into its pad.
        const UWide u = static_cast<UWide>(v);
        const uint64_t lo = static_cast<uint64_t>(u), hi = static_cast<uint64_t>(u >> 64);
        for (unsigned b = 0; b < f.bytes && b < 8; ++b) p[b] = static_cast<uint8_t>(lo >> (8 * b));
        for (unsigned b = 8; b < f.bytes; ++b) p[b] = static_cast<uint8_t>(hi >> (8 * (b - 8)));
    }
}

// values: plan.fields.size() of them; the size of data was checked by the caller.
void unpack_values(const Plan& plan, const uint8_t* data, Wide* values) {
    for (std::size_t k = 0; k < plan.fields.size(); ++k) {
        const FieldPlan& f = plan.fields[k];
        if (f.flag) {
            values[k] = (data[f.byte] >> f.bit) & 1u;
            continue;
        }
        // Pad bits beyond the width are ignored (PG105), as sign_extend masks.
        const uint8_t* p = data + f.byte;
        if (f.bytes == 2 && f.width == 16) {  // the 16-bit fields, most of them
            const auto w = static_cast<uint16_t>(p[0] | (p[1] << 8));
            values[k] = f.is_signed ? Wide{static_cast<int16_t>(w)} : Wide{w};
            continue;
        }
        uint64_t lo = 0, hi = 0;
        for (unsigned b = 0; b < f.bytes && b < 8; ++b) lo |= uint64_t{p[b]} << (8 * b);
        if (f.width <= 64) {
            const uint64_t mask = f.width == 64 ? ~uint64_t{0} : (uint64_t{1} << f.width) - 1;
            lo &= mask;
            if (f.is_signed && ((lo >> (f.width - 1)) & 1u)) lo |= ~mask;
            values[k] = f.is_signed ? Wide{static_cast<int64_t>(lo)} : Wide{lo};
            continue;
        }
        for (unsigned b = 8; b < f.bytes; ++b) hi |= uint64_t{p[b]} << (8 * (b - 8));
        values[k] = sign_extend((UWide{hi} << 64) | lo, f.width, f.is_signed);
    }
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

// The plans of the block tables, built once (the tables never change) and
// found by pointer identity: the typed functions pass in_of / out_of.
const Plan& plan_of(const std::vector<Channel>& table) {
    struct Plans {
        std::vector<const std::vector<Channel>*> tables;
        std::vector<Plan> plans;
    };
    static const Plans all = [] {
        Plans p;
        for (const Interface& i : all_interfaces()) {
            for (const std::vector<Channel>* t : {&i.inputs, &i.outputs}) {
                p.tables.push_back(t);
                p.plans.push_back(make_plan(*t));
            }
        }
        return p;
    }();
    for (std::size_t k = 0; k < all.tables.size(); ++k)
        if (all.tables[k] == &table) return all.plans[k];
    throw std::logic_error("axis: plan_of a table that is not a block's");
}
// Every unit's plan of one side (`side` = in_of or out_of), indexed by Unit.
std::vector<const Plan*> unit_plans(const std::vector<Channel>& (*side)(Unit)) {
    std::vector<const Plan*> v;
    for (Unit x : {Unit::update_unit, Unit::collision_unit, Unit::cordic_translate, Unit::cordic_rotate,
                   Unit::velocity_selector, Unit::neighbour_select}) {
        const auto k = static_cast<std::size_t>(x);
        if (v.size() <= k) v.resize(k + 1, nullptr);
        v[k] = &plan_of(side(x));
    }
    return v;
}
const Plan& in_plan(Unit u) {
    static const std::vector<const Plan*> plans = unit_plans(in_of);
    return *plans.at(static_cast<std::size_t>(u));
}
const Plan& out_plan(Unit u) {
    static const std::vector<const Plan*> plans = unit_plans(out_of);
    return *plans.at(static_cast<std::size_t>(u));
}

// One beat's values on the stack (the widest table, neighbour_select's
// response, has 9 fields).
constexpr std::size_t kMaxFields = 16;
struct Values {
    Wide v[kMaxFields];
    const Wide& operator[](std::size_t i) const { return v[i]; }
};

Values unpack_checked(const Plan& plan, const uint8_t* data, std::size_t n, const char* what) {
    if (n != plan.bytes) {
        throw std::invalid_argument(std::string("axis: ") + what + " needs " + std::to_string(plan.bytes) +
                                    " TDATA bytes, got " + std::to_string(n));
    }
    if (plan.fields.size() > kMaxFields) throw std::logic_error("axis: a table has more fields than kMaxFields");
    Values f;
    unpack_values(plan, data, f.v);
    return f;
}

template <std::size_t N>
void pack_array(const Plan& plan, const Wide (&values)[N], uint8_t* out) {
    pack_values(plan, values, N, out);
}

template <class T>
Bytes packed(const T& v, const Plan& plan) {
    Bytes out(plan.bytes);
    pack_into(v, out.data());
    return out;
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
    // Indexed by the enum, built once: every pack and unpack asks.
    static const std::vector<const Interface*> by_unit = [] {
        std::vector<const Interface*> v;
        for (const Interface& i : all_interfaces()) {
            const auto k = static_cast<std::size_t>(i.unit);
            if (v.size() <= k) v.resize(k + 1, nullptr);
            v[k] = &i;
        }
        return v;
    }();
    const auto k = static_cast<std::size_t>(unit);
    if (k >= by_unit.size() || by_unit[k] == nullptr) throw std::invalid_argument("axis: unknown unit");
    return *by_unit[k];
}

std::size_t request_bytes(Unit unit) { return interface_of(unit).request_bytes(); }
std::size_t response_bytes(Unit unit) { return interface_of(unit).response_bytes(); }

Bytes pack_fields(const std::vector<Channel>& channels, const std::vector<Wide>& values) {
    const Plan plan = make_plan(channels);
    Bytes out(plan.bytes, 0);
    pack_values(plan, values.data(), values.size(), out.data());
    return out;
}

std::vector<Wide> unpack_fields(const std::vector<Channel>& channels, const uint8_t* data, std::size_t n) {
    check_size(channels, n, "unpack");
    const Plan plan = make_plan(channels);
    std::vector<Wide> values(plan.fields.size());
    unpack_values(plan, data, values.data());
    return values;
}

// --- typed packing ------------------------------------------------------------------

void pack_into(const golden::UpdateUnitIn& v, uint8_t* out) {
    const Wide f[] = {v.x.raw(), v.y.raw(), v.vx.raw(), v.vy.raw(), v.ax.raw(), v.ay.raw(), v.t};
    pack_array(in_plan(Unit::update_unit), f, out);
}
void pack_into(const golden::UpdateUnitOut& v, uint8_t* out) {
    const Wide f[] = {v.xnew.raw(), v.ynew.raw(), v.vxnew.raw(), v.vynew.raw(), b(v.overflow)};
    pack_array(out_plan(Unit::update_unit), f, out);
}
void pack_into(const golden::CollisionUnitIn& v, uint8_t* out) {
    const Wide f[] = {v.x1.raw(), v.y1.raw(), v.vx1.raw(), v.vy1.raw(), v.x2.raw(),
                      v.y2.raw(), v.vx2.raw(), v.vy2.raw(), v.r2.raw()};
    pack_array(in_plan(Unit::collision_unit), f, out);
}
void pack_into(const golden::CollisionUnitOut& v, uint8_t* out) {
    const Wide f[] = {v.r_sq,         v.vab_sq,       v.dot,           v.dot_sq,
                      v.lhs,          v.rhs,          b(v.in_cone),    b(v.overlap),
                      b(v.approaching), b(v.within_horizon), b(v.collision)};
    pack_array(out_plan(Unit::collision_unit), f, out);
}
void pack_into(const CordicTranslateIn& v, uint8_t* out) {
    const Wide f[] = {v.x.raw(), v.y.raw()};
    pack_array(in_plan(Unit::cordic_translate), f, out);
}
void pack_into(const golden::CordicTranslateOut& v, uint8_t* out) {
    const Wide f[] = {v.magnitude.raw(), v.phase.raw(), b(v.overflow)};
    pack_array(out_plan(Unit::cordic_translate), f, out);
}
void pack_into(const CordicRotateIn& v, uint8_t* out) {
    const Wide f[] = {v.x.raw(), v.y.raw(), v.phase.raw()};
    pack_array(in_plan(Unit::cordic_rotate), f, out);
}
void pack_into(const golden::CordicRotateOut& v, uint8_t* out) {
    const Wide f[] = {v.x.raw(), v.y.raw(), b(v.overflow)};
    pack_array(out_plan(Unit::cordic_rotate), f, out);
}
void pack_into(const golden::VelocitySelectorIn& v, uint8_t* out) {
    const Wide f[] = {v.vx.raw(), v.vy.raw(), v.speed.raw(), v.phase.raw(), v.index};
    pack_array(in_plan(Unit::velocity_selector), f, out);
}
void pack_into(const golden::VelocitySelectorOut& v, uint8_t* out) {
    const Wide f[] = {v.vx.raw(), v.vy.raw(), b(v.overflow), b(v.valid)};
    pack_array(out_plan(Unit::velocity_selector), f, out);
}

Bytes pack(const golden::UpdateUnitIn& v) { return packed(v, in_plan(Unit::update_unit)); }
Bytes pack(const golden::UpdateUnitOut& v) { return packed(v, out_plan(Unit::update_unit)); }
Bytes pack(const golden::CollisionUnitIn& v) { return packed(v, in_plan(Unit::collision_unit)); }
Bytes pack(const golden::CollisionUnitOut& v) { return packed(v, out_plan(Unit::collision_unit)); }
Bytes pack(const CordicTranslateIn& v) { return packed(v, in_plan(Unit::cordic_translate)); }
Bytes pack(const golden::CordicTranslateOut& v) { return packed(v, out_plan(Unit::cordic_translate)); }
Bytes pack(const CordicRotateIn& v) { return packed(v, in_plan(Unit::cordic_rotate)); }
Bytes pack(const golden::CordicRotateOut& v) { return packed(v, out_plan(Unit::cordic_rotate)); }
Bytes pack(const golden::VelocitySelectorIn& v) { return packed(v, in_plan(Unit::velocity_selector)); }
Bytes pack(const golden::VelocitySelectorOut& v) { return packed(v, out_plan(Unit::velocity_selector)); }

std::string neighbour_slots_problem(const golden::NeighbourSelectParams& p) {
    const uint16_t k = p.max_neighbours;
    if (golden::selects_all(p) || (k >= 1 && k <= kNeighbourSlots)) return {};
    return (k == 0 ? std::string("\"all\" with a neighbour_radius") : std::to_string(k)) +
           ": the neighbour-selection block keeps at most " + std::to_string(kNeighbourSlots) + " neighbours; set 1.." +
           std::to_string(kNeighbourSlots);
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
    const auto f = unpack_checked(in_plan(Unit::update_unit), data, n, "update_unit request");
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
    const auto f = unpack_checked(out_plan(Unit::update_unit), data, n, "update_unit response");
    golden::UpdateUnitOut v;
    v.xnew = q(f[0]);
    v.ynew = q(f[1]);
    v.vxnew = q(f[2]);
    v.vynew = q(f[3]);
    v.overflow = f[4] != 0;
    return v;
}
golden::CollisionUnitIn unpack_collision_unit_in(const uint8_t* data, std::size_t n) {
    const auto f = unpack_checked(in_plan(Unit::collision_unit), data, n, "collision_unit request");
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
    const auto f = unpack_checked(out_plan(Unit::collision_unit), data, n, "collision_unit response");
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
    const auto f = unpack_checked(in_plan(Unit::cordic_translate), data, n, "cordic translate request");
    return {f14(f[0]), f14(f[1])};
}
golden::CordicTranslateOut unpack_cordic_translate_out(const uint8_t* data, std::size_t n) {
    const auto f = unpack_checked(out_plan(Unit::cordic_translate), data, n, "cordic translate response");
    golden::CordicTranslateOut v;
    v.magnitude = f14(f[0]);
    v.phase = f13(f[1]);
    v.overflow = f[2] != 0;
    return v;
}
CordicRotateIn unpack_cordic_rotate_in(const uint8_t* data, std::size_t n) {
    const auto f = unpack_checked(in_plan(Unit::cordic_rotate), data, n, "cordic rotate request");
    return {f14(f[0]), f14(f[1]), f13(f[2])};
}
golden::CordicRotateOut unpack_cordic_rotate_out(const uint8_t* data, std::size_t n) {
    const auto f = unpack_checked(out_plan(Unit::cordic_rotate), data, n, "cordic rotate response");
    golden::CordicRotateOut v;
    v.x = f14(f[0]);
    v.y = f14(f[1]);
    v.overflow = f[2] != 0;
    return v;
}
golden::VelocitySelectorIn unpack_velocity_selector_in(const uint8_t* data, std::size_t n) {
    const auto f = unpack_checked(in_plan(Unit::velocity_selector), data, n, "velocity_selector request");
    golden::VelocitySelectorIn v;
    v.vx = q(f[0]);
    v.vy = q(f[1]);
    v.speed = f14(f[2]);
    v.phase = f13(f[3]);
    v.index = static_cast<uint16_t>(f[4]);
    return v;
}
golden::VelocitySelectorOut unpack_velocity_selector_out(const uint8_t* data, std::size_t n) {
    const auto f = unpack_checked(out_plan(Unit::velocity_selector), data, n, "velocity_selector response");
    golden::VelocitySelectorOut v;
    v.vx = q(f[0]);
    v.vy = q(f[1]);
    v.overflow = f[2] != 0;
    v.valid = f[3] != 0;
    return v;
}

NeighbourSelectRobotIn unpack_neighbour_select_in(const uint8_t* data, std::size_t n) {
    const auto f = unpack_checked(in_plan(Unit::neighbour_select), data, n, "neighbour_select request");
    NeighbourSelectRobotIn v;
    v.position = {q(f[0]), q(f[1])};
    v.params.max_neighbours = static_cast<uint16_t>(f[2]);
    v.params.limit_radius = f[4] == 0;
    v.params.radius = v.params.limit_radius ? q(f[3]) : Q5_11{};
    return v;
}
golden::NeighbourList unpack_neighbour_select_out(const uint8_t* data, std::size_t n) {
    const auto f = unpack_checked(out_plan(Unit::neighbour_select), data, n, "neighbour_select response");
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
