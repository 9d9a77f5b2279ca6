// TDATA field tables: every block's packing round-trips over seeded random
// values with the extremes, fields sit at the documented bits (PG105 style),
// pads are sign/zero extended, and bad values or sizes are refused.
#include <gtest/gtest.h>

#include <cstring>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "tlm/protocol/axis_fields.hpp"

using namespace mrca;
using namespace mrca::axis;
using fixed::Fix16_13;
using fixed::Fix16_14;
using fixed::Q10_22;
using fixed::Q5_11;
using fixed::Wide;

namespace {

constexpr int kVectors = 10000;

// A raw value of a field: uniform over its range, but one draw in four is an
// extreme (min, max, 0, -1 or 1), so the edges are always covered.
Wide random_raw(std::mt19937_64& rng, unsigned width, bool is_signed) {
    const Wide lo = is_signed ? -(Wide{1} << (width - 1)) : 0;
    const Wide hi = is_signed ? (Wide{1} << (width - 1)) - 1 : (Wide{1} << width) - 1;
    std::uniform_int_distribution<int> pick(0, 11);
    switch (pick(rng)) {
        case 0: return lo;
        case 1: return hi;
        case 2: return 0;
        default: break;
    }
    if (width == 1) return static_cast<Wide>(rng() & 1u);
    const auto span = static_cast<unsigned __int128>(hi - lo);
    unsigned __int128 r = (static_cast<unsigned __int128>(rng()) << 64) | rng();
    if (span != ~static_cast<unsigned __int128>(0)) r %= span + 1;
    return lo + static_cast<Wide>(r);
}

int16_t r16(std::mt19937_64& rng) { return static_cast<int16_t>(random_raw(rng, 16, true)); }
Q5_11 rq(std::mt19937_64& rng) { return Q5_11::from_raw(r16(rng)); }
bool rb(std::mt19937_64& rng) { return (rng() & 1u) != 0; }

bool same(const golden::UpdateUnitIn& a, const golden::UpdateUnitIn& b) {
    return a.x == b.x && a.y == b.y && a.vx == b.vx && a.vy == b.vy && a.ax == b.ax && a.ay == b.ay && a.t == b.t;
}
bool same(const golden::UpdateUnitOut& a, const golden::UpdateUnitOut& b) {
    return a.xnew == b.xnew && a.ynew == b.ynew && a.vxnew == b.vxnew && a.vynew == b.vynew &&
           a.overflow == b.overflow;
}
bool same(const golden::CollisionUnitIn& a, const golden::CollisionUnitIn& b) {
    return a.x1 == b.x1 && a.y1 == b.y1 && a.vx1 == b.vx1 && a.vy1 == b.vy1 && a.x2 == b.x2 && a.y2 == b.y2 &&
           a.vx2 == b.vx2 && a.vy2 == b.vy2 && a.r2 == b.r2;
}
bool same(const golden::CollisionUnitOut& a, const golden::CollisionUnitOut& b) {
    return a.r_sq == b.r_sq && a.vab_sq == b.vab_sq && a.dot == b.dot && a.dot_sq == b.dot_sq && a.lhs == b.lhs &&
           a.rhs == b.rhs && a.in_cone == b.in_cone && a.overlap == b.overlap && a.approaching == b.approaching &&
           a.within_horizon == b.within_horizon && a.collision == b.collision;
}
bool same(const CordicTranslateIn& a, const CordicTranslateIn& b) { return a.x == b.x && a.y == b.y; }
bool same(const golden::CordicTranslateOut& a, const golden::CordicTranslateOut& b) {
    return a.magnitude == b.magnitude && a.phase == b.phase && a.overflow == b.overflow;
}
bool same(const CordicRotateIn& a, const CordicRotateIn& b) { return a.x == b.x && a.y == b.y && a.phase == b.phase; }
bool same(const golden::CordicRotateOut& a, const golden::CordicRotateOut& b) {
    return a.x == b.x && a.y == b.y && a.overflow == b.overflow;
}
bool same(const golden::VelocitySelectorIn& a, const golden::VelocitySelectorIn& b) {
    return a.vx == b.vx && a.vy == b.vy && a.speed == b.speed && a.phase == b.phase && a.index == b.index;
}
bool same(const golden::VelocitySelectorOut& a, const golden::VelocitySelectorOut& b) {
    return a.vx == b.vx && a.vy == b.vy && a.overflow == b.overflow && a.valid == b.valid;
}

// Packs v, checks the size against the table, unpacks and compares.
template <class T, class Unpack>
void expect_round_trip(const T& v, std::size_t bytes, Unpack unpack, int i) {
    const Bytes b = pack(v);
    ASSERT_EQ(b.size(), bytes) << "vector " << i;
    ASSERT_TRUE(same(unpack(b.data(), b.size()), v)) << "vector " << i << " tdata " << tdata_hex(b.data(), b.size());
}

// Bit `bit` of a byte vector.
bool bit_of(const Bytes& b, unsigned bit) { return (b[bit / 8] >> (bit % 8)) & 1u; }

}  // namespace

TEST(AxisFields, UpdateUnitRequestAndResponseRoundTripOver10000RandomVectorsWithExtremes) {
    std::mt19937_64 rng(101);
    for (int i = 0; i < kVectors; ++i) {
        golden::UpdateUnitIn in;
        in.x = rq(rng), in.y = rq(rng), in.vx = rq(rng), in.vy = rq(rng), in.ax = rq(rng), in.ay = rq(rng);
        in.t = static_cast<uint16_t>(random_raw(rng, 16, false));
        expect_round_trip(in, 14, unpack_update_unit_in, i);
        golden::UpdateUnitOut out;
        out.xnew = rq(rng), out.ynew = rq(rng), out.vxnew = rq(rng), out.vynew = rq(rng), out.overflow = rb(rng);
        expect_round_trip(out, 9, unpack_update_unit_out, i);
    }
}

TEST(AxisFields, CollisionUnitRequestAndResponseRoundTripOver10000RandomVectorsWithExtremes) {
    std::mt19937_64 rng(202);
    for (int i = 0; i < kVectors; ++i) {
        golden::CollisionUnitIn in;
        in.x1 = rq(rng), in.y1 = rq(rng), in.vx1 = rq(rng), in.vy1 = rq(rng);
        in.x2 = rq(rng), in.y2 = rq(rng), in.vx2 = rq(rng), in.vy2 = rq(rng);
        in.r2 = Q10_22::from_raw(static_cast<uint32_t>(random_raw(rng, 32, false)));
        expect_round_trip(in, 20, unpack_collision_unit_in, i);
        golden::CollisionUnitOut out;
        out.r_sq = static_cast<int64_t>(random_raw(rng, 34, false));
        out.vab_sq = static_cast<int64_t>(random_raw(rng, 34, false));
        out.dot = static_cast<int64_t>(random_raw(rng, 35, true));
        out.dot_sq = random_raw(rng, 68, false);
        out.lhs = random_raw(rng, 68, false);
        out.rhs = random_raw(rng, 66, false);
        out.in_cone = rb(rng), out.overlap = rb(rng), out.approaching = rb(rng);
        out.within_horizon = rb(rng), out.collision = rb(rng);
        expect_round_trip(out, 43, unpack_collision_unit_out, i);
    }
}

TEST(AxisFields, CordicTranslateAndRotateRoundTripOver10000RandomVectorsWithExtremes) {
    std::mt19937_64 rng(303);
    for (int i = 0; i < kVectors; ++i) {
        const CordicTranslateIn tin{Fix16_14::from_raw(r16(rng)), Fix16_14::from_raw(r16(rng))};
        expect_round_trip(tin, 4, unpack_cordic_translate_in, i);
        golden::CordicTranslateOut tout;
        tout.magnitude = Fix16_14::from_raw(r16(rng)), tout.phase = Fix16_13::from_raw(r16(rng));
        tout.overflow = rb(rng);
        expect_round_trip(tout, 5, unpack_cordic_translate_out, i);
        const CordicRotateIn rin{Fix16_14::from_raw(r16(rng)), Fix16_14::from_raw(r16(rng)),
                                 Fix16_13::from_raw(r16(rng))};
        expect_round_trip(rin, 6, unpack_cordic_rotate_in, i);
        golden::CordicRotateOut rout;
        rout.x = Fix16_14::from_raw(r16(rng)), rout.y = Fix16_14::from_raw(r16(rng)), rout.overflow = rb(rng);
        expect_round_trip(rout, 5, unpack_cordic_rotate_out, i);
    }
}

TEST(AxisFields, VelocitySelectorRoundTripsOver10000RandomVectorsWithExtremes) {
    std::mt19937_64 rng(404);
    for (int i = 0; i < kVectors; ++i) {
        golden::VelocitySelectorIn in;
        in.vx = rq(rng), in.vy = rq(rng);
        in.speed = Fix16_14::from_raw(r16(rng)), in.phase = Fix16_13::from_raw(r16(rng));
        in.index = static_cast<uint16_t>(random_raw(rng, 16, false));
        expect_round_trip(in, 10, unpack_velocity_selector_in, i);
        golden::VelocitySelectorOut out;
        out.vx = rq(rng), out.vy = rq(rng), out.overflow = rb(rng), out.valid = rb(rng);
        expect_round_trip(out, 5, unpack_velocity_selector_out, i);
    }
}

TEST(AxisFields, EveryFieldSitsAtItsDocumentedBitPosition) {
    // (unit, output?, channel, field, lsb within the channel, span) as
    // docs/design.md ("Interfaces") and docs/interfaces.md state them.
    struct Expect {
        Unit unit;
        bool output;
        const char* channel;
        const char* field;
        unsigned lsb, span;
    };
    const Expect table[] = {
        {Unit::cordic_translate, false, "s_axis_cartesian", "x", 0, 16},
        {Unit::cordic_translate, false, "s_axis_cartesian", "y", 16, 16},
        {Unit::cordic_translate, true, "m_axis_dout", "magnitude", 0, 16},
        {Unit::cordic_translate, true, "m_axis_dout", "phase", 16, 16},
        {Unit::cordic_translate, true, "m_axis_dout", "overflow", 32, 1},
        {Unit::cordic_rotate, false, "s_axis_cartesian", "x", 0, 16},
        {Unit::cordic_rotate, false, "s_axis_cartesian", "y", 16, 16},
        {Unit::cordic_rotate, false, "s_axis_phase", "phase", 0, 16},
        {Unit::cordic_rotate, true, "m_axis_dout", "x", 0, 16},
        {Unit::cordic_rotate, true, "m_axis_dout", "y", 16, 16},
        {Unit::cordic_rotate, true, "m_axis_dout", "overflow", 32, 1},
        {Unit::update_unit, false, "s_axis_state", "x", 0, 16},
        {Unit::update_unit, false, "s_axis_state", "ay", 80, 16},
        {Unit::update_unit, false, "s_axis_state", "t", 96, 16},
        {Unit::update_unit, true, "m_axis_prediction", "vynew", 48, 16},
        {Unit::update_unit, true, "m_axis_prediction", "overflow", 64, 1},
        {Unit::collision_unit, false, "s_axis_pair", "vy2", 112, 16},
        {Unit::collision_unit, false, "s_axis_pair", "r2", 128, 32},
        {Unit::collision_unit, true, "m_axis_result", "r_sq", 0, 40},
        {Unit::collision_unit, true, "m_axis_result", "vab_sq", 40, 40},
        {Unit::collision_unit, true, "m_axis_result", "dot", 80, 40},
        {Unit::collision_unit, true, "m_axis_result", "dot_sq", 120, 72},
        {Unit::collision_unit, true, "m_axis_result", "lhs", 192, 72},
        {Unit::collision_unit, true, "m_axis_result", "rhs", 264, 72},
        {Unit::collision_unit, true, "m_axis_result", "in_cone", 336, 1},
        {Unit::collision_unit, true, "m_axis_result", "overlap", 337, 1},
        {Unit::collision_unit, true, "m_axis_result", "approaching", 338, 1},
        {Unit::collision_unit, true, "m_axis_result", "within_horizon", 339, 1},
        {Unit::collision_unit, true, "m_axis_result", "collision", 340, 1},
        {Unit::velocity_selector, false, "s_axis_candidate", "index", 64, 16},
        {Unit::velocity_selector, true, "m_axis_velocity", "overflow", 32, 1},
        {Unit::velocity_selector, true, "m_axis_velocity", "valid", 33, 1},
    };
    for (const Expect& e : table) {
        const Interface& i = interface_of(e.unit);
        const PlacedField* found = nullptr;
        for (const Channel& c : e.output ? i.outputs : i.inputs) {
            if (c.name != e.channel) continue;
            for (const PlacedField& p : c.fields) {
                if (p.field.name == e.field) found = &p;
            }
        }
        ASSERT_NE(found, nullptr) << i.title() << " " << e.channel << "." << e.field;
        EXPECT_EQ(found->lsb, e.lsb) << i.title() << " " << e.channel << "." << e.field;
        EXPECT_EQ(found->span, e.span) << i.title() << " " << e.channel << "." << e.field;
    }
    EXPECT_EQ(request_bytes(Unit::update_unit), 14u);
    EXPECT_EQ(response_bytes(Unit::update_unit), 9u);
    EXPECT_EQ(request_bytes(Unit::collision_unit), 20u);
    EXPECT_EQ(response_bytes(Unit::collision_unit), 43u);
    EXPECT_EQ(request_bytes(Unit::cordic_translate), 4u);
    EXPECT_EQ(response_bytes(Unit::cordic_translate), 5u);
    EXPECT_EQ(request_bytes(Unit::cordic_rotate), 6u);
    EXPECT_EQ(response_bytes(Unit::cordic_rotate), 5u);
    EXPECT_EQ(request_bytes(Unit::velocity_selector), 10u);
    EXPECT_EQ(response_bytes(Unit::velocity_selector), 5u);
}

TEST(AxisFields, CordicCartesianPacksXInBits0To15AndYInBits16To31LittleEndFirst) {
    const Bytes b = pack(CordicTranslateIn{Fix16_14::from_raw(0x1234), Fix16_14::from_raw(-2)});
    ASSERT_EQ(b.size(), 4u);
    EXPECT_EQ(b[0], 0x34);  // X low byte first
    EXPECT_EQ(b[1], 0x12);
    EXPECT_EQ(b[2], 0xFE);  // Y = -2
    EXPECT_EQ(b[3], 0xFF);
    EXPECT_EQ(tdata_hex(b.data(), b.size()), "0xfffe_1234");
    // Rotate: the phase beat follows the cartesian beat in the request.
    const Bytes r = pack(CordicRotateIn{Fix16_14::from_raw(1), Fix16_14::from_raw(2), Fix16_13::from_raw(-25736)});
    ASSERT_EQ(r.size(), 6u);
    EXPECT_EQ(r[4] | (r[5] << 8), 0x9B78);  // -25736 = 0x9B78 (-pi)
    // Translate dout: magnitude low, phase high, overflow flag in bit 32.
    golden::CordicTranslateOut t;
    t.magnitude = Fix16_14::from_raw(0x2D41);
    t.phase = Fix16_13::from_raw(0x1922);
    t.overflow = true;
    EXPECT_EQ(tdata_hex(pack(t).data(), 5), "0x01_1922_2d41");
}

TEST(AxisFields, ThesisTable4_1BeatPacksToTheDocumentedTdata) {
    const auto q = [](int v) { return Q5_11::from_raw(static_cast<int16_t>(v)); };
    const golden::UpdateUnitIn in{q(0x1000), q(0x1800), q(0x333), q(0x333), q(0x14), q(0x14), 1};
    const Bytes b = pack(in);
    EXPECT_EQ(tdata_hex(b.data(), b.size()), "0x0001_0014_0014_0333_0333_1800_1000");
    const Bytes o = pack(golden::update_unit(in));
    EXPECT_EQ(tdata_hex(o.data(), o.size()), "0x00_0347_0347_1b3d_133d");
}

TEST(AxisFields, SignedFieldsAreSignExtendedIntoTheirPadAndUnsignedZeroExtended) {
    golden::CollisionUnitOut out;
    out.dot = -1;                  // 35 bits, span 40: bits 80..119 all ones
    out.r_sq = (int64_t{1} << 34) - 1;  // 34 ones, pad bits 34..39 zero
    const Bytes b = pack(out);
    for (unsigned bit = 80; bit < 120; ++bit) EXPECT_TRUE(bit_of(b, bit)) << "dot bit " << bit;
    for (unsigned bit = 0; bit < 34; ++bit) EXPECT_TRUE(bit_of(b, bit)) << "r_sq bit " << bit;
    for (unsigned bit = 34; bit < 40; ++bit) EXPECT_FALSE(bit_of(b, bit)) << "r_sq pad bit " << bit;
    for (unsigned bit = 341; bit < 344; ++bit) EXPECT_FALSE(bit_of(b, bit)) << "reserved bit " << bit;
}

TEST(AxisFields, UnpackIgnoresPadAndReservedBitsLikePg105Inputs) {
    std::mt19937_64 rng(505);
    const Interface& cd = interface_of(Unit::collision_unit);
    for (int i = 0; i < 1000; ++i) {
        Bytes b(cd.response_bytes());
        for (auto& x : b) x = static_cast<uint8_t>(rng());
        const auto values = unpack_fields(cd.outputs, b.data(), b.size());
        const Bytes canonical = pack_fields(cd.outputs, values);
        // The fields' own bits are kept, pad and reserved bits are rewritten.
        EXPECT_TRUE(unpack_fields(cd.outputs, canonical.data(), canonical.size()) == values);
        for (const PlacedField& p : cd.outputs[0].fields) {
            for (unsigned k = 0; k < p.field.width; ++k) {
                ASSERT_EQ(bit_of(b, p.lsb + k), bit_of(canonical, p.lsb + k)) << p.field.name << " bit " << k;
            }
        }
    }
}

TEST(AxisFields, ValuesOutsideTheirFieldAreRefusedNamingTheField) {
    golden::CollisionUnitOut out;
    out.dot = int64_t{1} << 34;  // one past the 35-bit signed range
    try {
        (void)pack(out);
        FAIL() << "expected std::out_of_range";
    } catch (const std::out_of_range& e) {
        EXPECT_NE(std::string(e.what()).find("m_axis_result.dot"), std::string::npos) << e.what();
    }
    golden::CollisionUnitOut neg;
    neg.lhs = -1;  // unsigned field
    EXPECT_THROW((void)pack(neg), std::out_of_range);
    golden::CollisionUnitOut wide;
    wide.rhs = Wide{1} << 66;
    EXPECT_THROW((void)pack(wide), std::out_of_range);
}

TEST(AxisFields, UnpackRefusesAWrongNumberOfBytes) {
    const Bytes b(13, 0);
    EXPECT_THROW((void)unpack_update_unit_in(b.data(), b.size()), std::invalid_argument);
    const Bytes c(15, 0);
    EXPECT_THROW((void)unpack_update_unit_in(c.data(), c.size()), std::invalid_argument);
    EXPECT_THROW((void)pack_fields(interface_of(Unit::update_unit).inputs, {1, 2, 3}), std::invalid_argument);
}

TEST(AxisFields, ConsecutiveFlagsShareBytesAndAValueAfterThemStartsOnTheNextByte) {
    const Channel c = make_channel("s_axis_test", {{"a", 1, false, ""}, {"b", 1, false, ""}, {"v", 3, true, ""},
                                                   {"c", 1, false, ""}, {"d", 12, false, ""}});
    ASSERT_EQ(c.fields.size(), 5u);
    EXPECT_EQ(c.fields[0].lsb, 0u);
    EXPECT_EQ(c.fields[1].lsb, 1u);
    EXPECT_EQ(c.fields[2].lsb, 8u);  // value field: next byte boundary
    EXPECT_EQ(c.fields[2].span, 8u);
    EXPECT_EQ(c.fields[3].lsb, 16u);
    EXPECT_EQ(c.fields[4].lsb, 24u);
    EXPECT_EQ(c.fields[4].span, 16u);
    EXPECT_EQ(c.tdata_bits, 40u);
    // Nine flags need two bytes.
    std::vector<Field> nine(9, Field{"f", 1, false, ""});
    EXPECT_EQ(make_channel("s_axis_flags", nine).tdata_bits, 16u);
}

TEST(AxisFields, MarkdownSpecNamesEveryBlockChannelAndField) {
    const std::string md = interfaces_markdown();
    for (const Interface& i : all_interfaces()) {
        EXPECT_NE(md.find("## " + i.title() + "\n"), std::string::npos) << i.title();
        for (const auto* chans : {&i.inputs, &i.outputs}) {
            for (const Channel& c : *chans) {
                EXPECT_NE(md.find("**" + c.name + "**"), std::string::npos) << c.name;
                for (const PlacedField& p : c.fields) {
                    EXPECT_NE(md.find("`" + p.field.name + "`"), std::string::npos) << p.field.name;
                }
            }
        }
    }
    // The thesis Table 4.1 beat, as a waveform viewer shows it.
    EXPECT_NE(md.find("0x0001_0014_0014_0333_0333_1800_1000"), std::string::npos);
}
