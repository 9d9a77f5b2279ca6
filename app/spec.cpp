// `mrca spec --out DIR`: the hardware handoff package of the AXI4-Stream
// datapath blocks (docs/spec.md). Everything in it is generated from the
// project's single sources: the field tables (tlm/protocol/axis_fields.cpp),
// the timing tables (tlm/system/architecture.cpp), the parameters
// (tlm/golden, tlm/config), the golden model, the RTL itself (copied, and its
// ports read back through Yosys) and the thesis' tables (regress/vectors/).
#include <algorithm>
#include <array>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <future>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>
#include <regex>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

#include "app/commands.hpp"
#include "app/eval_blocks.hpp"
#include "app/options.hpp"
#include "app/spec_diagram.hpp"
#include "app/spec_control.hpp"
#include "app/spec_html.hpp"
#include "app/spec_tb.hpp"
#include "app/splitmix.hpp"
#include "app/spec_wave.hpp"
#include "app/synth.hpp"
#include "tlm/config/json_fields.hpp"
#include "tlm/config/params_json.hpp"
#include "tlm/golden/collision_unit.hpp"
#include "tlm/golden/cordic.hpp"
#include "tlm/golden/cordic_error.hpp"
#include "tlm/golden/neighbour_select.hpp"
#include "tlm/blocks/neighbour_select.hpp"
#include "tlm/golden/update_unit.hpp"
#include "tlm/golden/velocity_selector.hpp"
#include "tlm/protocol/axis_fields.hpp"
#include "tlm/system/architecture.hpp"
#include "tlm/system/step_payload.hpp"

#ifndef MRCA_RTL_DIR
#define MRCA_RTL_DIR "rtl/src"
#endif
#ifndef MRCA_SOURCE_DIR
#define MRCA_SOURCE_DIR "."
#endif

namespace mrca::app {

namespace fs = std::filesystem;
using config::ConfigError;
using nlohmann::json;
using nlohmann::ordered_json;

namespace {

struct SpecOptions {
    std::string out, arch_file, config_file, policy = "rvo", yosys = "yosys", synth_cache;
    unsigned robots = 8, vectors = 10000, steps = 1000, icarus_steps = 100;
    uint64_t seed = 1;
    bool no_waves = false;
    CLI::Option* policy_opt = nullptr;
    CLI::Option* config_opt = nullptr;
    CLI::Option* arch_opt = nullptr;
};

// ---- small utilities -----------------------------------------------------------

void write_file(const fs::path& p, const std::string& text) {
    fs::create_directories(p.parent_path());
    std::ofstream f(p, std::ios::binary);
    f << text;
    if (!f) throw UsageError("--out: cannot write " + p.string());
}

// Runs a shell command, returns its stdout; "" when it cannot run.
std::string capture(const std::string& cmd) {
    std::string out;
    if (FILE* p = ::popen(cmd.c_str(), "r")) {
        std::array<char, 4096> buf{};
        std::size_t n;
        while ((n = std::fread(buf.data(), 1, buf.size(), p)) > 0) out.append(buf.data(), n);
        ::pclose(p);
    }
    return out;
}

std::string first_line(const std::string& s) {
    const std::string l = s.substr(0, s.find('\n'));
    return l;
}

std::string shell_quote(const std::string& s) {
    std::string q = "'";
    for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
    return q + "'";
}

// SHA-256 (FIPS 180-4), for the manifest.
std::string sha256_hex(const std::string& data) {
    static const uint32_t k[64] = {
        0x428a2f98, 0x71374491, 0xb5c0fbcf, 0xe9b5dba5, 0x3956c25b, 0x59f111f1, 0x923f82a4, 0xab1c5ed5,
        0xd807aa98, 0x12835b01, 0x243185be, 0x550c7dc3, 0x72be5d74, 0x80deb1fe, 0x9bdc06a7, 0xc19bf174,
        0xe49b69c1, 0xefbe4786, 0x0fc19dc6, 0x240ca1cc, 0x2de92c6f, 0x4a7484aa, 0x5cb0a9dc, 0x76f988da,
        0x983e5152, 0xa831c66d, 0xb00327c8, 0xbf597fc7, 0xc6e00bf3, 0xd5a79147, 0x06ca6351, 0x14292967,
        0x27b70a85, 0x2e1b2138, 0x4d2c6dfc, 0x53380d13, 0x650a7354, 0x766a0abb, 0x81c2c92e, 0x92722c85,
        0xa2bfe8a1, 0xa81a664b, 0xc24b8b70, 0xc76c51a3, 0xd192e819, 0xd6990624, 0xf40e3585, 0x106aa070,
        0x19a4c116, 0x1e376c08, 0x2748774c, 0x34b0bcb5, 0x391c0cb3, 0x4ed8aa4a, 0x5b9cca4f, 0x682e6ff3,
        0x748f82ee, 0x78a5636f, 0x84c87814, 0x8cc70208, 0x90befffa, 0xa4506ceb, 0xbef9a3f7, 0xc67178f2};
    uint32_t h[8] = {0x6a09e667, 0xbb67ae85, 0x3c6ef372, 0xa54ff53a, 0x510e527f, 0x9b05688c, 0x1f83d9ab, 0x5be0cd19};
    std::string m = data;
    const uint64_t bits = static_cast<uint64_t>(data.size()) * 8;
    m += static_cast<char>(0x80);
    while (m.size() % 64 != 56) m += '\0';
    for (int i = 7; i >= 0; --i) m += static_cast<char>((bits >> (8 * i)) & 0xff);
    auto rotr = [](uint32_t x, int n) { return (x >> n) | (x << (32 - n)); };
    for (std::size_t off = 0; off < m.size(); off += 64) {
        uint32_t w[64];
        for (int i = 0; i < 16; ++i) {
            w[i] = 0;
            for (int b = 0; b < 4; ++b) w[i] = (w[i] << 8) | static_cast<uint8_t>(m[off + 4 * i + b]);
        }
        for (int i = 16; i < 64; ++i) {
            const uint32_t s0 = rotr(w[i - 15], 7) ^ rotr(w[i - 15], 18) ^ (w[i - 15] >> 3);
            const uint32_t s1 = rotr(w[i - 2], 17) ^ rotr(w[i - 2], 19) ^ (w[i - 2] >> 10);
            w[i] = w[i - 16] + s0 + w[i - 7] + s1;
        }
        uint32_t a = h[0], b = h[1], c = h[2], d = h[3], e = h[4], f = h[5], g = h[6], hh = h[7];
        for (int i = 0; i < 64; ++i) {
            const uint32_t t1 = hh + (rotr(e, 6) ^ rotr(e, 11) ^ rotr(e, 25)) + ((e & f) ^ (~e & g)) + k[i] + w[i];
            const uint32_t t2 = (rotr(a, 2) ^ rotr(a, 13) ^ rotr(a, 22)) + ((a & b) ^ (a & c) ^ (b & c));
            hh = g; g = f; f = e; e = d + t1; d = c; c = b; b = a; a = t1 + t2;
        }
        h[0] += a; h[1] += b; h[2] += c; h[3] += d; h[4] += e; h[5] += f; h[6] += g; h[7] += hh;
    }
    char out[65];
    for (int i = 0; i < 8; ++i) std::snprintf(out + 8 * i, 9, "%08x", h[i]);
    return std::string(out, 64);
}

std::string read_all(const fs::path& p) {
    std::ifstream f(p, std::ios::binary);
    std::ostringstream s;
    s << f.rdbuf();
    return s.str();
}

// TDATA bytes (little end first) as one hex word, most significant digit first.
std::string hex_word(const uint8_t* d, std::size_t n) {
    static const char* digits = "0123456789abcdef";
    std::string s;
    for (std::size_t i = n; i-- > 0;) {
        s += digits[d[i] >> 4];
        s += digits[d[i] & 15];
    }
    return s;
}

// ---- the blocks -----------------------------------------------------------------

// One micro-architecture of a block, as the testbench sets it.
struct Variant {
    std::string name;   // "iterative", "rotate_word_serial"
    std::string micro;  // the architecture's micro_architecture
    std::vector<std::pair<std::string, long>> params;  // the DUT parameters it sets
    long latency = 0, ii = 0;  // selector: own cycles, CORDIC latency
    bool chosen = false;       // the --arch architecture's
    // Its area: `mrca synth area_block` with the architecture's area_unit
    // ("update_unit", "collision_unit", "cordic") set to area_micro.
    std::string area_block, area_unit, area_micro;
    unsigned area_slots = 8;  // neighbour_select: NMax
    unsigned area_lanes = 1;  // neighbour_select: Lanes (the architecture's neighbour_select.lanes)
    unsigned area_grid_bits = 0;  // neighbour_select: GridBits (0: all pairs; the architecture's grid_bits)
    unsigned area_per_stage = 1;  // CORDIC, selector: RotationsPerStage (cordic.rotations_per_stage)
    unsigned area_cd_stages = 0;  // collision unit: Stages (collision_unit.stages; 0: the default 6)
    ordered_json area;  // lut, ff, dsp, bram (synth_area)
};

// A vector set: one function of a block (the CORDIC has two).
struct VectorSet {
    std::string name;  // "" or "translate" / "rotate"
    axis::Unit unit;
    std::vector<std::string> inputs;    // JSON Lines in `mrca eval` format
    std::vector<std::string> expected;  // mrca eval's output line for each
    std::vector<std::vector<std::string>> in_hex;  // per input channel, one line per beat
    std::vector<std::string> out_hex;
    std::vector<unsigned> calls;  // selector: CORDIC calls per beat
    std::size_t corners = 0;      // how many of the vectors are corner cases (first)
};

struct BlockSpec {
    std::string block, module, eval;  // "update_unit", "update_unit", "um"
    std::vector<std::pair<std::string, long>> params;  // DUT parameters from the configuration
    std::vector<Variant> variants;
    std::vector<VectorSet> sets;
};

// A counting CORDIC port: the selector's timing is its own cycles plus one
// CORDIC latency per call (tlm/blocks/velocity_selector.cpp).
class CountingCordic final : public golden::CordicPort {
  public:
    explicit CountingCordic(const golden::CordicParams& p) : c_(p) {}
    golden::CordicTranslateOut translate(fixed::Fix16_14 x, fixed::Fix16_14 y) override {
        ++calls;
        return c_.translate(x, y);
    }
    golden::CordicRotateOut rotate(fixed::Fix16_14 x, fixed::Fix16_14 y, fixed::Fix16_13 phase) override {
        ++calls;
        return c_.rotate(x, y, phase);
    }
    unsigned calls = 0;

  private:
    golden::GoldenCordic c_;
};

// Evaluates one input line (mrca eval's parsers and golden functions) into the set.
void add_vector(VectorSet& set, const json& in, const golden::ControllerParams& p) {
    axis::Bytes req, resp;
    std::string expected;
    unsigned calls = 0;
    switch (set.unit) {
        case axis::Unit::update_unit: {
            const golden::UpdateUnitIn i = um_input(in);
            const golden::UpdateUnitOut o = golden::update_unit(i, p.um);
            req = axis::pack(i);
            resp = axis::pack(o);
            expected = um_output(o).str();
            break;
        }
        case axis::Unit::collision_unit: {
            const golden::CollisionUnitIn i = cd_input(in);
            const golden::CollisionUnitOut o = golden::collision_unit(i, p.cd);
            req = axis::pack(i);
            resp = axis::pack(o);
            expected = cd_output(o).str();
            break;
        }
        case axis::Unit::cordic_translate: {
            const CordicInput i = cordic_input(in);
            const golden::CordicTranslateOut o = golden::cordic_translate(i.translate.x, i.translate.y, p.cordic);
            req = axis::pack(i.translate);
            resp = axis::pack(o);
            expected = cordic_output(o).str();
            break;
        }
        case axis::Unit::cordic_rotate: {
            const CordicInput i = cordic_input(in);
            const golden::CordicRotateOut o =
                golden::cordic_rotate(i.rotation.x, i.rotation.y, i.rotation.phase, p.cordic);
            req = axis::pack(i.rotation);
            resp = axis::pack(o);
            expected = cordic_output(o).str();
            break;
        }
        case axis::Unit::neighbour_select: {
            // A packet: one input beat per robot, one result beat per robot.
            golden::NeighbourSelectParams np = p.nbr;
            config::read_neighbours(config::Fields(in, ""), np);
            const std::vector<golden::NeighbourPosition> robots = nbr_input(in);
            const std::vector<golden::NeighbourList> lists = golden::neighbour_select_all(robots, np);
            if (set.in_hex.empty()) set.in_hex.resize(1);
            for (const golden::NeighbourPosition& r : robots) {
                const axis::Bytes b = axis::pack(axis::NeighbourSelectRobotIn{r, np});
                set.in_hex[0].push_back(hex_word(b.data(), b.size()));
            }
            for (const golden::NeighbourList& l : lists) {
                const axis::Bytes b = axis::pack(l);
                set.out_hex.push_back(hex_word(b.data(), b.size()));
            }
            set.inputs.push_back(in.dump());
            set.expected.push_back(nbr_output(lists).dump());
            set.calls.push_back(static_cast<unsigned>(robots.size()));  // robots of the packet
            return;
        }
        case axis::Unit::velocity_selector: {
            const golden::VelocitySelectorIn i = vs_input(in, p);
            CountingCordic cordic(p.cordic);
            const golden::VelocitySelectorOut o = golden::velocity_selector(i, p.vs, cordic);
            req = axis::pack(i);
            resp = axis::pack(o);
            expected = vs_output(o, p).str();
            calls = cordic.calls;
            break;
        }
    }
    const axis::Interface& itf = axis::interface_of(set.unit);
    if (set.in_hex.empty()) set.in_hex.resize(itf.inputs.size());
    std::size_t off = 0;
    for (std::size_t k = 0; k < itf.inputs.size(); ++k) {
        set.in_hex[k].push_back(hex_word(req.data() + off, itf.inputs[k].bytes()));
        off += itf.inputs[k].bytes();
    }
    set.out_hex.push_back(hex_word(resp.data(), resp.size()));
    set.inputs.push_back(in.dump());
    set.expected.push_back(expected);
    set.calls.push_back(calls);
}

// The thesis' tables (regress/vectors/NAME.jsonl), as mrca eval inputs.
std::vector<json> thesis_rows(const std::string& name) {
    std::vector<json> rows;
    std::ifstream f(fs::path(MRCA_SOURCE_DIR) / "regress" / "vectors" / (name + ".jsonl"));
    std::string line;
    while (std::getline(f, line))
        if (line.find('{') != std::string::npos) rows.push_back(config::parse_strict(line));
    return rows;
}

const long kI16[] = {-32768, -32767, -1, 0, 1, 32767};

// ---- vector generators: corners first, then seeded random inputs ---------------

std::vector<json> um_vectors(const golden::ControllerParams& p, unsigned n, SplitMix64& rng, std::size_t& corners) {
    std::vector<json> v = thesis_rows("thesis_um");
    const long ts[] = {0, 1, static_cast<long>(p.t), 255, 256, 65535};
    for (long t : ts)
        for (long r : kI16)
            for (long vel : kI16)
                for (long a : kI16)
                    v.push_back({{"x", r}, {"y", -1 - r}, {"vx", vel}, {"vy", a}, {"ax", a}, {"ay", vel}, {"t", t}});
    corners = v.size();
    while (v.size() < n) {
        const unsigned kind = v.size() % 3;
        json j;
        if (kind == 0) {  // anything
            j = {{"x", rng.i16()}, {"y", rng.i16()}, {"vx", rng.i16()}, {"vy", rng.i16()},
                 {"ax", rng.i16()}, {"ay", rng.i16()}, {"t", rng.uniform(0, 65535)}};
        } else if (kind == 1) {  // the operating range: |v| <= 1 m/s, |a| <= 2 m/s^2, the configured t
            j = {{"x", rng.i16()}, {"y", rng.i16()}, {"vx", rng.uniform(-2048, 2048)}, {"vy", rng.uniform(-2048, 2048)},
                 {"ax", rng.uniform(-4096, 4096)}, {"ay", rng.uniform(-4096, 4096)}, {"t", static_cast<long>(p.t)}};
        } else {  // near the ends of the range, moving outwards: saturation
            const long sx = rng.next() & 1 ? 1 : -1, sy = rng.next() & 1 ? 1 : -1;
            j = {{"x", sx * rng.uniform(30000, 32767)}, {"y", sy * rng.uniform(30000, 32767)},
                 {"vx", sx * rng.uniform(0, 32767)}, {"vy", sy * rng.uniform(0, 32767)},
                 {"ax", rng.i16()}, {"ay", rng.i16()}, {"t", rng.uniform(0, 1024)}};
        }
        v.push_back(j);
    }
    return v;
}

std::vector<json> cd_vectors(const golden::ControllerParams& p, unsigned n, SplitMix64& rng, std::size_t& corners) {
    std::vector<json> v = thesis_rows("thesis_cd");
    const long pairs[3][2] = {{32767, -32768}, {-32768, 32767}, {0, 0}};
    const long r2s[] = {0, 1, static_cast<long>(p.r2.raw()), 4294967295L};
    for (long r2 : r2s)
        for (int a = 0; a < 3; ++a)
            for (int b = 0; b < 3; ++b)
                for (int c = 0; c < 3; ++c)
                    for (int d = 0; d < 3; ++d)
                        v.push_back({{"x1", pairs[a][0]}, {"y1", pairs[b][0]}, {"vx1", pairs[c][0]}, {"vy1", pairs[d][0]},
                                     {"x2", pairs[a][1]}, {"y2", pairs[b][1]}, {"vx2", pairs[c][1]},
                                     {"vy2", pairs[d][1]}, {"r2", r2}});
    corners = v.size();
    while (v.size() < n) {
        const unsigned kind = v.size() % 3;
        json j;
        if (kind == 0) {
            j = {{"x1", rng.i16()}, {"y1", rng.i16()}, {"vx1", rng.i16()}, {"vy1", rng.i16()}, {"x2", rng.i16()},
                 {"y2", rng.i16()}, {"vx2", rng.i16()}, {"vy2", rng.i16()}, {"r2", rng.uniform(0, 4294967295L)}};
        } else {  // robots within a few metres at robot speeds, the configured r2: every flag both ways
            const long x1 = rng.uniform(-8192, 8192), y1 = rng.uniform(-8192, 8192);
            const long spread = kind == 1 ? 4096 : 1024;
            j = {{"x1", x1}, {"y1", y1}, {"vx1", rng.uniform(-1024, 1024)}, {"vy1", rng.uniform(-1024, 1024)},
                 {"x2", x1 + rng.uniform(-spread, spread)}, {"y2", y1 + rng.uniform(-spread, spread)},
                 {"vx2", rng.uniform(-1024, 1024)}, {"vy2", rng.uniform(-1024, 1024)},
                 {"r2", static_cast<long>(p.r2.raw())}};
        }
        v.push_back(j);
    }
    return v;
}

std::vector<json> cordic_vectors(bool rotate, unsigned n, SplitMix64& rng, std::size_t& corners) {
    const long one = 16384, pi = fixed::kPiRaw;
    const long xs[] = {-one, -one + 1, -one / 2, -1, 0, 1, one / 2, one - 1, one};
    const long phases[] = {-pi, -pi + 1, -pi / 2, -1, 0, 1, pi / 2, pi - 1, pi};
    std::vector<json> v;
    for (long x : xs)
        for (long y : xs) {
            if (!rotate) {
                v.push_back({{"mode", "translate"}, {"x", x}, {"y", y}});
                continue;
            }
            for (long ph : phases) v.push_back({{"mode", "rotate"}, {"x", x}, {"y", y}, {"phase", ph}});
        }
    corners = v.size();
    while (v.size() < n) {
        const unsigned kind = v.size() % 3;
        // anything, small values near zero, or on the unit circle's edge (saturation)
        const long lim = kind == 1 ? 64 : one;
        long x = rng.uniform(-lim, lim), y = rng.uniform(-lim, lim);
        if (kind == 2) {
            x = (rng.next() & 1 ? 1 : -1) * rng.uniform(11000, one);
            y = (rng.next() & 1 ? 1 : -1) * rng.uniform(11000, one);
        }
        if (rotate) v.push_back({{"mode", "rotate"}, {"x", x}, {"y", y}, {"phase", rng.uniform(-pi, pi)}});
        else v.push_back({{"mode", "translate"}, {"x", x}, {"y", y}});
    }
    return v;
}

std::vector<json> vs_vectors(const golden::ControllerParams& p, unsigned n, SplitMix64& rng, std::size_t& corners) {
    std::vector<json> v;
    const long pi = fixed::kPiRaw, one = 16384;
    if (p.policy == golden::Policy::thesis) {
        const long vs[] = {-32768, -2049, -2048, -1, 0, 1, 2048, 2049, 32767};
        for (long x : vs)
            for (long y : vs) v.push_back({{"vx", x}, {"vy", y}});
        corners = v.size();
        while (v.size() < n) {
            const long lim = v.size() % 2 ? 2048 : 32767;  // within the CORDIC's +-1 m/s, or anything
            v.push_back({{"vx", rng.uniform(-lim - 1, lim)}, {"vy", rng.uniform(-lim - 1, lim)}});
        }
        return v;
    }
    const long table = static_cast<long>(golden::rvo_candidate_rom(p.vs.rvo).size());
    const long speeds[] = {0, 1, one / 2, one - 1, one};
    const long phases[] = {-pi, -1, 0, 1, pi};
    const long indices[] = {0, 1, table - 2, table - 1, table, table + 1, 65535};
    for (long s : speeds)
        for (long ph : phases)
            for (long i : indices) v.push_back({{"speed", s}, {"phase", ph}, {"index", i}});
    corners = v.size();
    while (v.size() < n) {
        const long index = v.size() % 8 == 0 ? rng.uniform(0, 65535) : rng.uniform(0, table + 1);
        v.push_back({{"speed", rng.uniform(0, one)}, {"phase", rng.uniform(-pi, pi)}, {"index", index}});
    }
    return v;
}

// Packets of 1 to max_robots robots, each with its own radius and k (as every
// beat carries them); no list longer than the 8 slots of m_axis_neighbours.
std::vector<json> nbr_vectors(const golden::ControllerParams& p, unsigned n, unsigned max_robots, SplitMix64& rng,
                              std::size_t& corners) {
    auto packet = [](const std::vector<std::pair<long, long>>& xy, json k, json radius) {
        json j;
        j["robots"] = json::array();
        for (const auto& [x, y] : xy) j["robots"].push_back({{"x", x}, {"y", y}});
        j["max_neighbours"] = k;
        j["neighbour_radius"] = radius;
        return j;
    };
    const json all = "all", none = "none";
    std::vector<json> v = {
        packet({{0, 0}}, all, none),                                  // one robot: an empty list
        packet({{-32768, -32768}, {32767, 32767}}, all, none),        // the largest distance
        packet({{-32768, -32768}, {32767, 32767}}, all, 32767),       // ... out of the largest radius
        packet({{0, 0}, {2048, 0}, {0, -2047}, {0, 2049}}, all, 2048),  // on the radius, one LSB in, one out
        packet({{0, 0}, {1200, 1600}, {-1200, -1601}}, all, 2000),    // 3-4-5: exactly 2000 away, and just out
        packet({{0, 0}, {100, 0}, {-100, 0}, {0, 100}, {0, -100}}, all, none),  // ties by id
        packet({{5, 5}, {5, 5}, {5, 5}}, all, 0),                     // one place, radius 0
        packet({{0, 0}, {10, 0}, {20, 0}}, 1, none),                  // k = 1
        packet({{0, 0}, {10, 0}, {20, 0}}, 65535, none),              // k beyond the slots
        packet({{32767, -32768}, {-32768, 32767}, {32767, 32767}, {-32768, -32768}}, all, none),  // int16 corners
    };
    {
        std::vector<std::pair<long, long>> ring;
        for (unsigned i = 0; i < max_robots; ++i) ring.emplace_back(static_cast<long>(i) * 700, static_cast<long>(i % 4) * 300);
        v.push_back(packet(ring, 8, none));  // the most robots, the slots full
        v.push_back(packet(ring, 3, 1500));
    }
    corners = v.size();
    while (v.size() < n) {
        const unsigned kind = static_cast<unsigned>(v.size() % 4);
        unsigned robots = static_cast<unsigned>(rng.uniform(1, max_robots));
        if (kind == 0) robots = max_robots;
        if (kind == 1) robots = static_cast<unsigned>(rng.uniform(1, 2));
        const long scale = std::array<long, 4>{4, 512, 4096, 32767}[rng.next() % 4];  // 2 mm to 16 m
        const long cx = rng.uniform(-32767 + scale, 32767 - scale), cy = rng.uniform(-32767 + scale, 32767 - scale);
        std::vector<std::pair<long, long>> xy;
        for (unsigned i = 0; i < robots; ++i) {
            if (i > 0 && rng.next() % 8 == 0) xy.push_back(xy[rng.next() % i]);  // a repeated position: a tie
            else xy.emplace_back(cx + rng.uniform(-scale, scale), cy + rng.uniform(-scale, scale));
        }
        json radius = rng.next() % 3 == 0 ? none : json(rng.uniform(0, 32767));
        json k = rng.next() % 3 == 0 ? all : json(rng.uniform(1, 8));
        json j = packet(xy, k, radius);
        // k = all, or k past the slots, only where at most 8 are in range
        golden::NeighbourSelectParams np = p.nbr;
        config::read_neighbours(config::Fields(j, ""), np);
        for (const golden::NeighbourList& l : golden::neighbour_select_all(nbr_input(j), np))
            if (l.count() > axis::kNeighbourSlots) {
                j["max_neighbours"] = rng.uniform(1, static_cast<long>(axis::kNeighbourSlots));
                break;
            }
        v.push_back(j);
    }
    return v;
}

// A packet holds 8.6 robots on average: --vectors / 8 packets are about
// --vectors robot beats, in and out, as many as the other blocks' vectors.
unsigned nbr_packets(unsigned vectors) { return (vectors + 7) / 8; }

// ---- the configuration: DUT parameters and micro-architectures -------------------

Variant variant(const char* unit, const std::string& micro, const std::string& name,
                std::vector<std::pair<std::string, long>> params, const golden::CordicParams& cordic,
                const std::string& chosen_micro) {
    system::UnitConfig u;
    u.micro_architecture = micro;
    system::apply_micro_architecture(unit, u, cordic);
    Variant v;
    v.name = name;
    v.micro = micro;
    v.params = std::move(params);
    v.latency = u.latency;
    v.ii = u.ii;
    v.chosen = micro == chosen_micro;
    v.area_block = unit;
    v.area_unit = unit;
    v.area_micro = micro;
    return v;
}

// A parallel CORDIC of r micro-rotations per register stage (the
// architecture's cordic.rotations_per_stage), the architecture's variant.
Variant per_stage_variant(const std::string& function, unsigned r, const golden::CordicParams& cordic) {
    system::UnitConfig u;
    u.micro_architecture = "parallel";
    u.rotations_per_stage = r;
    system::apply_micro_architecture("cordic", u, cordic);
    Variant v;
    v.name = function + "_parallel_r" + std::to_string(r);
    v.micro = "CORDIC parallel, " + std::to_string(r) + " micro-rotations per stage";
    v.params = {{"Function", function == "rotate"}, {"Serial", 0}, {"RotationsPerStage", r}};
    v.latency = u.latency;
    v.ii = u.ii;
    v.chosen = true;
    v.area_block = "cordic_" + function;
    v.area_unit = "cordic";
    v.area_micro = "parallel";
    v.area_per_stage = r;
    return v;
}

// A pipelined collision unit of `stages` register stages (the architecture's
// collision_unit.stages), the architecture's variant.
Variant stages_variant(unsigned stages, const golden::CordicParams& cordic) {
    system::UnitConfig u;
    u.micro_architecture = "pipelined";
    u.stages = stages;
    system::apply_micro_architecture("collision_unit", u, cordic);
    Variant v;
    v.name = "pipelined_stages" + std::to_string(stages);
    v.micro = "pipelined, " + std::to_string(stages) + " register stages";
    v.params = {{"Pipelined", 1}, {"Stages", stages}};
    v.latency = u.latency;
    v.ii = u.ii;
    v.chosen = true;
    v.area_block = "collision_unit";
    v.area_unit = "collision_unit";
    v.area_micro = "pipelined";
    v.area_cd_stages = stages;
    return v;
}

std::vector<std::pair<std::string, long>> cordic_params(const golden::CordicParams& c) {
    return {{"Iterations", c.iterations}, {"GuardBits", c.guard_bits}, {"CoarseRotation", c.coarse_rotation ? 1 : 0},
            {"GainCompensation", c.gain_compensation ? 1 : 0}};
}

std::vector<BlockSpec> blocks(const golden::ControllerParams& p, const system::ArchitectureConfig& arch) {
    std::vector<BlockSpec> out;
    const golden::CordicParams& c = p.cordic;
    const long policy = p.policy == golden::Policy::thesis ? 0 : 1;
    {
        BlockSpec b{"update_unit", "update_unit", "um", {{"Pipelined", 0}, {"TFracBits", p.um.t_frac_bits}}, {}, {}};
        for (const char* m : {"iterative", "pipelined"})
            b.variants.push_back(variant("update_unit", m, m, {{"Pipelined", std::string(m) == "pipelined"}}, c,
                                         arch.update_unit.micro_architecture));
        b.sets.push_back({"", axis::Unit::update_unit, {}, {}, {}, {}, {}, 0});
        out.push_back(b);
    }
    {
        // The architecture's own pipeline depth, when not the default (the
        // testbench parameter only then: the other packages stay as they were).
        const system::UnitConfig& cd = arch.collision_unit;
        const unsigned stages = cd.cd_stages_param();
        BlockSpec b{"collision_unit", "collision_unit", "cd",
                    {{"Pipelined", 0}, {"Policy", policy}, {"TauQ8_8", p.cd.tau.raw()}}, {}, {}};
        if (stages != 0) b.params.emplace_back("Stages", system::UnitConfig::kDefaultCdStages);
        for (const char* m : {"iterative", "pipelined"})
            b.variants.push_back(variant("collision_unit", m, m, {{"Pipelined", std::string(m) == "pipelined"}}, c,
                                         stages == 0 ? cd.micro_architecture : ""));
        if (stages != 0) b.variants.push_back(stages_variant(stages, c));
        b.sets.push_back({"", axis::Unit::collision_unit, {}, {}, {}, {}, {}, 0});
        out.push_back(b);
    }
    {
        std::vector<std::pair<std::string, long>> dp = {{"Function", 0}};
        for (const auto& kv : cordic_params(c)) dp.push_back(kv);
        dp.insert(dp.begin() + 3, {"Serial", 0});
        const unsigned r = arch.cordic.rotations_per_stage;
        // The testbench parameter only where a variant sets it (the other
        // packages stay as they were).
        if (r != 1) dp.insert(dp.begin() + 4, {"RotationsPerStage", 1});
        BlockSpec b{"cordic", "cordic", "cordic", dp, {}, {}};
        for (const char* f : {"translate", "rotate"}) {
            for (const char* m : {"parallel", "word_serial"}) {
                b.variants.push_back(variant("cordic", m, std::string(f) + "_" + m,
                                             {{"Function", std::string(f) == "rotate"},
                                              {"Serial", std::string(m) == "word_serial"}},
                                             c, r == 1 ? arch.cordic.micro_architecture : ""));
                b.variants.back().area_block = std::string("cordic_") + f;
            }
            // The architecture's own micro-rotations per stage.
            if (r != 1) b.variants.push_back(per_stage_variant(f, r, c));
        }
        b.sets.push_back({"translate", axis::Unit::cordic_translate, {}, {}, {}, {}, {}, 0});
        b.sets.push_back({"rotate", axis::Unit::cordic_rotate, {}, {}, {}, {}, {}, 0});
        out.push_back(b);
    }
    {
        const golden::VsThesisParams& t = p.vs.thesis;
        std::vector<std::pair<std::string, long>> dp = {
            {"Policy", policy},
            {"MagnitudeStep", t.magnitude_step.raw()},
            {"MagnitudeMin", t.magnitude_min.raw()},
            {"MagnitudeReset", t.magnitude_reset.raw()},
            {"PhaseStep", t.phase_step.raw()},
            {"Speeds", p.vs.rvo.speeds},
            {"Headings", p.vs.rvo.headings}};
        for (const auto& kv : cordic_params(c)) dp.push_back(kv);
        dp.insert(dp.begin() + 9, {"Serial", 0});
        if (arch.cordic.rotations_per_stage != 1) dp.insert(dp.begin() + 10, {"RotationsPerStage", 1});
        BlockSpec b{"velocity_selector", "velocity_selector", "vs", dp, {}, {}};
        // The selector's FSM around its own CORDIC cores: those follow the
        // architecture's CORDIC micro-architecture (app/eval_rtl.cpp).
        system::UnitConfig own;
        own.micro_architecture = "fsm";
        system::apply_micro_architecture("velocity_selector", own, c);
        // A CORDIC variant as the selector's: the CORDIC's latency is its
        // time per call, the selector's own cycles its latency.
        auto around = [&own](Variant v, const std::string& name, std::vector<std::pair<std::string, long>> params,
                             const std::string& micro) {
            v.name = name;
            v.params = std::move(params);
            v.micro = "fsm, " + micro;
            v.area_block = "velocity_selector";
            v.ii = v.latency;
            v.latency = own.latency;
            return v;
        };
        const unsigned r = arch.cordic.rotations_per_stage;
        for (const std::string m : {"parallel", "word_serial"})
            b.variants.push_back(around(variant("cordic", m, "", {}, c, r == 1 ? arch.cordic.micro_architecture : ""),
                                        "fsm_cordic_" + m, {{"Serial", m == "word_serial"}}, "CORDIC " + m));
        if (r != 1) {
            const Variant v = per_stage_variant("", r, c);
            b.variants.push_back(around(v, "fsm_cordic_parallel_r" + std::to_string(r),
                                        {{"Serial", 0}, {"RotationsPerStage", r}}, v.micro));
        }
        b.sets.push_back({"", axis::Unit::velocity_selector, {}, {}, {}, {}, {}, 0});
        out.push_back(b);
    }
    {
        // Inside the scheduler when it selects neighbours (not in this
        // package's control plane); its variants are robot capacities,
        // distance lanes and the spatial grid, its timing depends on the
        // packet, the lanes and, with the grid, where the robots are.
        BlockSpec b{"neighbour_select", "neighbour_select", "nbr",
                    {{"NMax", 16}, {"MaxNeighbours", static_cast<long>(axis::kNeighbourSlots)}, {"Lanes", 1},
                     {"GridBits", 0}},
                    {},
                    {}};
        struct Shape {
            long nmax, lanes, grid_bits;
        };
        // 17 and 3: widths that are not powers of two, a last group of lanes
        // that is not full; the grid of 16 x 16 cells.
        std::vector<Shape> shapes = {{16, 1, 0}, {17, 1, 0}, {16, 4, 0}, {17, 3, 0}, {16, 1, 4}};
        // The architecture's own lane count or grid, when it is none of those.
        const long arch_lanes = static_cast<long>(arch.neighbour_lanes);
        const long arch_grid = static_cast<long>(arch.neighbour_grid_bits);
        if (std::none_of(shapes.begin(), shapes.end(),
                         [&](const Shape& sh) { return sh.lanes == arch_lanes && sh.grid_bits == arch_grid; }))
            shapes.push_back({std::max(16L, arch_lanes), arch_lanes, arch_grid});
        for (const Shape& sh : shapes) {
            Variant v;
            v.name = "nmax" + std::to_string(sh.nmax) + (sh.lanes == 1 ? "" : "_lanes" + std::to_string(sh.lanes)) +
                     (sh.grid_bits == 0 ? "" : "_grid" + std::to_string(sh.grid_bits));
            const std::string side = std::to_string(1L << sh.grid_bits);
            v.micro = sh.grid_bits != 0 ? "spatial grid of " + side + " x " + side +
                                              " cells, one pair per cycle from the 3 x 3 cells around each robot, "
                                              "8-entry insertion sorter"
                      : sh.lanes == 1 ? "all-pairs pipeline, 8-entry insertion sorter"
                                      : std::to_string(sh.lanes) + " distance lanes, each an all-pairs pipeline and an "
                                                                   "8-entry insertion sorter";
            v.params = {{"NMax", sh.nmax}, {"Lanes", sh.lanes}};
            if (sh.grid_bits != 0) v.params.emplace_back("GridBits", sh.grid_bits);
            v.area_block = "neighbour_select";
            v.area_slots = static_cast<unsigned>(sh.nmax);
            v.area_lanes = static_cast<unsigned>(sh.lanes);
            v.area_grid_bits = static_cast<unsigned>(sh.grid_bits);
            v.chosen = sh.lanes == arch_lanes && sh.grid_bits == arch_grid;
            b.variants.push_back(v);
        }
        b.sets.push_back({"", axis::Unit::neighbour_select, {}, {}, {}, {}, {}, 0});
        out.push_back(b);
    }
    return out;
}

// ---- area: every variant through Yosys, as `mrca synth` (app/synth.hpp) -----------

void synthesise_variants(std::vector<BlockSpec>& bs, const golden::ControllerParams& p,
                         const system::ArchitectureConfig& arch, const AreaRequest& r) {
    std::vector<Variant*> all;
    for (BlockSpec& b : bs)
        for (Variant& v : b.variants) all.push_back(&v);
    // A few at a time: each Yosys run is one thread for seconds to a minute.
    const std::size_t jobs = std::max(1u, std::min(4u, std::thread::hardware_concurrency()));
    for (std::size_t i = 0; i < all.size(); i += jobs) {
        std::vector<std::future<ordered_json>> running;
        const std::size_t end = std::min(all.size(), i + jobs);
        for (std::size_t k = i; k < end; ++k) {
            system::ArchitectureConfig a = arch;
            const std::string& unit = all[k]->area_unit;
            system::UnitConfig& u = unit == "update_unit"      ? a.update_unit
                                    : unit == "collision_unit" ? a.collision_unit
                                                               : a.cordic;
            if (!all[k]->area_micro.empty()) u.micro_architecture = all[k]->area_micro;
            a.neighbour_lanes = all[k]->area_lanes;
            a.neighbour_grid_bits = all[k]->area_grid_bits;
            a.cordic.rotations_per_stage = all[k]->area_per_stage;
            a.collision_unit.stages = all[k]->area_cd_stages;
            AreaRequest rk = r;
            rk.slots = all[k]->area_slots;
            running.push_back(std::async(std::launch::async,
                                         [&p, rk, a, block = all[k]->area_block] { return synth_area(block, p, a, rk); }));
        }
        for (std::size_t k = i; k < end; ++k) {
            all[k]->area = running[k - i].get().at(0);
            std::cerr << "mrca spec: area of " << all[k]->area_block << " " << all[k]->name << ": "
                      << all[k]->area.at("lut") << " LUT, " << all[k]->area.at("ff") << " FF, "
                      << all[k]->area.at("dsp") << " DSP\n";
        }
    }
}

// ---- the RTL: copied into the package, ports read back by Yosys -------------------

struct Port {
    std::string name, direction;
    unsigned width = 0;
};

std::vector<Port> rtl_ports(const std::string& yosys, const fs::path& rtl, const std::string& module,
                            const fs::path& tmp) {
    const fs::path j = tmp / (module + ".ports.json");
    const std::string script = "read_verilog -DSYNTHESIS -I" + rtl.string() + " " + (rtl / (module + ".v")).string() +
                               "; hierarchy -top " + module + " -libdir " + rtl.string() + "; proc; write_json " + j.string();
    const std::string cmd = shell_quote(yosys) + " -q -p " + shell_quote(script) + " > " +
                            shell_quote((tmp / (module + ".yosys.log")).string()) + " 2>&1";
    if (std::system(cmd.c_str()) != 0)
        throw UsageError("--yosys: '" + yosys + "' could not read the ports of rtl/" + module + ".v (log: " +
                         (tmp / (module + ".yosys.log")).string() + ")");
    const ordered_json doc = ordered_json::parse(read_all(j));
    std::vector<Port> ports;
    for (const auto& [name, p] : doc.at("modules").at(module).at("ports").items())
        ports.push_back({name, p.at("direction").get<std::string>(), static_cast<unsigned>(p.at("bits").size())});
    fs::remove(j);
    fs::remove(tmp / (module + ".yosys.log"));
    return ports;
}

// The module's parameters with their defaults and comments, read from the RTL
// source ("parameter integer Name = 16,  // comment").
struct RtlParam {
    std::string name, value, comment;
};
std::vector<RtlParam> rtl_params(const fs::path& file) {
    std::vector<RtlParam> out;
    std::ifstream f(file);
    std::string line;
    const std::regex re(R"(^\s*parameter\s+integer\s+(\w+)\s*=\s*([-\w']+)\s*,?\s*(?://\s*(.*))?$)");
    while (std::getline(f, line)) {
        std::smatch m;
        if (std::regex_match(line, m, re)) out.push_back({m[1], m[2], m[3]});
        if (line.find(") (") != std::string::npos) break;  // end of the parameter list
    }
    return out;
}

// ---- the datasheet ---------------------------------------------------------------

std::string md_escape(const std::string& s) {
    std::string o;
    for (char c : s) o += c == '|' ? std::string("\\|") : std::string(1, c);
    return o;
}

std::string channel_table(const axis::Channel& c) {
    std::ostringstream o;
    o << "| bits | field | width | signed | pad | format |\n|---|---|---|---|---|---|\n";
    unsigned next = 0;
    for (const axis::PlacedField& f : c.fields) {
        const unsigned hi = f.lsb + f.span - 1;
        o << "| " << (f.span == 1 ? std::to_string(f.lsb) : std::to_string(hi) + ":" + std::to_string(f.lsb)) << " | `"
          << f.field.name << "` | " << f.field.width << " | " << (f.field.is_signed ? "yes" : "no") << " | ";
        if (f.span > f.field.width) {
            const unsigned lo = f.lsb + f.field.width;
            o << (f.field.is_signed ? "sign" : "zero") << " ["
              << (hi == lo ? std::to_string(hi) : std::to_string(hi) + ":" + std::to_string(lo)) << "]";
        }
        else o << "-";
        o << " | " << md_escape(f.field.format) << " |\n";
        next = f.lsb + f.span;
    }
    if (next < c.tdata_bits)
        o << "| " << (c.tdata_bits - 1 == next ? std::to_string(next) : std::to_string(c.tdata_bits - 1) + ":" + std::to_string(next))
          << " | reserved | " << c.tdata_bits - next << " | - | - | 0 on output, ignored on input |\n";
    return o.str();
}

struct BlockText {
    const char* function;
    const char* formats;
    const char* limitations;
};

BlockText block_text(const std::string& block) {
    if (block == "update_unit")
        return {"Predicts a robot's state `t` ahead under constant acceleration, per axis: "
                "`at = (a t) >>> f`, `v' = sat16(v + at)`, `r' = sat16(r + ((v t) >>> f) + (((at >>> 1) t) >>> f))`, "
                "with `f = TFracBits`. Bit-exact with `tlm/golden/update_unit.cpp`.",
                "Positions, velocities and accelerations are Q5.11 (int16, 1.0 = 2048); `t` is unsigned with "
                "`TFracBits` fractional bits. Every shift is arithmetic (rounds towards minus infinity). "
                "Intermediates are exact (48 bits); each of the four results saturates to [-32768, 32767] and "
                "raises `overflow`.",
                "One prediction per beat; no divider, no rounding to nearest. `t` is unsigned: predictions "
                "go forward in time only."};
    if (block == "collision_unit")
        return {"The velocity-obstacle test of one robot pair: `a = x1 - x2`, `b = y1 - y2`, `c = vx1 - vx2`, "
                "`d = vy1 - vy2`; `r_sq = a^2 + b^2`, `vab_sq = c^2 + d^2`, `dot = a c + b d`, `dot_sq = dot^2`, "
                "`lhs = r_sq vab_sq - dot_sq`, `rhs = vab_sq r2`; flags `in_cone = lhs < rhs`, "
                "`overlap = r_sq < r2`, `approaching = dot < 0`, `within_horizon = -dot * 256 <= TauQ8_8 * vab_sq`; "
                "`collision` = `in_cone | overlap` (Policy 0, thesis) or "
                "`approaching & (overlap | (in_cone & within_horizon))` (Policy 1, rvo). "
                "Bit-exact with `tlm/golden/collision_unit.cpp`.",
                "Inputs Q5.11, `r2` unsigned Q10.22. Every result is exact for any input (no rounding, no "
                "saturation): squares and sums Q10.22 in 34/35 bits, products Q20.44 in up to 68 bits.",
                "The thesis policy's cone is unbounded in time (it reacts to receding robots); the rvo "
                "policy's horizon is a parameter of the unit, not of the beat."};
    if (block == "cordic")
        return {"CORDIC as one Xilinx CORDIC v6.0 (PG105) core per function: translate (x, y -> magnitude, "
                "phase) or rotate (x, y by phase), full circle (coarse rotation), gain compensated. "
                "Bit-exact with `tlm/golden/cordic.cpp`; the error bound is in `docs/cordic.md` of the project.",
                "x, y, magnitude: Fix16_14 (PG105 1QN, 1.0 = 16384), inputs in [-1, 1]; phase: Fix16_13 "
                "(2QN, pi = 25736) in [-pi, pi]. Internal widths carry `GuardBits` extra fractional bits; the "
                "result rounds to nearest and saturates to the output format, raising `overflow` "
                "(an addition to PG105).",
                "One function per instance (`Function`); rotate joins its two input channels (both beats "
                "transfer at one edge, as PG105's blocking mode). Translate has no phase channel "
                "(`s_axis_phase_tready` is 0)."};
    if (block == "neighbour_select")
        return {"For every robot of a packet (one control step), the ids of the k nearest other robots within a "
                "radius: `d2 = (x_j - x_i)^2 + (y_j - y_i)^2`, in range when `j != i` and `d2 <= radius^2` (every "
                "robot when `radius_none`), nearest first, ties by robot id, at most k (`max_neighbours`, 0: all). "
                "An all-pairs pipeline (one pair per cycle) feeds an insertion sorter of `MaxNeighbours` entries; "
                "with `Lanes` L > 1 there are L of them, each walking one robot's row of a group of L robots at "
                "once. Bit-exact with `tlm/golden/neighbour_select.cpp`. In the accelerator it sits inside the "
                "scheduler when that is built with `NbrSelect = 1` (this package's control-plane testbenches do "
                "not select neighbours).",
                "Positions Q5.11 (int16); distances are exact unsigned Q10.22 (33 bits), the radius Q5.11 in 15 "
                "bits ([0, 16) m); nothing rounds or saturates. Ids are the robots' places in the packet.",
                "The RTL keeps at most `MaxNeighbours` (8 in the field tables' slots): k = 0 or k > 8 equals the "
                "golden model only while at most 8 robots are in range (the vectors keep to that). A packet longer "
                "than `NMax` robots: the beats past NMax are taken and dropped (no vectors here). The parameters "
                "are read from the packet's first beat."};
    return {"Proposes the next candidate velocity. Policy 0 (thesis): v << 3 saturated to Fix16_14, translate, "
            "magnitude minus `MagnitudeStep`; below `MagnitudeMin` back to `MagnitudeReset` and the phase "
            "turned by `-PhaseStep`; rotate back, `(x + 4) >>> 3` to Q5.11. Policy 1 (rvo): entry `index` of the "
            "candidate ROM (`Speeds` x `Headings` + stop, nearest first), rotate (speed * k / Speeds, 0) by "
            "phase + offset; the stop entry gives (0, 0) without CORDIC, an index past the table `valid = 0`. "
            "It has its own CORDIC cores (rtl/cordic.v). Bit-exact with `tlm/golden/velocity_selector.cpp`.",
            "In and out Q5.11 velocities (thesis), Fix16_14 speed and Fix16_13 phase (rvo); the conversion to "
            "the CORDIC saturates to +-1 m/s and raises `overflow`, back to Q5.11 rounds to nearest.",
            "One selection at a time (not pipelined); its latency depends on the beat (CORDIC calls). The "
            "rvo ROM is generated for the default `Speeds` and `Headings` (velocity_selector_rom.v)."};
}

// The CORDIC's error over the package's own vectors, against double precision
// (golden/cordic_error.hpp); beats whose result saturates are left out.
std::string cordic_error_section(const BlockSpec& b, const golden::CordicParams& c) {
    std::ostringstream o;
    o << "## Error against the exact result\n\n"
      << "Measured over this package's vectors (the golden results, which the RTL equals bit for bit) against "
         "double precision `hypot`, `atan2`, `cos` and `sin` of the integer inputs, in LSB of the output format; "
         "phase errors modulo 2 pi. Beats whose result saturates (`overflow`) are left out.\n\n"
      << "| function | quantity | vectors | max (LSB) | mean (LSB) | worst input |\n|---|---|---|---|---|---|\n";
    char buf[64];
    auto row = [&](const char* f, const char* q, long n, double mx, double sum, const std::string& worst) {
        o << "| " << f << " | " << q << " | " << n << " | ";
        std::snprintf(buf, sizeof buf, "%.3f | %.3f", mx, n ? sum / n : 0.0);
        o << buf << " | `" << worst << "` |\n";
    };
    for (const VectorSet& s : b.sets) {
        double mmax = 0, msum = 0, pmax = 0, psum = 0;
        long n = 0;
        std::string mworst, pworst;
        for (const std::string& line : s.inputs) {
            const json in = json::parse(line);
            const int x = in.at("x").get<int>(), y = in.at("y").get<int>();
            if (s.unit == axis::Unit::cordic_translate) {
                golden::CordicTranslateOut r;
                const golden::CordicTranslateError e = golden::cordic_translate_error(x, y, c, &r);
                if (r.overflow) continue;
                ++n;
                msum += e.magnitude_lsb;
                psum += e.phase_lsb;
                if (e.magnitude_lsb > mmax || mworst.empty()) mmax = e.magnitude_lsb, mworst = line;
                if (e.phase_lsb > pmax || pworst.empty()) pmax = e.phase_lsb, pworst = line;
            } else {
                golden::CordicRotateOut r;
                const double e = golden::cordic_rotate_error(x, y, in.at("phase").get<int>(), c, &r);
                if (r.overflow) continue;
                ++n;
                msum += e;
                if (e > mmax || mworst.empty()) mmax = e, mworst = line;
            }
        }
        if (s.unit == axis::Unit::cordic_translate) {
            row("translate", "magnitude (Fix16_14)", n, mmax, msum, mworst);
            row("translate", "phase (Fix16_13)", n, pmax, psum, pworst);
        } else {
            row("rotate", "x, y, the larger (Fix16_14)", n, mmax, msum, mworst);
        }
    }
    o << "\n";
    return o.str();
}

std::string resources_section(const BlockSpec& b, const std::string& yosys_version) {
    std::ostringstream o;
    o << "## Resources\n\n"
      << yosys_version << ", `synth_xilinx -flatten` (7-series cells: LUT = LUT1-LUT6, FF = FD*, DSP = DSP48E1, "
         "BRAM = RAMB*), the block alone, no timing constraints, with this package's parameters (as `mrca synth "
         "BLOCK` reports it):\n\n"
      << "| variant | module | LUT | FF | DSP | BRAM |\n|---|---|---|---|---|---|\n";
    for (const Variant& v : b.variants)
        o << "| " << v.name << " | " << v.area_block << " | " << v.area.at("lut") << " | " << v.area.at("ff") << " | "
          << v.area.at("dsp") << " | " << v.area.at("bram") << " |\n";
    o << "\n";
    return o.str();
}

std::string datasheet(const BlockSpec& b, const std::vector<Port>& ports, const std::vector<RtlParam>& rparams,
                      const golden::ControllerParams& p, const system::ArchitectureConfig& arch, unsigned vectors,
                      const std::string& yosys_version) {
    const BlockText t = block_text(b.block);
    std::ostringstream o;
    o << "# " << b.block << " datasheet\n\n"
      << "<!-- Generated by mrca spec from the field tables, the timing tables, the parameters, the golden model "
         "and the RTL (ports read by Yosys); do not edit. -->\n\n"
      << "Verilog module `" << b.module << "` (`../rtl/" << b.module << ".v`), policy `" << golden::to_string(p.policy)
      << "`, architecture `" << arch.name << "`, clock " << arch.clock_ns << " ns.\n\n"
      << "## Function\n\n" << t.function << "\n\n"
      << "## Number formats, rounding, saturation\n\n" << t.formats << "\n\n";

    o << "## Ports\n\nRead from the RTL (Yosys `write_json`), in declaration order:\n\n"
      << "| port | direction | width |\n|---|---|---|\n";
    for (const Port& pt : ports) o << "| `" << pt.name << "` | " << pt.direction << " | " << pt.width << " |\n";
    o << "\n";

    const bool packet = b.block == "neighbour_select";
    o << "## AXI4-Stream channels\n\n"
      << "TDATA fields are packed little end first, each on a byte boundary (signed pads repeat the sign, unsigned "
         "pads are 0; consecutive flags share a byte). "
      << (packet ? "A packet is one step: one `s_axis_robot` beat per robot, TLAST on the last (TUSER is not used: "
                   "a robot's id is its place in the packet); one `m_axis_neighbours` beat per robot in robot "
                   "order, TUSER = the robot's id, TLAST on the last.\n\n"
                 : "TUSER is 16 bits and carries the beat's robot id from input to output; TLAST is 1 on every beat "
                   "(a beat is a whole packet).\n\n");
    for (const VectorSet& s : b.sets) {
        const axis::Interface& itf = axis::interface_of(s.unit);
        for (const auto* list : {&itf.inputs, &itf.outputs})
            for (const axis::Channel& c : *list) {
                o << "**" << c.name << "** (" << (list == &itf.inputs ? "in" : "out")
                  << (s.name.empty() ? "" : ", " + s.name) << "), TDATA " << c.tdata_bits << " bits\n\n"
                  << channel_table(c) << "\n";
            }
    }

    o << "## Timing\n\n"
      << "Latency as AMD PG085 defines it: from the rising edge that accepts an input beat (TVALID and TREADY "
         "high) to the first edge after which the output beat's TVALID is high, unless the output is still "
         "stalled by an earlier beat (then the output register loads at the edge that earlier beat is taken). "
         "II: cycles between two accepted input beats.\n\n";
    if (packet) {
        o << "For a packet of n robots whose TLAST beat is accepted at edge A, L = `Lanes` distance lanes, and "
             "results taken at once: the block walks the rows of L robots at a time (n pairs per row, one pair "
             "per cycle and lane), and robot `i = g L + l` (group g, lane l) is valid from edge "
             "`A + 3 + (g + 1) n + l`. With one lane: robot i from `A + 3 + (i + 1) n`, the first after `n + 3` "
             "cycles, then one every n cycles. Input beats come one per cycle while loading, and the next "
             "packet's first beat is accepted at the edge after the last result is taken. A finished group "
             "waits (and the computation freezes) while the output register is full or a lane of the previous "
             "group still waits; the waiting lanes go out one per cycle. The testbench checks TVALID and "
             "TREADY against this model in every cycle. Per packet, as the timed model "
             "(`blocks::NeighbourSelect`) has it (first beat accepted to the last result's TVALID, and the first "
             "beat to the next packet's first beat):\n\n"
          << "| robots n | lanes L | first result after TLAST | packet latency | packet II |\n"
             "|---|---|---|---|---|\n";
        std::vector<unsigned> lanes;
        for (const Variant& v : b.variants)
            if (v.area_grid_bits == 0 && std::find(lanes.begin(), lanes.end(), v.area_lanes) == lanes.end())
                lanes.push_back(v.area_lanes);
        std::sort(lanes.begin(), lanes.end());
        for (unsigned l : lanes)
            for (std::size_t n : {1, 2, 5, 8, 9, 16}) {
                const protocol::UnitTiming tm =
                    blocks::NeighbourSelect::timing_for(n, sc_core::sc_time(arch.clock_ns, sc_core::SC_NS), l);
                // TLAST comes n - 1 edges after the first beat.
                o << "| " << n << " | " << l << " | " << 3 + n << " | " << tm.latency << " | " << tm.ii << " |\n";
            }
        o << "\nWith `GridBits` G > 0 (the spatial grid, one lane) the robots are binned while they load into "
             "2^G x 2^G cells of side 2^s LSB, s = max(ceil(log2(radius)), 16 - G) (16 without a radius: one "
             "cell), robot j's cell `((x + 2^15) >> s, (y + 2^15) >> s)`; robot i's row takes a start cycle and "
             "one cycle per robot in its 3 x 3 cells (itself included), c_i, so robot i is valid from edge "
             "`A + 3 + R_i`, `R_i` the sum over m <= i of `1 + c_m`, and a packet takes `(n - 1) + 3 + R_(n-1)` "
             "cycles to its last result (the timed model's per-packet latency), 2 more to the next packet. "
             "Without a radius every row is `n + 1` cycles. The testbench computes the same cells and rows from "
             "the vectors.\n\n"
             "Variants (robot capacity, lanes and grid; the timing depends on the packet, the lanes and, with the "
             "grid, the positions; \"this architecture\": its `neighbour_select` "
          << (arch.neighbour_grid_bits != 0 ? "grid, grid_bits " + std::to_string(arch.neighbour_grid_bits)
                                            : "lanes, " + std::to_string(arch.neighbour_lanes))
          << "):\n\n"
             "| variant | micro-architecture | testbench parameters | this architecture |\n|---|---|---|---|\n";
        for (const Variant& v : b.variants) {
            o << "| " << v.name << " | " << v.micro << " | ";
            for (const auto& [k, val] : v.params) o << "`" << k << "=" << val << "` ";
            o << "| " << (v.chosen ? "yes" : "") << " |\n";
        }
    } else if (b.block == "velocity_selector") {
        o << "| variant | micro-architecture | own cycles | CORDIC latency per call | latency | II | testbench parameters | this architecture |\n"
             "|---|---|---|---|---|---|---|---|\n";
        for (const Variant& v : b.variants) {
            std::string lat = p.policy == golden::Policy::thesis
                                  ? std::to_string(v.latency + 2 * v.ii) + " (two calls)"
                                  : std::to_string(v.latency + v.ii) + " (one call; stop entry or index past the table: " +
                                        std::to_string(v.latency) + ")";
            o << "| " << v.name << " | " << v.micro << " | " << v.latency << " | " << v.ii << " | " << lat
              << " | one selection at a time: the next is accepted at the edge the result is taken | ";
            for (const auto& [k, val] : v.params) o << "`" << k << "=" << val << "` ";
            o << "`OwnCycles=" << v.latency << "` `CordicLatency=" << v.ii << "` | " << (v.chosen ? "yes" : "") << " |\n";
        }
    } else {
        o << "| variant | micro-architecture | latency | II | testbench parameters | this architecture |\n"
             "|---|---|---|---|---|---|\n";
        for (const Variant& v : b.variants) {
            o << "| " << v.name << " | " << v.micro << " | " << v.latency << " | " << v.ii << " | ";
            for (const auto& [k, val] : v.params) o << "`" << k << "=" << val << "` ";
            o << "`Latency=" << v.latency << "` `II=" << v.ii << "` | " << (v.chosen ? "yes" : "") << " |\n";
        }
    }
    o << "\n" << resources_section(b, yosys_version);
    if (b.block == "cordic") o << cordic_error_section(b, p.cordic);
    o << "## Back-pressure and reset\n\n";
    if (packet)
        o << "`s_axis_robot_tready` is 1 exactly while the block loads a packet. A stalled result (TVALID high, "
             "TREADY low) holds TVALID, TDATA, TUSER and TLAST; the pairs of the next row (group of lanes) run on "
             "until it finishes and needs the output register. `aresetn` is synchronous and active low: it forgets the "
             "packet in flight and returns to loading.\n\n";
    else o << "A stalled output (TVALID high, TREADY low) holds TVALID, TDATA, TUSER and TLAST stable until the beat "
         "is taken; the unit keeps accepting while it has room and then lowers its input TREADY. Input TREADY "
         "never depends on an input TVALID. `aresetn` is synchronous and active low: it clears the valids and "
         "the output register (TDATA is 0 before the first beat); datapath registers are written before they "
         "are read.\n\n";

    o << "## Parameters\n\nRead from the RTL's parameter list (default and comment); the value column is this "
         "package's configuration, which the testbench and the vectors use:\n\n"
      << "| parameter | RTL default | this package | meaning and legal range (RTL comment) |\n|---|---|---|---|\n";
    for (const RtlParam& rp : rparams) {
        std::string here = "-";
        for (const auto& [k, v] : b.params)
            if (k == rp.name) here = std::to_string(v);
        for (const Variant& v : b.variants)
            for (const auto& [k, val] : v.params)
                if (k == rp.name) here = "per variant";
        o << "| `" << rp.name << "` | " << rp.value << " | " << here << " | " << md_escape(rp.comment) << " |\n";
    }
    o << "\n## Vectors and testbench\n\n";
    for (const VectorSet& s : b.sets) {
        const std::string dir = "../vectors/" + b.block + (s.name.empty() ? "" : "/" + s.name);
        o << "- " << (s.name.empty() ? "" : s.name + ": ") << s.inputs.size() << " vectors (" << s.corners
          << " corner cases first, then seeded random), `" << dir << "/`: ";
        const axis::Interface& itf = axis::interface_of(s.unit);
        for (const axis::Channel& c : itf.inputs) o << "`" << c.name << ".hex` ";
        for (const axis::Channel& c : itf.outputs) o << "`" << c.name << ".hex` ";
        o << "(`$readmemh`, one line per beat), `inputs.jsonl`, `expected.jsonl` (`mrca eval " << b.eval
          << "` format" << (packet ? ", one line per packet, each with its own radius and k" : "") << ")"
          << (b.block == "velocity_selector" ? ", `cordic_calls.hex` (CORDIC calls per beat)" : "")
          << (packet ? ", `packets.hex` (robots per packet)" : "") << ".\n";
    }
    o << "- Testbench `../tb/tb_" << b.block << ".v` (" << (packet ? nbr_packets(vectors) : vectors)
      << (packet ? " packets" : " beats")
      << " per run); `../run_tests.sh` runs every variant on Icarus Verilog and Verilator.\n\n"
      << "## Known limitations\n\n" << t.limitations << "\n";
    return o.str();
}

// ---- run_tests.sh ------------------------------------------------------------------

std::string run_tests(const std::vector<BlockSpec>& bs, unsigned vectors, const std::vector<spec::ControlBlock>& cb) {
    std::ostringstream o;
    o << "#!/bin/sh\n"
      << "# Generated by mrca spec: runs every testbench (tb/) on Icarus Verilog and on Verilator.\n"
      << "# Usage: ./run_tests.sh [BLOCK...]   (default: every block)\n"
      << "#   MRCA_SPEC_SIMS=\"icarus verilator\"  the simulators (default both)\n"
      << "#   MRCA_SPEC_BUILD=DIR               where the simulators build (default build/)\n"
      << "# One line per block, variant and simulator; exit status 1 if any fails. A run passes only\n"
      << "# when the simulator exits 0 and prints the exact line \"PASS <block> " << vectors << "/" << vectors
      << "\".\n"
      << "set -u\n"
      << "cd \"$(dirname \"$0\")\" || exit 2\n"
      << "SIMS=${MRCA_SPEC_SIMS:-icarus verilator}\n"
      << "BUILD=${MRCA_SPEC_BUILD:-build}\n"
      << "BLOCKS=${*:-" ;
    for (std::size_t i = 0; i < bs.size(); ++i) o << (i ? " " : "") << bs[i].block;
    for (const spec::ControlBlock& c : cb) o << " " << c.block;
    o << "}\n"
      << "N=" << vectors << "\n"
      << "failed=0\n"
      << "if command -v ccache >/dev/null 2>&1; then OBJCACHE=ccache; export OBJCACHE; fi\n\n"
      << "# run SIM BLOCK VARIANT [COUNT]: one testbench run, with the parameters in $params (K=V ...);\n"
      << "# COUNT: the beats (steps) its PASS line counts, default $N\n"
      << "run() {\n"
      << "  sim=$1; blk=$2; var=$3; want=${4:-$N}; shift 3\n"
      << "  dir=$BUILD/$sim/$blk.$var\n"
      << "  rm -rf \"$dir\"; mkdir -p \"$dir\"\n"
      << "  log=$dir/run.log\n"
      << "  if [ \"$sim\" = icarus ]; then\n"
      << "    set --; for kv in $params; do set -- \"$@\" -Ptb_$blk.$kv; done\n"
      << "    if iverilog -g2005 -Irtl -yrtl -s tb_$blk \"$@\" -o \"$dir/tb.vvp\" tb/tb_$blk.v >\"$dir/build.log\" 2>&1; then\n"
      << "      vvp -n \"$dir/tb.vvp\" </dev/null >\"$log\" 2>&1; rc=$?\n"
      << "    else rc=3; cp \"$dir/build.log\" \"$log\"; fi\n"
      << "  else\n"
      << "    set --; for kv in $params; do set -- \"$@\" -G$kv; done\n"
      << "    if verilator --binary --timing -Wno-fatal -Wno-lint -Wno-style -O1 --timescale 1ns/1ps -Irtl -y rtl --top-module tb_$blk \"$@\" \\\n"
      << "         -Mdir \"$dir/obj\" -o vtb tb/tb_$blk.v >\"$dir/build.log\" 2>&1; then\n"
      << "      \"$dir/obj/vtb\" </dev/null >\"$log\" 2>&1; rc=$?\n"
      << "    else rc=3; cp \"$dir/build.log\" \"$log\"; fi\n"
      << "  fi\n"
      << "  if [ $rc -eq 0 ] && grep -qx \"PASS $blk $want/$want\" \"$log\"; then\n"
      << "    printf 'PASS %-9s %-18s %-26s %s\\n' \"$sim\" \"$blk\" \"$var\" \"$want/$want\"\n"
      << "  else\n"
      << "    printf 'FAIL %-9s %-18s %-26s exit %s, %s\\n' \"$sim\" \"$blk\" \"$var\" \"$rc\" \"$log\"\n"
      << "    grep -m 5 -e MISMATCH -e FAIL -e '%Error' -e 'error' \"$log\" | sed 's/^/     /'\n"
      << "    failed=1\n"
      << "  fi\n"
      << "}\n\n"
      << "for sim in $SIMS; do\n"
      << "  case $sim in\n"
      << "    icarus) command -v iverilog >/dev/null || { echo \"FAIL icarus: iverilog not found\"; failed=1; continue; } ;;\n"
      << "    verilator) command -v verilator >/dev/null || { echo \"FAIL verilator: verilator not found\"; failed=1; continue; } ;;\n"
      << "    *) echo \"unknown simulator $sim\"; exit 2 ;;\n"
      << "  esac\n"
      << "  for blk in $BLOCKS; do\n"
      << "    case $blk in\n";
    for (const BlockSpec& b : bs) {
        o << "      " << b.block << ")\n";
        for (const Variant& v : b.variants) {
            o << "        params=\"";
            for (const auto& [k, val] : v.params) o << k << "=" << val << " ";
            if (b.block == "velocity_selector") o << "OwnCycles=" << v.latency << " CordicLatency=" << v.ii;
            else if (b.block != "neighbour_select") o << "Latency=" << v.latency << " II=" << v.ii;
            o << "\"; run $sim " << b.block << " " << v.name;
            if (b.block == "neighbour_select") o << " " << nbr_packets(vectors);
            o << "\n";
        }
        o << "        ;;\n";
    }
    o << spec::control_run_cases(cb);
    o << "      *) echo \"unknown block $blk\"; exit 2 ;;\n"
      << "    esac\n  done\ndone\nexit $failed\n";
    return o.str();
}

// ---- README.md and index.html of the package ------------------------------------------

std::string package_readme(const std::vector<BlockSpec>& bs, const golden::ControllerParams& p,
                           const system::ArchitectureConfig& arch, unsigned vectors) {
    std::ostringstream o;
    o << "# mrca hardware handoff package\n\n"
      << "Generated by `mrca spec` (policy `" << golden::to_string(p.policy) << "`, architecture `" << arch.name
      << "`); `manifest.json` records the tool versions, the configuration, the source commit and the sha256 of "
         "every file. Nothing here is edited by hand.\n\n"
      << "![block diagram of the architecture](architecture.svg)\n\n"
      << "The block diagram (`architecture.svg`, from `architecture.dot`) is drawn from the architecture file: "
         "which units each robot's controller owns and which are pools behind an arbiter, with their timing.\n\n"
      << "## The control step\n\n"
      << "1. The host sends one step on `s_axis_step`: every robot's state (position, velocity, acceleration, "
         "target, free steps; " << system::kStateBytes * 8 << " bits per robot) in one beat, TUSER = the number of robots n. The scheduler "
         "takes it when idle.\n"
      << "2. The scheduler's target checker marks the robots within the tolerance of their targets ("
      << arch.scheduler_cycles << " cycles), then starts the n robot controllers.\n"
      << "3. Each controller predicts its robot on an update unit. A barrier waits until all n predictions are "
         "in.\n"
      << "4. The controller of each robot that has not arrived runs its candidate loop: the path planner's "
         "preferred velocity (CORDIC translate, then rotate), its prediction, and the collision checks against "
         "the other robots' predictions (one collision-unit beat per pair); on a collision the velocity selector "
         "proposes the next candidate, at most " << p.max_iterations << " times, then the robot stops. Every "
         "decision is registered: a request goes out " << arch.controller_cycles
      << " cycle(s) after the edge that took the last result it needs.\n"
      << "5. When every controller has its command, the scheduler sends them all on `m_axis_commands` ("
      << system::kCommandBytes * 8 << " bits per robot; TUSER = the predictions that overflowed) and takes the next step from the edge after that "
         "beat is taken.\n\n"
      << "`blocks/accelerator.md` and `blocks/scheduler.md` have the bit maps and the timing; the units' "
         "datasheets their own.\n\n"
      << "```sh\n./run_tests.sh                          # every testbench on Icarus Verilog and Verilator\n"
      << "MRCA_SPEC_SIMS=icarus ./run_tests.sh cordic   # one simulator, one block\n```\n\n"
      << "| block | datasheet | testbench | vectors | variants |\n|---|---|---|---|---|\n";
    for (const BlockSpec& b : bs) {
        std::size_t n = 0;
        for (const VectorSet& s : b.sets) n += s.inputs.size();
        o << "| " << b.block << " | [blocks/" << b.block << ".md](blocks/" << b.block << ".md) | [tb/tb_" << b.block
          << ".v](tb/tb_" << b.block << ".v) | [vectors/" << b.block << "/](vectors/" << b.block << "/) (" << n
          << ") | ";
        for (std::size_t i = 0; i < b.variants.size(); ++i) o << (i ? ", " : "") << b.variants[i].name;
        o << " |\n";
    }
    o << "\nLayout:\n\n"
      << "- `rtl/`: the Verilog-2005 sources (a copy of the project's `rtl/src/`);\n"
      << "- `blocks/<block>.md`: function, formats, ports (read from the RTL), TDATA/TUSER/TLAST bit maps, "
         "latency and II per micro-architecture, back-pressure and reset, parameters, limitations;\n"
      << "- `vectors/<block>/`: golden vectors, `<channel>.hex` for `$readmemh` (one line per beat, TDATA "
         "layout) and `inputs.jsonl` / `expected.jsonl` in the `mrca eval` format (" << vectors
      << " per set: corner cases, the thesis' tables, seeded random);\n"
      << "- `tb/tb_<block>.v`: self-checking testbenches (plain Verilog-2005), random TVALID gaps and TREADY "
         "back-pressure, every output beat compared, latency and II checked; they print `PASS <block> n/n` or "
         "the first mismatches with their vector index;\n"
      << "- `run_tests.sh`: every testbench and variant on both simulators; `index.html`: this overview.\n"
      << "- `blocks/wave/`: the datasheets' timing diagrams (SVG, and the WaveJSON they are drawn from), from a "
         "Verilated run; `*.html`: every page as HTML (`style.css`).\n";
    return o.str();
}

std::string index_html(const std::vector<BlockSpec>& bs, const golden::ControllerParams& p,
                       const system::ArchitectureConfig& arch) {
    std::ostringstream o;
    o << "<!DOCTYPE html>\n<html lang=\"en\">\n<head><meta charset=\"utf-8\"><title>mrca hardware handoff "
         "package</title></head>\n<body>\n<h1>mrca hardware handoff package</h1>\n"
      << "<p>Policy <code>" << golden::to_string(p.policy) << "</code>, architecture <code>" << arch.name
      << "</code>. Run <code>./run_tests.sh</code>; see <a href=\"README.md\">README.md</a> and <a "
         "href=\"manifest.json\">manifest.json</a>.</p>\n"
      << "<p><img src=\"architecture.svg\" alt=\"block diagram of the architecture\"></p>\n<table border=\"1\">\n"
      << "<tr><th>block</th><th>datasheet</th><th>testbench</th><th>vectors</th><th>latency / II</th></tr>\n";
    for (const BlockSpec& b : bs) {
        o << "<tr><td>" << b.block << "</td><td><a href=\"blocks/" << b.block << ".md\">blocks/" << b.block
          << ".md</a></td><td><a href=\"tb/tb_" << b.block << ".v\">tb/tb_" << b.block << ".v</a></td><td>";
        for (const VectorSet& s : b.sets) {
            const std::string dir = "vectors/" + b.block + (s.name.empty() ? "" : "/" + s.name);
            o << "<a href=\"" << dir << "/inputs.jsonl\">" << dir << "</a> (" << s.inputs.size() << ") ";
        }
        o << "</td><td>";
        for (const Variant& v : b.variants) {
            if (b.block == "velocity_selector")
                o << v.name << ": " << v.latency << " own + " << v.ii << " per CORDIC call<br>";
            else if (b.block == "neighbour_select")
                o << v.name << ": robot g L + l of n after 3 + (g + 1) n + l<br>";
            else o << v.name << ": " << v.latency << " / " << v.ii << "<br>";
        }
        o << "</td></tr>\n";
    }
    o << "</table>\n<p><a href=\"run_tests.sh\">run_tests.sh</a></p>\n</body>\n</html>\n";
    return o.str();
}

// The datasheet's timing diagrams (app/spec_wave.cpp) of one block's variants.
std::string timing_diagrams(const fs::path& out, const BlockSpec& b, const golden::ControllerParams& p,
                            const std::string& wavedrom) {
    std::vector<spec::WaveVariant> vs;
    for (const Variant& v : b.variants) {
        spec::WaveVariant w{v.name, v.micro, v.latency, v.ii, 0};
        for (const auto& [k, val] : v.params) {
            if (k == "Function") w.set = static_cast<std::size_t>(val);
            if (k == "Serial") w.micro = val ? "word_serial" : "parallel";  // the selector's: its CORDIC's
            if (k == "RotationsPerStage") w.per_stage = static_cast<unsigned>(val);
            if (k == "Stages") {
                w.cd_stages = static_cast<unsigned>(val);
                w.micro = "pipelined";  // the name make_pins takes
            }
        }
        vs.push_back(w);
    }
    std::vector<spec::WaveSet> sets;
    for (const VectorSet& s : b.sets) sets.push_back({s.unit, s.in_hex, s.out_hex, s.calls});
    return spec::timing_diagrams(out, b.block, vs, sets, p, wavedrom);
}

// ---- the command ---------------------------------------------------------------------

std::string tool_version(const std::string& cmd) { return first_line(capture(cmd + " 2>&1")); }

void check_configuration(const golden::ControllerParams& p, const system::ArchitectureConfig& arch) {
    // The RTL has its micro-architectures' timing; an architecture that
    // overrides latency or II describes hardware that does not exist.
    const std::pair<const char*, const system::UnitConfig*> units[] = {
        {"update_unit", &arch.update_unit}, {"collision_unit", &arch.collision_unit},
        {"cordic", &arch.cordic}, {"velocity_selector", &arch.velocity_selector}};
    for (const auto& [name, u] : units) {
        system::UnitConfig standard = *u;
        system::apply_micro_architecture(name, standard, p.cordic);
        if (standard.latency != u->latency || standard.ii != u->ii)
            throw UsageError(std::string("--arch: ") + name + ".latency: the architecture sets latency " +
                             std::to_string(u->latency) + ", II " + std::to_string(u->ii) + "; the '" +
                             u->micro_architecture + "' RTL has latency " + std::to_string(standard.latency) +
                             ", II " + std::to_string(standard.ii));
    }
    const golden::RvoCandidateParams rom;
    if (p.vs.rvo.speeds != rom.speeds || p.vs.rvo.headings != rom.headings)
        throw UsageError("--config: vs.rvo: the RTL's candidate ROM (velocity_selector_rom.v) is generated for " +
                         std::to_string(rom.speeds) + " speeds x " + std::to_string(rom.headings) + " headings");
}

int run_spec(const SpecOptions& o) {
    try {
        if (o.out.empty()) throw UsageError("--out: required (the package directory)");
        const golden::ControllerParams params = [&] {
            golden::ControllerParams p = load_params(o.policy, o.policy_opt->count() > 0,
                                                     o.config_opt->count() > 0 ? &o.config_file : nullptr);
            p.normalise();
            return p;
        }();
        const system::ArchitectureConfig arch =
            load_architecture(o.arch_opt->count() > 0 ? &o.arch_file : nullptr, params.cordic);
        check_configuration(params, arch);
        spec::ControlOptions control_opts{o.out, fs::path(o.out) / "rtl", o.yosys, params, arch, o.robots, o.steps, o.seed, o.icarus_steps};
        spec::check_control(control_opts);
        const std::string wavedrom = o.no_waves ? "" : spec::wavedrom_binary();
        if (!o.no_waves && wavedrom.empty())
            throw UsageError("MRCA_WAVEDROM: no yowasp-wavedrom for the timing diagrams (run 'make configure', set "
                             "MRCA_WAVEDROM, or pass --no-waves)");
        if (!o.no_waves) spec::check_models(params);

        const fs::path out(o.out);
        std::error_code ec;
        // Only a package of ours is replaced: --out . in a source tree must not
        // lose its rtl/.
        if (fs::is_directory(out) && !fs::is_empty(out)) {
            bool ours = false;
            try {
                ours = json::parse(read_all(out / "manifest.json")).value("generator", "") == "mrca spec";
            } catch (const std::exception&) {
            }
            if (!ours)
                throw UsageError("--out: " + o.out + " is not empty and holds no package of mrca spec (manifest.json); "
                                 "choose a new directory");
        }
        fs::create_directories(out, ec);
        if (ec || !fs::is_directory(out)) throw UsageError("--out: cannot create directory " + o.out);
        for (const char* sub : {"blocks", "vectors", "tb", "rtl"}) fs::remove_all(out / sub);

        // The RTL, copied: the package's testbenches and datasheets use this copy.
        const fs::path rtl = out / "rtl";
        fs::create_directories(rtl);
        std::vector<fs::path> sources;
        for (const auto& e : fs::directory_iterator(MRCA_RTL_DIR)) {
            const std::string ext = e.path().extension().string();
            if (ext == ".v" || ext == ".vh") sources.push_back(e.path());
        }
        std::sort(sources.begin(), sources.end());
        for (const fs::path& s : sources) fs::copy_file(s, rtl / s.filename(), fs::copy_options::overwrite_existing);
        std::cerr << "mrca spec: copied " << sources.size() << " RTL files to " << rtl.string() << "\n";

        std::vector<BlockSpec> bs = blocks(params, arch);
        const std::string yosys_version = synth_tool_version(o.yosys);
        {
            AreaRequest r;
            r.yosys = o.yosys;
            r.cache_dir = o.synth_cache.empty() ? (out / "build" / "synth").string() : o.synth_cache;
            synthesise_variants(bs, params, arch, r);
        }
        SplitMix64 rng{o.seed};
        const unsigned full_rate = std::max(16u, o.vectors / 10);
        for (BlockSpec& b : bs) {
            std::cerr << "mrca spec: " << b.block << ": vectors" << std::flush;
            for (VectorSet& s : b.sets) {
                std::size_t corners = 0;
                std::vector<json> in;
                if (s.unit == axis::Unit::update_unit) in = um_vectors(params, o.vectors, rng, corners);
                else if (s.unit == axis::Unit::collision_unit) in = cd_vectors(params, o.vectors, rng, corners);
                else if (s.unit == axis::Unit::velocity_selector) in = vs_vectors(params, o.vectors, rng, corners);
                else if (s.unit == axis::Unit::neighbour_select)
                    in = nbr_vectors(params, nbr_packets(o.vectors), 16, rng, corners);
                else in = cordic_vectors(s.unit == axis::Unit::cordic_rotate, o.vectors, rng, corners);
                if (in.size() > o.vectors)
                    throw UsageError("--vectors: " + std::to_string(o.vectors) + " is fewer than the " +
                                     std::to_string(in.size()) + " corner cases of " + b.block +
                                     (s.name.empty() ? "" : " " + s.name));
                for (const json& j : in) add_vector(s, j, params);
                s.corners = corners;
                const fs::path dir = out / "vectors" / b.block / s.name;
                const axis::Interface& itf = axis::interface_of(s.unit);
                auto lines = [](const std::vector<std::string>& v) {
                    std::string t;
                    for (const std::string& l : v) t += l + "\n";
                    return t;
                };
                for (std::size_t k = 0; k < itf.inputs.size(); ++k)
                    write_file(dir / (itf.inputs[k].name + ".hex"), lines(s.in_hex[k]));
                write_file(dir / (itf.outputs[0].name + ".hex"), lines(s.out_hex));
                write_file(dir / "inputs.jsonl", lines(s.inputs));
                write_file(dir / "expected.jsonl", lines(s.expected));
                if (s.unit == axis::Unit::neighbour_select) {
                    std::string t;
                    char buf[8];
                    for (unsigned c : s.calls) {
                        std::snprintf(buf, sizeof buf, "%04x\n", c);
                        t += buf;
                    }
                    write_file(dir / "packets.hex", t);
                }
                if (s.unit == axis::Unit::velocity_selector) {
                    std::string t;
                    char buf[8];
                    for (unsigned c : s.calls) {
                        std::snprintf(buf, sizeof buf, "%02x\n", c);
                        t += buf;
                    }
                    write_file(dir / "cordic_calls.hex", t);
                }
                std::cerr << " " << (s.name.empty() ? "" : s.name + " ") << s.inputs.size() << std::flush;
            }

            // Ports from the RTL; the testbench connects them by name.
            std::cerr << ", ports (yosys)" << std::flush;
            const std::vector<Port> ports = rtl_ports(o.yosys, rtl, b.module, out);
            if (b.block == "neighbour_select") {
                const VectorSet& s = b.sets.front();
                const axis::Interface& itf = axis::interface_of(s.unit);
                spec::PacketTbSpec tb;
                tb.parameters = b.params;
                tb.in_bits = itf.inputs[0].tdata_bits;
                tb.out_bits = itf.outputs[0].tdata_bits;
                tb.in_prefix = itf.inputs[0].name;
                tb.out_prefix = itf.outputs[0].name;
                const std::string dir = "vectors/" + b.block + "/";
                tb.in_file = dir + tb.in_prefix + ".hex";
                tb.out_file = dir + tb.out_prefix + ".hex";
                tb.packets_file = dir + "packets.hex";
                tb.packets = static_cast<unsigned>(s.inputs.size());
                tb.beats = static_cast<unsigned>(s.out_hex.size());
                tb.full_rate = full_rate;
                tb.timeout = 64 * 16 * 16 + 64;  // a packet of 16 robots, many times over
                for (const axis::PlacedField& f : itf.inputs[0].fields) {
                    if (f.field.name == "x") tb.x_lsb = f.lsb;
                    if (f.field.name == "y") tb.y_lsb = f.lsb;
                    if (f.field.name == "neighbour_radius") tb.radius_lsb = f.lsb;
                    if (f.field.name == "radius_none") tb.none_lsb = f.lsb;
                }
                // The testbench connects by name: every RTL port must be one it drives or watches.
                for (const Port& pt : ports)
                    if (pt.name != "aclk" && pt.name != "aresetn" && pt.name.rfind(tb.in_prefix + "_", 0) != 0 &&
                        pt.name.rfind(tb.out_prefix + "_", 0) != 0)
                        throw UsageError("rtl/" + b.module + ".v: port " + pt.name + ": not a channel of the field tables");
                write_file(out / "tb" / ("tb_" + b.block + ".v"), spec::packet_testbench(tb));
                write_file(out / "blocks" / (b.block + ".md"),
                           datasheet(b, ports, rtl_params(rtl / (b.module + ".v")), params, arch, o.vectors,
                                     yosys_version));
                std::cerr << ", datasheet, testbench\n";
                continue;
            }
            spec::TbSpec tb;
            tb.block = b.block;
            tb.module = b.module;
            tb.parameters = b.params;
            tb.vectors = o.vectors;
            tb.full_rate = full_rate;
            const Variant& v0 = b.variants.front();
            tb.selector = b.block == "velocity_selector";
            tb.latency = v0.latency;
            tb.ii = v0.ii;
            tb.own_cycles = v0.latency;
            tb.cordic_latency = v0.ii;
            long longest = 0;
            for (const Variant& v : b.variants) longest = std::max(longest, v.latency + 2 * v.ii);
            tb.timeout = 16 * longest + 64;
            for (const VectorSet& s : b.sets) {
                const axis::Interface& itf = axis::interface_of(s.unit);
                const std::string dir = "vectors/" + b.block + (s.name.empty() ? "" : "/" + s.name) + "/";
                spec::TbSet set;
                if (s.unit == axis::Unit::cordic_translate) set.condition = "Function == 0";
                if (s.unit == axis::Unit::cordic_rotate) set.condition = "Function == 1";
                set.second_input_active = "(Function == 1)";
                for (std::size_t k = 0; k < itf.inputs.size(); ++k)
                    set.inputs.push_back({itf.inputs[k].name, itf.inputs[k].tdata_bits, k == 0, dir + itf.inputs[k].name + ".hex"});
                set.output = {itf.outputs[0].name, itf.outputs[0].tdata_bits, true, dir + itf.outputs[0].name + ".hex"};
                set.calls_file = dir + "cordic_calls.hex";
                tb.sets.push_back(set);
            }
            // Every port of the RTL, mapped to the testbench's signals by its channel.
            const spec::TbSet* widest = &tb.sets.front();
            for (const spec::TbSet& s : tb.sets)
                if (s.inputs.size() > widest->inputs.size()) widest = &s;
            std::map<std::string, std::string> sig{{"aclk", "aclk"}, {"aresetn", "aresetn"}};
            const char* sfx[] = {"tvalid", "tready", "tdata", "tuser", "tlast"};
            const char* in_sig[] = {"v", "r", "d", "u", "l"};
            const char* out_sig[] = {"vo", "ro", "dout", "uo", "lo"};
            for (std::size_t k = 0; k < widest->inputs.size(); ++k)
                for (int i = 0; i < 5; ++i)
                    sig[widest->inputs[k].prefix + "_" + sfx[i]] = std::string(in_sig[i]) + std::to_string(k);
            for (int i = 0; i < 5; ++i) sig[widest->output.prefix + "_" + sfx[i]] = out_sig[i];
            for (const Port& pt : ports) {
                const auto it = sig.find(pt.name);
                if (it == sig.end())
                    throw UsageError("rtl/" + b.module + ".v: port " + pt.name + ": not a channel of the field tables");
                tb.ports.emplace_back(pt.name, it->second);
            }
            write_file(out / "tb" / ("tb_" + b.block + ".v"), spec::testbench(tb));
            std::string sheet =
                datasheet(b, ports, rtl_params(rtl / (b.module + ".v")), params, arch, o.vectors, yosys_version);
            if (!o.no_waves) sheet = spec::with_section(sheet, timing_diagrams(out, b, params, wavedrom));
            write_file(out / "blocks" / (b.block + ".md"), sheet);
            std::cerr << ", datasheet, testbench" << (o.no_waves ? "" : ", timing diagrams") << "\n";
        }

        std::cerr << "mrca spec: accelerator: " << o.steps << " steps (golden and timed models), testbench, datasheet"
                  << std::endl;
        const std::vector<spec::ControlBlock> control = spec::write_control(control_opts);
        write_file(out / "run_tests.sh", run_tests(bs, o.vectors, control));
        fs::permissions(out / "run_tests.sh", fs::perms::owner_exec | fs::perms::group_exec | fs::perms::others_exec,
                        fs::perm_options::add);
        // The block diagram, drawn from the architecture by Graphviz.
        write_file(out / "architecture.dot", spec::architecture_dot(arch, o.robots, golden::to_string(params.policy)));
        {
            const std::string cmd = "dot -Tsvg " + shell_quote((out / "architecture.dot").string()) + " -o " +
                                    shell_quote((out / "architecture.svg").string()) + " 2>/dev/null";
            if (std::system(cmd.c_str()) != 0)
                throw UsageError("architecture.svg: Graphviz 'dot' could not draw the block diagram (is graphviz "
                                 "installed?)");
        }
        write_file(out / "README.md", package_readme(bs, params, arch, o.vectors));
        write_file(out / "index.html", index_html(bs, params, arch));
        spec::link_control(out, control);

        spec::write_html(out);  // every markdown page written above, as HTML

        // The manifest: tools, configuration, source commit, every file's sha256.
        ordered_json m;
        m["generator"] = "mrca spec";
        m["mrca_version"] = MRCA_VERSION;
        const std::string src = shell_quote(MRCA_SOURCE_DIR);
        const std::string commit = first_line(capture("git -C " + src + " rev-parse HEAD 2>/dev/null"));
        m["git_commit"] = commit.empty() ? nullptr : ordered_json(commit);
        m["git_dirty"] = !capture("git -C " + src + " status --porcelain 2>/dev/null").empty();
        m["tools"] = {{"yosys", tool_version(shell_quote(o.yosys) + " -V")},
                      {"iverilog", tool_version("iverilog -V")},
                      {"verilator", tool_version("verilator --version")}};
        m["configuration"] = {{"policy", golden::to_string(params.policy)},
                              {"robots", o.robots},
                              {"vectors_per_set", o.vectors},
                              {"steps", o.steps},
                              {"icarus_steps", o.icarus_steps},
                              {"seed", o.seed},
                              {"parameters", config::to_json(params)},
                              {"architecture", system::to_json(arch)}};
        ordered_json vb = ordered_json::object();
        for (const BlockSpec& b : bs) {
            ordered_json e;
            for (const VectorSet& s : b.sets) e[s.name.empty() ? "vectors" : s.name] = s.inputs.size();
            ordered_json vars = ordered_json::array();
            for (const Variant& v : b.variants) {
                ordered_json vj;
                vj["name"] = v.name;
                vj["micro_architecture"] = v.micro;
                for (const auto& [k, val] : v.params) vj["parameters"][k] = val;
                if (b.block == "velocity_selector") {
                    vj["own_cycles"] = v.latency;
                    vj["cordic_latency"] = v.ii;
                } else if (b.block == "neighbour_select") {
                    vj["latency"] =
                        v.area_grid_bits != 0
                            ? "robot i: 3 + R_i cycles after the TLAST beat, R_i the sum over m <= i of 1 + the robots "
                              "in robot m's 3 x 3 cells"
                            : "robot i = g L + l of n (L lanes): 3 + (g + 1) n + l cycles after the TLAST beat";
                } else {
                    vj["latency"] = v.latency;
                    vj["ii"] = v.ii;
                }
                vj["in_architecture"] = v.chosen;
                vj["area"] = {{"lut", v.area.at("lut")}, {"ff", v.area.at("ff")}, {"dsp", v.area.at("dsp")},
                              {"bram", v.area.at("bram")}};
                vars.push_back(vj);
            }
            e["variants"] = vars;
            if (b.block == "neighbour_select") {
                e["units_for_robots"] = nullptr;  // inside the scheduler, not a pool of units
            } else {
                system::UnitConfig u = system::unit_config(arch, b.sets.front().unit);
                e["units_for_robots"] = u.units(o.robots);
            }
            vb[b.block] = e;
        }
        m["blocks"] = vb;
        m["control_blocks"] = spec::control_manifest(control);
        std::vector<fs::path> files;
        for (const auto& e : fs::recursive_directory_iterator(out))
            if (e.is_regular_file() && e.path().filename() != "manifest.json" &&
                fs::relative(e.path(), out).begin()->string() != "build")
                files.push_back(e.path());
        std::sort(files.begin(), files.end());
        ordered_json sums = ordered_json::object();
        for (const fs::path& f : files) sums[fs::relative(f, out).generic_string()] = sha256_hex(read_all(f));
        m["sha256"] = sums;
        write_file(out / "manifest.json", m.dump(2) + "\n");
        std::cerr << "mrca spec: wrote " << files.size() + 1 << " files to " << out.string() << "\n";
        std::cout << (out / "README.md").string() << "\n";
        return kExitOk;
    } catch (const UsageError& e) {
        std::cerr << "mrca spec: " << e.what() << "\n";
        return kExitBadInput;
    } catch (const ConfigError& e) {
        std::cerr << "mrca spec: " << e.what() << "\n";
        return kExitBadInput;
    }
}

}  // namespace

// The helpers app/spec_control.cpp borrows.
std::vector<spec::RtlPort> spec::read_ports(const std::string& yosys, const fs::path& rtl, const std::string& module,
                                            const fs::path& tmp) {
    std::vector<spec::RtlPort> out;
    for (const Port& p : rtl_ports(yosys, rtl, module, tmp)) out.push_back({p.name, p.direction, p.width});
    return out;
}
void spec::write_text(const fs::path& p, const std::string& text) { write_file(p, text); }
std::string spec::hex_bytes(const uint8_t* d, std::size_t n) { return hex_word(d, n); }

Command add_spec_command(CLI::App& app) {
    auto o = std::make_shared<SpecOptions>();
    CLI::App* sub = app.add_subcommand(
        "spec", "Write the hardware handoff package: datasheets, golden vectors, Verilog testbenches, run_tests.sh");
    sub->add_option("--out", o->out, "Package directory (created; its blocks/, vectors/, tb/, rtl/ are replaced)")
        ->type_name("DIR");
    o->arch_opt = sub->add_option("--arch", o->arch_file, "Architecture file (JSON, docs/timing.md): which "
                                                          "micro-architectures it uses")
                      ->type_name("FILE");
    o->policy_opt = sub->add_option("--policy", o->policy, "Collision-avoidance policy (sets the parameters)")
                        ->check(CLI::IsMember({"thesis", "rvo"}))
                        ->capture_default_str();
    o->config_opt = sub->add_option("--config", o->config_file, "Parameter file (JSON, docs/config.md)")->type_name("FILE");
    sub->add_option("--robots", o->robots, "Robots N: the architecture's unit counts in the manifest")
        ->check(CLI::Range(1u, 1024u))
        ->capture_default_str();
    sub->add_option("--vectors", o->vectors, "Vectors per block (per CORDIC function)")
        ->check(CLI::Range(2000u, 1000000u))
        ->capture_default_str();
    sub->add_option("--steps", o->steps, "Whole control steps of the accelerator's vectors")
        ->check(CLI::Range(1u, 100000u))
        ->capture_default_str();
    sub->add_option("--icarus-steps", o->icarus_steps, "Of those, the accelerator top's on Icarus (run_tests.sh)")
        ->check(CLI::Range(1u, 100000u))
        ->capture_default_str();
    sub->add_option("--seed", o->seed, "Seed of the random vectors")->capture_default_str();
    sub->add_option("--yosys", o->yosys, "Yosys binary (reads the RTL's ports, synthesises every variant)")
        ->capture_default_str();
    sub->add_option("--synth-cache", o->synth_cache,
                    "Keep each variant's synthesis result here and reuse it (default DIR/build/synth)")
        ->type_name("DIR");
    sub->add_flag("--no-waves", o->no_waves, "No timing diagrams (without yowasp-wavedrom, or for parameters "
                                             "without a Verilated model)");
    sub->footer("Writes DIR/README.md, index.html, manifest.json, run_tests.sh, blocks/, vectors/, tb/, rtl/ "
                "(docs/spec.md). A bad option: one line 'mrca spec: FIELD: problem', exit code 2.");
    return {sub, [o] { return run_spec(*o); }};
}

}  // namespace mrca::app
