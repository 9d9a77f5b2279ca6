// rtl/src/neighbour_select.v against tlm/golden/neighbour_select: bit for bit
// and cycle for cycle, packet by packet (a packet is one step's robots).
//
// The bench drives the pins cycle by cycle and checks in every cycle
// s_tready and m_tvalid against a reference model of the timing contract
// (docs/rtl_neighbour_select.md "Timing"), every result beat byte for byte
// (TDATA with its zero slots, TUSER = robot id, TLAST on the last robot)
// against axis::pack of the golden list, TVALID held and TDATA/TUSER/TLAST
// stable while stalled. The master drives junk while TVALID is low.
// Packet i of a run is a pure function of (seed, i); MRCA_EQUIV_SEED=<seed>
// reruns a test with another seed.
#include <gtest/gtest.h>

#include <algorithm>
#include <cinttypes>
#include <cstdio>
#include <memory>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "Vneighbour_select_n16.h"
#include "Vneighbour_select_n16g4.h"
#include "Vneighbour_select_n16l4.h"
#include "Vneighbour_select_n9.h"
#include "Vneighbour_select_n9g2.h"
#include "Vneighbour_select_n9l3.h"
#include "tlm/golden/neighbour_select.hpp"
#include "tlm/protocol/axis_fields.hpp"
#include "uc_axis_bench.hpp"

namespace {

using mrca::fixed::Q5_11;
using mrca::golden::NeighbourList;
using mrca::golden::NeighbourPosition;
using mrca::golden::NeighbourSelectParams;
namespace axis = mrca::axis;
using Bytes = std::vector<uint8_t>;

constexpr std::size_t kSlots = axis::kNeighbourSlots;  // the models' MaxNeighbours
constexpr std::size_t kRandomPackets = 100000;

// One step's robots and parameters, what the RTL must answer, and why.
struct Packet {
    std::vector<NeighbourPosition> robots;  // as sent (may exceed NMax)
    NeighbourSelectParams params;
    std::vector<NeighbourList> golden;      // for the first min(size, NMax) robots
    std::vector<Bytes> expected;
};

std::string describe(const Packet& p) {
    std::ostringstream s;
    s << "{\"robots\":[";
    for (std::size_t i = 0; i < p.robots.size(); ++i)
        s << (i ? "," : "") << "{\"x\":" << p.robots[i].x.raw() << ",\"y\":" << p.robots[i].y.raw() << "}";
    s << "]} max_neighbours " << p.params.max_neighbours << " neighbour_radius "
      << (p.params.limit_radius ? std::to_string(p.params.radius.raw()) : std::string("none"));
    return s.str();
}

std::string describe(const NeighbourList& l) {
    std::string s = "[";
    for (std::size_t k = 0; k < l.ids.size(); ++k) s += (k ? "," : "") + std::to_string(l.ids[k]);
    return s + "]";
}

Packet make_packet(std::vector<NeighbourPosition> robots, NeighbourSelectParams p, std::size_t nmax) {
    Packet pk;
    pk.robots = std::move(robots);
    pk.params = p;
    std::vector<NeighbourPosition> kept(pk.robots.begin(),
                                        pk.robots.begin() + static_cast<long>(std::min(nmax, pk.robots.size())));
    pk.golden = mrca::golden::neighbour_select_all(kept, p);
    for (const NeighbourList& l : pk.golden) pk.expected.push_back(axis::pack(l));  // throws past kSlots
    return pk;
}

// Largest list over the robots: the RTL holds kSlots.
std::size_t widest(const std::vector<NeighbourPosition>& r, const NeighbourSelectParams& p) {
    std::size_t w = 0;
    for (const NeighbourList& l : mrca::golden::neighbour_select_all(r, p)) w = std::max(w, l.count());
    return w;
}

int16_t clamp16(long v) { return static_cast<int16_t>(std::clamp<long>(v, -32768, 32767)); }

// Random packet `index` of a run: sizes 1..NMax (the ends often), clusters,
// repeated and mirrored positions (ties), radii on a robot's exact distance.
Packet random_packet(uint64_t seed, std::size_t index, std::size_t nmax) {
    std::mt19937_64 rng(uc::sample_seed(seed, index));
    const unsigned pick = rng() % 8;
    const std::size_t n = pick == 0 ? 1 : pick == 1 ? nmax : pick == 2 ? 2 : 1 + rng() % nmax;
    const long span = 1L << (2 + rng() % 14);  // 4 LSB to 16 m: ties common when small
    const long cx = static_cast<long>(rng() % 65536) - 32768, cy = static_cast<long>(rng() % 65536) - 32768;
    std::vector<NeighbourPosition> r;
    for (std::size_t i = 0; i < n; ++i) {
        const unsigned how = rng() % 10;
        if (how == 0 && !r.empty()) {
            r.push_back(r[rng() % r.size()]);  // the same place as another robot
        } else if (how == 1 && !r.empty()) {
            const NeighbourPosition& o = r[rng() % r.size()];  // mirrored: equal distances
            r.push_back({Q5_11::from_raw(clamp16(2L * cx - o.x.raw())), Q5_11::from_raw(clamp16(2L * cy - o.y.raw()))});
        } else if (how == 2) {
            r.push_back({Q5_11::from_raw(static_cast<int16_t>(rng())), Q5_11::from_raw(static_cast<int16_t>(rng()))});
        } else {
            auto c = [&](long centre) {
                return Q5_11::from_raw(clamp16(centre + static_cast<long>(rng() % (2 * span + 1)) - span));
            };
            r.push_back({c(cx), c(cy)});
        }
    }
    NeighbourSelectParams p;
    const unsigned rad = rng() % 4;
    if (rad == 0 && n > 1) {
        // A robot exactly on the boundary: along an axis or on a 3-4-5 triangle.
        const std::size_t i = rng() % n, j = (i + 1 + rng() % (n - 1)) % n;
        const long u = 1 + static_cast<long>(rng() % 1200);
        const bool diagonal = rng() % 2 == 0;
        const long radius = diagonal ? 5 * u : 5 * u + static_cast<long>(rng() % 3);
        r[j] = diagonal ? NeighbourPosition{Q5_11::from_raw(clamp16(r[i].x.raw() + 3 * u)),
                                            Q5_11::from_raw(clamp16(r[i].y.raw() - 4 * u))}
                        : NeighbourPosition{Q5_11::from_raw(clamp16(r[i].x.raw() - radius)), r[i].y};
        p.limit_radius = true;
        p.radius = Q5_11::from_raw(static_cast<int16_t>(radius));
    } else if (rad == 1) {
        p.limit_radius = true;
        p.radius = Q5_11::from_raw(static_cast<int16_t>(rng() % (std::min<long>(2 * span, 32767) + 1)));
    }
    const unsigned kk = rng() % 4;
    p.max_neighbours = static_cast<uint16_t>(kk == 0 ? 0 : kk == 1 ? 9 + rng() % 65527 : 1 + rng() % kSlots);
    if (p.max_neighbours == 0 || p.max_neighbours > kSlots) {
        if (widest(r, p) > kSlots) p.max_neighbours = static_cast<uint16_t>(1 + rng() % kSlots);  // RTL keeps 8
    }
    return make_packet(std::move(r), p, nmax);
}

// ------------------------------------------------------------------ bench

// The traffic patterns every unit's bench uses (uc_axis_bench.hpp).
using uc::Traffic;
using uc::kContinuous;
using uc::kGaps;
using uc::kBackPressure;
using uc::kHeavyBackPressure;

struct Stats {
    uint64_t packets = 0, beats = 0, cycles = 0;
    uint64_t stalled_cycles = 0, not_ready_cycles = 0;
    uint64_t exact_latency = 0;  // results valid exactly at A + 3 + (r+1) n
    // For the timing test: the first packet's figures.
    uint64_t first_latency = 0;  // TLAST acceptance -> robot 0's TVALID
    uint64_t spacing = 0;        // robot 0's TVALID -> robot 1's (0 for n = 1)
    uint64_t period = 0;         // first beat of packet 0 -> first beat of packet 1
};

template <class Model>
class Bench {
  public:
    // grid_bits 0: all pairs through `lanes` lanes; else the spatial grid.
    Bench(std::string what, std::size_t nmax, std::size_t lanes, unsigned grid_bits, uint64_t seed)
        : what_(std::move(what)), nmax_(nmax), lanes_(lanes), grid_bits_(grid_bits) {
        ctx_.randReset(2);  // registers start random: the reset must clear every one that matters
        ctx_.randSeed(static_cast<int>(seed & 0x7fffffff));
        m_ = std::make_unique<Model>(&ctx_, "dut");
        m_->aclk = 0;
        m_->aresetn = 0;
        m_->eval();
    }
    ~Bench() { m_->final(); }

    void reset() {
        m_->s_axis_robot_tvalid = 0;
        m_->m_axis_neighbours_tready = 0;
        m_->aresetn = 0;
        for (int i = 0; i < 2; ++i) {
            m_->aclk = 0;
            m_->eval();
            m_->aclk = 1;
            m_->eval();
        }
        m_->aresetn = 1;
        m_->aclk = 0;
        m_->eval();
    }

    // Streams the packets; returns "" or the first failure. stop_after > 0
    // leaves after that many cycles (for the reset test).
    std::string run(const std::vector<Packet>& packets, const Traffic& t, uint64_t seed, Stats& st,
                    uint64_t stop_after = 0) {
        reset();
        std::mt19937_64 rng(uc::mix(seed ^ 0x4E42ull));
        auto chance = [&](double p) { return p >= 1.0 || static_cast<double>(rng() >> 11) * 0x1.0p-53 < p; };
        std::vector<Bytes> beats_in;
        std::size_t pk = 0, beat = 0;   // next input beat
        bool offering = false;
        bool run_phase = false;         // reference model: RUN (else LOAD)
        std::size_t run_pk = 0, n = 0;  // the packet being computed, its robots
        uint64_t progress = 0, accept_edge = 0;
        bool out_full = false, prev_stalled = false;
        std::size_t out_index = 0, taken_in_pk = 0, done = 0;
        std::size_t next_group = 0, held = 0, next_held = 0;  // group's first robot; lanes waiting in hold
        uint64_t edge = 0, first_valid_edge = 0, first_beat_edge = 0;
        Bytes got(axis::response_bytes(axis::Unit::neighbour_select)), prev;
        uint16_t prev_user = 0;
        bool prev_last = false;
        const std::size_t in_bytes = axis::request_bytes(axis::Unit::neighbour_select);

        auto where = [&](uint64_t e) {
            return what_ + " [" + t.name + ", traffic seed " + uc::hex(seed) + "] cycle before edge " +
                   std::to_string(e) + ": ";
        };
        // Robot r = g lanes + l, in advancing edges after A: 3 + row_end[g] + l,
        // row_end[g] the issue cycles of rows 0..g: (g + 1) n for all pairs,
        // sum over m <= g of (1 + c_m) for the grid (c_m: golden::grid_row_pairs).
        std::vector<uint64_t> row_end;
        auto result_edge = [&](uint64_t r) { return 3 + row_end[r / lanes_] + r % lanes_; };

        while (done < packets.size()) {
            if (stop_after != 0 && edge >= stop_after) return "";
            if (edge > 2000 + 40 * (packets.size() + 1) * (nmax_ * nmax_ + nmax_ + 8))
                return where(edge) + "hang after " + std::to_string(done) + " packets";
            // Inputs of this cycle.
            if (!offering && pk < packets.size() && chance(t.offer)) offering = true;
            if (offering) {
                const Packet& p = packets[pk];
                uc::to_wide(m_->s_axis_robot_tdata, axis::pack(axis::NeighbourSelectRobotIn{p.robots[beat], p.params}));
                m_->s_axis_robot_tuser = static_cast<uint16_t>(rng());  // not used by the block
                m_->s_axis_robot_tlast = beat + 1 == p.robots.size();
            } else {
                Bytes junk(in_bytes);
                for (uint8_t& b : junk) b = static_cast<uint8_t>(rng());
                uc::to_wide(m_->s_axis_robot_tdata, junk);
                m_->s_axis_robot_tuser = static_cast<uint16_t>(rng());
                m_->s_axis_robot_tlast = rng() & 1;
            }
            m_->s_axis_robot_tvalid = offering;
            const bool m_ready = chance(t.ready);
            m_->m_axis_neighbours_tready = m_ready;
            m_->aclk = 0;
            m_->eval();

            const uint64_t e = edge + 1;
            const bool s_ready = m_->s_axis_robot_tready != 0;
            const bool m_valid = m_->m_axis_neighbours_tvalid != 0;
            if (s_ready != !run_phase)
                return where(e) + "s_tready is " + std::to_string(s_ready) + ", expected " + std::to_string(!run_phase);
            if (m_valid != out_full)
                return where(e) + "m_tvalid is " + std::to_string(m_valid) + ", expected " + std::to_string(out_full) +
                       " (packet " + std::to_string(run_pk) + ", robot " + std::to_string(out_index) + ")";
            if (prev_stalled && !m_valid) return where(e) + "TVALID dropped before TREADY";
            if (m_valid) {
                uc::from_wide(m_->m_axis_neighbours_tdata, got);
                const uint16_t user = m_->m_axis_neighbours_tuser;
                const bool last = m_->m_axis_neighbours_tlast != 0;
                if (prev_stalled && (got != prev || user != prev_user || last != prev_last))
                    return where(e) + "TDATA/TUSER/TLAST changed while stalled";
                const Packet& p = packets[run_pk];
                if (got != p.expected[out_index]) {
                    std::string rtl;
                    try {
                        rtl = describe(axis::unpack_neighbour_select_out(got.data(), got.size()));
                    } catch (const std::exception& ex) {
                        rtl = std::string("unreadable: ") + ex.what();
                    }
                    return where(e) + "packet " + std::to_string(run_pk) + " robot " + std::to_string(out_index) +
                           " differs: " + describe(p) + ", golden " + describe(p.golden[out_index]) + ", rtl " + rtl +
                           ", rtl tdata " + axis::tdata_hex(got.data(), got.size()) + ", golden tdata " +
                           axis::tdata_hex(p.expected[out_index].data(), p.expected[out_index].size());
                }
                if (user != out_index || last != (out_index + 1 == n))
                    return where(e) + "packet " + std::to_string(run_pk) + " robot " + std::to_string(out_index) +
                           " TUSER/TLAST " + std::to_string(user) + "/" + std::to_string(last);
                prev = got;
                prev_user = user;
                prev_last = last;
            }
            const bool fire_in = offering && s_ready;
            const bool fire_out = m_valid && m_ready;
            prev_stalled = m_valid && !m_ready;
            st.stalled_cycles += prev_stalled;
            st.not_ready_cycles += !s_ready;

            m_->aclk = 1;
            m_->eval();
            edge = e;
            ++st.cycles;

            // The reference model follows the edge: take, then load (the
            // output register may be emptied and loaded at one edge).
            const bool out_en = !out_full || m_ready;
            if (fire_out) {
                out_full = false;
                ++st.beats;
                if (++taken_in_pk == n) {
                    run_phase = false;
                    ++done;
                    ++st.packets;
                }
            }
            // A group finishes when its row's last pair leaves s3; it waits
            // while the output register cannot take its lane 0 or a held lane
            // waits. Held lanes follow one per edge the register can load.
            auto load = [&](std::size_t r) {
                out_full = true;
                out_index = r;
                if (e - accept_edge == result_edge(out_index)) ++st.exact_latency;
                if (run_pk == 0 && out_index == 0) {
                    st.first_latency = e - accept_edge;
                    first_valid_edge = e;
                }
                if (run_pk == 0 && out_index == 1) st.spacing = e - first_valid_edge;
            };
            bool loaded = false;
            if (run_phase && next_group < n) {
                const bool finishing = progress + 1 == 3 + row_end[next_group / lanes_];
                if (!finishing || (out_en && held == 0)) {
                    ++progress;
                    if (finishing) {
                        load(next_group);
                        loaded = true;
                        held = std::min(lanes_, n - next_group) - 1;
                        next_held = next_group + 1;
                        next_group += lanes_;
                    }
                }
            }
            if (!loaded && held > 0 && out_en) {
                load(next_held++);
                --held;
            }
            if (fire_in) {
                if (beat == 0 && pk == 0) first_beat_edge = e;
                if (beat == 0 && pk == 1) st.period = e - first_beat_edge;
                offering = false;
                if (++beat == packets[pk].robots.size()) {
                    run_phase = true;
                    run_pk = pk;
                    n = std::min(nmax_, packets[pk].robots.size());
                    row_end = rows_of(packets[pk], n);
                    progress = next_group = held = next_held = 0;
                    taken_in_pk = 0;
                    accept_edge = e;
                    beat = 0;
                    ++pk;
                }
            }
        }
        return "";
    }

  private:
    std::vector<uint64_t> rows_of(const Packet& p, std::size_t n) const {
        std::vector<uint64_t> end;
        uint64_t sum = 0;
        if (grid_bits_ == 0) {
            for (std::size_t g = 0; g < (n + lanes_ - 1) / lanes_; ++g) end.push_back((g + 1) * n);
            return end;
        }
        const std::vector<NeighbourPosition> kept(p.robots.begin(), p.robots.begin() + static_cast<long>(n));
        for (std::size_t c : mrca::golden::grid_row_pairs(kept, p.params, grid_bits_)) end.push_back(sum += 1 + c);
        return end;
    }

    std::string what_;
    std::size_t nmax_;
    std::size_t lanes_;
    unsigned grid_bits_;
    VerilatedContext ctx_;
    std::unique_ptr<Model> m_;
};

template <class M, std::size_t N, std::size_t L, unsigned G = 0>
struct Config {
    using Model = M;
    static constexpr std::size_t nmax = N;
    static constexpr std::size_t lanes = L;
    static constexpr unsigned grid_bits = G;
    static std::string name() {
        return "neighbour_select/NMax=" + std::to_string(N) + "/MaxNeighbours=8/Lanes=" + std::to_string(L) +
               "/GridBits=" + std::to_string(G);
    }
};
using N16 = Config<Vneighbour_select_n16, 16, 1>;
using N9 = Config<Vneighbour_select_n9, 9, 1>;
using N16L4 = Config<Vneighbour_select_n16l4, 16, 4>;
using N9L3 = Config<Vneighbour_select_n9l3, 9, 3>;
// The spatial grid: 16 x 16 cells (2 m at a 2 m radius), and 4 x 4 cells
// of at least 8 m (crowded cells, and cells off the grid at every border).
using N16G4 = Config<Vneighbour_select_n16g4, 16, 1, 4>;
using N9G2 = Config<Vneighbour_select_n9g2, 9, 1, 2>;

void print(const std::string& what, const Stats& st) {
    std::printf("%s: %" PRIu64 " packets, %" PRIu64 " result beats, %" PRIu64 " cycles, %" PRIu64
                " exactly on time, %" PRIu64 " stalled output cycles, %" PRIu64 " s_tready-low cycles\n",
                what.c_str(), st.packets, st.beats, st.cycles, st.exact_latency, st.stalled_cycles,
                st.not_ready_cycles);
}

std::vector<Packet> random_packets(uint64_t seed, std::size_t count, std::size_t nmax) {
    std::vector<Packet> v;
    v.reserve(count);
    for (std::size_t i = 0; i < count; ++i) v.push_back(random_packet(seed, i, nmax));
    return v;
}

NeighbourPosition at(int x, int y) { return {Q5_11::from_raw(static_cast<int16_t>(x)), Q5_11::from_raw(static_cast<int16_t>(y))}; }
NeighbourSelectParams prm(int k, int radius = -1) {
    NeighbourSelectParams p;
    p.max_neighbours = static_cast<uint16_t>(k);
    p.limit_radius = radius >= 0;
    p.radius = Q5_11::from_raw(static_cast<int16_t>(radius < 0 ? 0 : radius));
    return p;
}

std::vector<Packet> corner_packets(std::size_t nmax) {
    std::vector<Packet> v;
    auto add = [&](std::vector<NeighbourPosition> r, NeighbourSelectParams p) { v.push_back(make_packet(std::move(r), p, nmax)); };
    add({at(5, 5)}, prm(0));                                  // N = 1: no neighbour
    add({at(5, 5)}, prm(1, 0));
    add({at(0, 0), at(-32768, 32767)}, prm(1));               // N = 2, far apart
    add({at(0, 0), at(-32768, 32767)}, prm(0, 32767));        // 22.6 m > 16 m: out of range
    add({at(-32768, -32768), at(32767, 32767)}, prm(0));      // the largest d2, 2 * 65535^2
    add({at(0, 0), at(2048, 0), at(2049, 0), at(0, -2048)}, prm(0, 2048));  // on the boundary: in
    add({at(0, 0), at(2048, 0), at(2049, 0), at(0, -2048)}, prm(0, 2047));
    add({at(0, 0), at(3, 4), at(3, 5), at(-4, -3)}, prm(0, 5));
    add({at(0, 0), at(3000, 4000), at(100, 0), at(-4000, 3000), at(5000, 1)}, prm(2));  // ties by id
    std::vector<NeighbourPosition> same(nmax, at(77, -77));  // everyone at one place
    add(same, prm(static_cast<int>(kSlots)));
    add(same, prm(3, 0));
    std::vector<NeighbourPosition> line;
    for (std::size_t i = 0; i < nmax; ++i) line.push_back(at(static_cast<int>(1000 * i) - 8000, 0));
    add(line, prm(1));
    add(line, prm(static_cast<int>(kSlots), 1000));
    add(line, prm(65535, 2000));  // k beyond the slots, few in range
    std::vector<NeighbourPosition> corners;
    for (std::size_t i = 0; i < nmax; ++i)
        corners.push_back(at(i % 2 ? 32767 : -32768, i % 4 < 2 ? 32767 : -32768));
    add(corners, prm(static_cast<int>(kSlots)));
    // The grid's edges: robots a cell side apart with the side as the radius
    // (in range across a cell border), robots in the border cells (the cells
    // beyond are off the grid), and everyone in one cell.
    std::vector<NeighbourPosition> sides;
    for (std::size_t i = 0; i < nmax; ++i) sides.push_back(at(static_cast<int>(4096 * (i % 8)) - 16384, static_cast<int>(i / 8) * 4096 - 1));
    add(sides, prm(static_cast<int>(kSlots), 4096));
    add(sides, prm(2, 4095));
    add(corners, prm(static_cast<int>(kSlots), 32767));
    add(corners, prm(static_cast<int>(kSlots), 4096));
    add(same, prm(static_cast<int>(kSlots), 1));
    // Beats past NMax are taken and dropped: the answer is for the first NMax.
    std::vector<NeighbourPosition> longer = line;
    for (int i = 0; i < 3; ++i) longer.push_back(at(-8000 + 1, 1));
    add(longer, prm(4));
    return v;
}

template <class C>
class NeighbourSelectEquiv : public ::testing::Test {};
using Configs = ::testing::Types<N16, N9, N16L4, N9L3, N16G4, N9G2>;
class ConfigNames {
  public:
    template <class T>
    static std::string GetName(int) {
        return (T::nmax == 16 ? "NMax16" : "NMax9") + (T::lanes == 1 ? std::string() : "Lanes" + std::to_string(T::lanes)) +
               (T::grid_bits == 0 ? std::string() : "Grid" + std::to_string(T::grid_bits));
    }
};
TYPED_TEST_SUITE(NeighbourSelectEquiv, Configs, ConfigNames);

// Latency and II as numbers, from the first two packets of a continuous run:
// TLAST accepted at edge A, robot r = g L + l's result valid at
// A + 3 + (g + 1) n + l (L lanes); one result every n cycles with one lane,
// every cycle within a group with several; a packet every
// (n - 1) + 3 + G n + l_last + 2 cycles (G groups, l_last the last robot's
// lane): n^2 + n + 4 with one lane. Typed literals, per lane count.
TYPED_TEST(NeighbourSelectEquiv, LatencyAndIiAreTheDocumentedNumbers) {
    using C = TypeParam;
    struct Expect {
        std::size_t lanes;
        bool grid;
        std::size_t n;
        uint64_t first_latency, spacing, period;
    };
    // The grid without a radius is one cell: every row is a start cycle and
    // n pairs, n + 1 cycles, a packet every n^2 + 2n + 4.
    const Expect kAll[] = {
        {1, false, 1, 4u, 0u, 6u},  {1, false, 2, 5u, 2u, 10u}, {1, false, 5, 8u, 5u, 34u},
        {1, false, 9, 12u, 9u, 94u}, {1, false, 16, 19u, 16u, 276u},
        {4, false, 1, 4u, 0u, 6u},  {4, false, 2, 5u, 1u, 9u},  {4, false, 5, 8u, 1u, 19u},
        {4, false, 9, 12u, 1u, 40u}, {4, false, 16, 19u, 1u, 87u},
        {3, false, 1, 4u, 0u, 6u},  {3, false, 2, 5u, 1u, 9u},  {3, false, 5, 8u, 1u, 20u}, {3, false, 9, 12u, 1u, 42u},
        {1, true, 1, 5u, 0u, 7u},   {1, true, 2, 6u, 3u, 12u},  {1, true, 5, 9u, 6u, 39u},
        {1, true, 9, 13u, 10u, 103u}, {1, true, 16, 20u, 17u, 292u},
    };
    std::vector<Expect> kTable;
    for (const Expect& x : kAll)
        if (x.lanes == C::lanes && x.grid == (C::grid_bits != 0)) kTable.push_back(x);
    ASSERT_FALSE(kTable.empty());
    for (const Expect& x : kTable) {
        if (x.n > C::nmax) continue;
        std::vector<NeighbourPosition> r;
        for (std::size_t i = 0; i < x.n; ++i) r.push_back(at(static_cast<int>(i * 300), static_cast<int>(i * 7)));
        const std::vector<Packet> two = {make_packet(r, prm(static_cast<int>(kSlots)), C::nmax), make_packet(r, prm(1), C::nmax)};
        Bench<typename C::Model> b(C::name(), C::nmax, C::lanes, C::grid_bits, 3);
        Stats st;
        ASSERT_EQ(b.run(two, kContinuous, 3, st), "");
        EXPECT_EQ(st.first_latency, x.first_latency) << C::name() << " n " << x.n;
        EXPECT_EQ(st.spacing, x.spacing) << C::name() << " n " << x.n;
        EXPECT_EQ(st.period, x.period) << C::name() << " n " << x.n;
        EXPECT_EQ(st.exact_latency, 2 * x.n) << C::name() << " n " << x.n;
    }
}

// The grid's latency follows where the robots are: 5 robots (cells along x
// 8, 9, 11, 11 and one far off in y, at 2 m cells) at a 2 m radius. With
// 16 x 16 cells each row walks 2, 2, 2, 2, 1 robots; with 4 x 4 cells (8 m)
// 5, 5, 5, 4, 4. Row i takes 1 + c_i cycles; typed literals.
template <class C>
class NeighbourSelectGrid : public ::testing::Test {};
using GridConfigs = ::testing::Types<N16G4, N9G2>;
TYPED_TEST_SUITE(NeighbourSelectGrid, GridConfigs, ConfigNames);

TYPED_TEST(NeighbourSelectGrid, LatencyFollowsTheRobotsInEachRowsThreeByThreeCells) {
    using C = TypeParam;
    const std::vector<NeighbourPosition> r = {at(0, 0), at(4096, 0), at(12288, 100), at(14000, -100), at(0, 30000)};
    const bool fine = C::grid_bits == 4;
    const uint64_t first = fine ? 6u : 9u, spacing = fine ? 3u : 6u, period = fine ? 23u : 37u;
    const std::vector<Packet> two = {make_packet(r, prm(static_cast<int>(kSlots), 4096), C::nmax),
                                     make_packet(r, prm(1, 4096), C::nmax)};
    Bench<typename C::Model> b(C::name(), C::nmax, C::lanes, C::grid_bits, 3);
    Stats st;
    ASSERT_EQ(b.run(two, kContinuous, 3, st), "");
    EXPECT_EQ(st.first_latency, first) << C::name();
    EXPECT_EQ(st.spacing, spacing) << C::name();
    EXPECT_EQ(st.period, period) << C::name();
    EXPECT_EQ(st.exact_latency, 10u) << C::name();
    // Spread over the plane at a small radius the grid walks few pairs: 16
    // robots 3 m apart on a line (or 9), each row its own cell and one
    // neighbour's at most, against n + 1 cycles a row in one cell.
    std::vector<NeighbourPosition> line;
    for (std::size_t i = 0; i < C::nmax; ++i) line.push_back(at(static_cast<int>(6144 * (i % 9)) - 27000, static_cast<int>(i / 9) * 9000));
    Stats spread, packed;
    ASSERT_EQ(b.run({make_packet(line, prm(static_cast<int>(kSlots), 2048), C::nmax)}, kContinuous, 4, spread), "");
    ASSERT_EQ(b.run({make_packet(line, prm(static_cast<int>(kSlots)), C::nmax)}, kContinuous, 4, packed), "");
    EXPECT_EQ(spread.exact_latency, C::nmax);
    EXPECT_LT(spread.cycles * (fine ? 3 : 1), packed.cycles) << C::name();
}

TYPED_TEST(NeighbourSelectEquiv, CornerCasesBitExactWithGolden) {
    using C = TypeParam;
    const std::vector<Packet> v = corner_packets(C::nmax);
    for (const Traffic* t : {&kContinuous, &kBackPressure, &kHeavyBackPressure}) {
        Bench<typename C::Model> b(C::name(), C::nmax, C::lanes, C::grid_bits, 5);
        Stats st;
        ASSERT_EQ(b.run(v, *t, 5, st), "");
        ASSERT_EQ(st.packets, v.size());
        print(C::name() + " corner cases, " + t->name, st);
    }
}

// The main run: 100,000 random packets back to back, output always ready;
// every result bit-exact with golden and exactly on time.
TYPED_TEST(NeighbourSelectEquiv, RandomPacketsBitExactWithGoldenBackToBack) {
    using C = TypeParam;
    const uint64_t seed = uc::seed_or(0x4E420000u + C::nmax + 256 * (C::lanes - 1) + 4096 * C::grid_bits);
    const std::vector<Packet> v = random_packets(seed, kRandomPackets, C::nmax);
    std::size_t beats = 0, full_lists = 0, radius_cut = 0, empty = 0;
    for (const Packet& p : v) {
        beats += p.golden.size();
        for (const NeighbourList& l : p.golden) {
            full_lists += l.count() == kSlots;
            empty += l.count() == 0;
        }
        radius_cut += p.params.limit_radius;
    }
    // The run proves little unless full, partial and empty lists all occur.
    EXPECT_GT(full_lists, beats / 50);
    EXPECT_GT(empty, beats / 50);
    EXPECT_GT(radius_cut, v.size() / 4);
    Bench<typename C::Model> b(C::name(), C::nmax, C::lanes, C::grid_bits, seed);
    Stats st;
    ASSERT_EQ(b.run(v, kContinuous, seed, st), "");
    ASSERT_EQ(st.packets, kRandomPackets);
    EXPECT_EQ(st.beats, beats);
    EXPECT_EQ(st.exact_latency, beats) << C::name() << ": every result must be valid at A + 3 + (g + 1) n + l";
    EXPECT_EQ(st.stalled_cycles, 0u);
    print(C::name() + " random, continuous", st);
}

// 100,000 more random packets (40,000 with random TVALID gaps, 40,000 with
// gaps and TREADY back-pressure, 20,000 with heavy back-pressure): every
// result bit-exact with golden, held stable while stalled.
TYPED_TEST(NeighbourSelectEquiv, RandomPacketsBitExactWithGoldenUnderInputGapsAndBackPressure) {
    using C = TypeParam;
    uint64_t mode = 0;
    std::size_t total = 0;
    for (const Traffic* t : {&kGaps, &kBackPressure, &kHeavyBackPressure}) {
        const uint64_t seed = uc::seed_or(0x4E421000u + C::nmax + 256 * (C::lanes - 1) + 4096 * C::grid_bits + 64 * mode++);
        const std::size_t n = t == &kHeavyBackPressure ? kRandomPackets / 5 : 2 * kRandomPackets / 5;
        total += n;
        const std::vector<Packet> v = random_packets(seed, n, C::nmax);
        Bench<typename C::Model> b(C::name(), C::nmax, C::lanes, C::grid_bits, seed);
        Stats st;
        ASSERT_EQ(b.run(v, *t, seed, st), "");
        ASSERT_EQ(st.packets, n);
        if (t->ready < 1.0) {
            EXPECT_GT(st.stalled_cycles, n) << C::name() << ": the traffic must stall the output";
        }
        print(C::name() + " random, " + t->name, st);
    }
    EXPECT_EQ(total, kRandomPackets);
}

// Reset in the middle of a back-pressured stream: the block forgets the
// packet in flight, then works from a clean state.
TYPED_TEST(NeighbourSelectEquiv, ResetMidStreamForgetsThePacketInFlight) {
    using C = TypeParam;
    const uint64_t seed = uc::seed_or(0x4E422000u + C::nmax + 256 * (C::lanes - 1) + 4096 * C::grid_bits);
    Bench<typename C::Model> b(C::name(), C::nmax, C::lanes, C::grid_bits, seed);
    for (uint64_t stop : {7u, 40u, 333u, 1501u}) {
        const std::vector<Packet> v = random_packets(seed + stop, 300, C::nmax);
        Stats junk;
        ASSERT_EQ(b.run(v, kBackPressure, seed + stop, junk, stop), "");
        Stats st;
        ASSERT_EQ(b.run(v, kBackPressure, seed + stop + 1, st), "");  // run() starts with a reset
        ASSERT_EQ(st.packets, v.size());
    }
}

// The RTL takes its field places from mrca_axis_fields.vh, and places id
// slot s at Id0Lsb + s * Id0Span: the slots must be consecutive 16-bit fields.
TEST(NeighbourSelectPacking, IdSlotsAreConsecutiveFieldsAsTheRtlAssumes) {
    const axis::Interface& i = axis::interface_of(axis::Unit::neighbour_select);
    ASSERT_EQ(i.inputs.size(), 1u);
    ASSERT_EQ(i.outputs.size(), 1u);
    const axis::Channel& in = i.inputs[0];
    EXPECT_EQ(in.name, "s_axis_robot");
    EXPECT_EQ(in.tdata_bits, 72u);
    const unsigned lsb_in[] = {0, 16, 32, 48, 64};
    for (std::size_t k = 0; k < 5; ++k) EXPECT_EQ(in.fields[k].lsb, lsb_in[k]) << in.fields[k].field.name;
    EXPECT_EQ(in.fields[3].field.width, 15u);
    const axis::Channel& out = i.outputs[0];
    EXPECT_EQ(out.name, "m_axis_neighbours");
    EXPECT_EQ(out.tdata_bits, 16u * (kSlots + 1));
    for (std::size_t k = 0; k <= kSlots; ++k) EXPECT_EQ(out.fields[k].lsb, 16u * k);
    // A list packs its ids in order and zeros the unused slots.
    NeighbourList l;
    l.ids = {3, 1};
    const Bytes b = axis::pack(l);
    EXPECT_EQ(axis::tdata_hex(b.data(), b.size()), "0x0000_0000_0000_0000_0000_0000_0001_0003_0002");
}

}  // namespace
