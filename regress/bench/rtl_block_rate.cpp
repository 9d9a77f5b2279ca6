// Benchmark: evaluations per wall-clock second of each block that has an RTL
// twin, three ways on the same M seeded random vectors:
//   golden  the bit-exact function (golden::update_unit, ...) on the unpacked inputs;
//   tlm     the TLM block (blocks::UpdateUnit, ..., a protocol::TimedTarget) behind a
//           protocol::TimedInitiator, all M requests back-to-back (transport_batch);
//   rtl     the Verilated twin (rtl::RtlUnit over rtl::make_pins) driven the same way.
// One process, one elaboration: every unit and initiator is built before
// sc_start, and one SC_THREAD runs the phases in turn (R repetitions; in each,
// every block, the three implementations in an order rotated per repetition
// so that drifting machine load hits them alike). A verification pass first
// (not timed) checks RTL == TLM == golden bytes and every transaction's
// timing (arrival, END_REQ, ready, BEGIN_RESP) RTL == TLM; each timed phase
// checks the bytes and the simulated cycles again. Any difference aborts
// (exit 1) naming block, vector and TDATA, so the numbers are of a correct run.
//   rtl_block_rate [--vectors M] [--seed K] [--reps R] [--blocks NAME,...] [--out FILE.json]
// Prints the JSON document on stdout (and writes it to --out); medians over
// the R repetitions of evaluations per wall second (steady_clock) and, beside
// them, per CPU second of the process (less disturbed on a shared machine);
// ratios are medians of the per-repetition ratios (the implementations of one
// repetition ran within a second of each other). The golden phase repeats
// the M vectors until it has run 50 ms. --blocks picks rows of block_table()
// by name (update_unit.iterative, ...).
// run_rtl_bench.py merges it into build/bench/rtl_bench.json.
#include <algorithm>
#include <chrono>
#include <cstdint>
#include <ctime>
#include <fstream>
#include <functional>
#include <iostream>
#include <memory>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>
#include <systemc>

#include "rtl/bridge/axis_pins.hpp"
#include "regress/common/random_states.hpp"
#include "rtl/bridge/rtl_unit.hpp"
#include "tlm/blocks/collision_unit.hpp"
#include "tlm/blocks/cordic.hpp"
#include "tlm/blocks/update_unit.hpp"
#include "tlm/golden/collision_unit.hpp"
#include "tlm/golden/robot_controller.hpp"
#include "tlm/golden/update_unit.hpp"
#include "tlm/protocol/axis_fields.hpp"
#include "tlm/protocol/timed_initiator.hpp"
#include "tlm/protocol/timed_target.hpp"
#include "tlm/system/architecture.hpp"

using namespace mrca;
using axis::Bytes;
using sc_core::sc_time;

namespace {

using Clock = std::chrono::steady_clock;

// CPU time of the process (single-threaded): what a shared machine disturbs
// less than the wall clock; reported beside it.
double cpu_now() {
    timespec t{};
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
    return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}
const sc_time kPeriod(10, sc_core::SC_NS);  // the default architecture's 100 MHz
constexpr double kGoldenMinWall = 0.05;     // golden: repeat the M vectors until this many seconds

// ---------------------------------------------------------------------------
// Random inputs: mostly anything, sometimes the int16 extremes and zero
// (mrca::test::any16), so saturation paths are exercised too.

using mrca::test::any16;

fixed::Q5_11 q(std::mt19937_64& rng) { return fixed::Q5_11::from_raw(any16(rng)); }

Bytes random_update_unit(std::mt19937_64& rng) {
    golden::UpdateUnitIn in;
    in.x = q(rng);
    in.y = q(rng);
    in.vx = q(rng);
    in.vy = q(rng);
    in.ax = q(rng);
    in.ay = q(rng);
    in.t = rng() % 2 ? static_cast<uint16_t>(rng() % 64) : static_cast<uint16_t>(rng());
    return axis::pack(in);
}

Bytes random_collision_unit(std::mt19937_64& rng) {
    golden::CollisionUnitIn in;
    in.x1 = q(rng);
    in.y1 = q(rng);
    in.vx1 = q(rng);
    in.vy1 = q(rng);
    in.x2 = q(rng);
    in.y2 = q(rng);
    in.vx2 = q(rng);
    in.vy2 = q(rng);
    in.r2 = fixed::Q10_22::from_raw(rng() % 4 ? static_cast<uint32_t>(rng() % 400000) : static_cast<uint32_t>(rng()));
    return axis::pack(in);
}

fixed::Fix16_14 unit_range(std::mt19937_64& rng) {
    return fixed::Fix16_14::from_raw(static_cast<int16_t>(static_cast<int>(rng() % 32769) - 16384));
}

Bytes random_cordic_translate(std::mt19937_64& rng) {
    return axis::pack(axis::CordicTranslateIn{unit_range(rng), unit_range(rng)});
}

Bytes random_cordic_rotate(std::mt19937_64& rng) {
    const auto phase = fixed::Fix16_13::from_raw(static_cast<int16_t>(static_cast<int>(rng() % 51473) - 25736));
    return axis::pack(axis::CordicRotateIn{unit_range(rng), unit_range(rng), phase});
}

// The CORDIC functions in the (input, params) shape of the other units.
golden::CordicTranslateOut cordic_translate_of(const axis::CordicTranslateIn& in, const golden::CordicParams& p) {
    return golden::cordic_translate(in.x, in.y, p);
}
golden::CordicRotateOut cordic_rotate_of(const axis::CordicRotateIn& in, const golden::CordicParams& p) {
    return golden::cordic_rotate(in.x, in.y, in.phase, p);
}

// ---------------------------------------------------------------------------
// The golden side: the function on unpacked inputs (no TDATA packing in the
// timed loop), outputs kept in a vector so that nothing is optimised away.

class GoldenKernel {
  public:
    virtual ~GoldenKernel() = default;
    virtual void run() = 0;                              // every vector once
    virtual Bytes packed(std::size_t i) const = 0;       // output i as response TDATA
};

template <class In, class Out, class Params>
class GoldenKernelOf : public GoldenKernel {
  public:
    using Fn = Out (*)(const In&, const Params&);
    GoldenKernelOf(Fn fn, const Params& p, std::vector<In> in) : fn_(fn), p_(p), in_(std::move(in)), out_(in_.size()) {}
    void run() override {
        for (std::size_t i = 0; i < in_.size(); ++i) out_[i] = fn_(in_[i], p_);
    }
    Bytes packed(std::size_t i) const override { return axis::pack(out_[i]); }

  private:
    Fn fn_;
    Params p_;
    std::vector<In> in_;
    std::vector<Out> out_;
};

// ---------------------------------------------------------------------------
// The blocks with an RTL twin. One row per (block, micro-architecture); the
// RTL variant follows the micro-architecture and the parameters
// (rtl::make_pins, rtl/CMakeLists.txt). To add a block (CORDIC, velocity
// selector, once rtl/bridge has their pins): a random request generator, a
// golden kernel, the TLM block's constructor and the pins' factory, then a
// row in block_table(). Nothing else in this file names a block.

struct BlockSpec {
    std::string block;               // the architecture's unit name (apply_micro_architecture)
    std::string micro_architecture;  // tlm/system/architecture.hpp
    mrca::axis::Unit unit;
    std::function<Bytes(std::mt19937_64&)> random_request;
    std::function<std::unique_ptr<GoldenKernel>(const golden::ControllerParams&, const std::vector<Bytes>&)> golden;
    std::function<std::unique_ptr<protocol::TimedTarget>(const char* name, const protocol::UnitTiming&,
                                                         const golden::ControllerParams&)>
        tlm;
    std::function<std::unique_ptr<rtl::AxisPins>(const std::string& micro_architecture,
                                                 const golden::ControllerParams&)>
        pins;
    std::string name() const {
        const std::string channel = unit == mrca::axis::Unit::cordic_translate ? "_translate"
                                    : unit == mrca::axis::Unit::cordic_rotate  ? "_rotate"
                                                                         : "";
        return block + channel + "." + micro_architecture;
    }
};

std::vector<BlockSpec> block_table() {
    const auto um_golden = [](const golden::ControllerParams& p, const std::vector<Bytes>& req) {
        std::vector<golden::UpdateUnitIn> in;
        for (const Bytes& b : req) in.push_back(axis::unpack_update_unit_in(b.data(), b.size()));
        return std::unique_ptr<GoldenKernel>(
            new GoldenKernelOf<golden::UpdateUnitIn, golden::UpdateUnitOut, golden::UpdateUnitParams>(
                &golden::update_unit, p.um, std::move(in)));
    };
    const auto um_tlm = [](const char* name, const protocol::UnitTiming& t, const golden::ControllerParams& p) {
        return std::unique_ptr<protocol::TimedTarget>(new blocks::UpdateUnit(name, t, p.um));
    };
    const auto um_pins = [](const std::string& m, const golden::ControllerParams& p) {
        return rtl::make_pins(mrca::axis::Unit::update_unit, m, p);
    };
    const auto cd_golden = [](const golden::ControllerParams& p, const std::vector<Bytes>& req) {
        std::vector<golden::CollisionUnitIn> in;
        for (const Bytes& b : req) in.push_back(axis::unpack_collision_unit_in(b.data(), b.size()));
        return std::unique_ptr<GoldenKernel>(
            new GoldenKernelOf<golden::CollisionUnitIn, golden::CollisionUnitOut, golden::CollisionUnitParams>(
                &golden::collision_unit, p.cd, std::move(in)));
    };
    const auto cd_tlm = [](const char* name, const protocol::UnitTiming& t, const golden::ControllerParams& p) {
        return std::unique_ptr<protocol::TimedTarget>(new blocks::CollisionUnit(name, t, p.cd));
    };
    const auto cd_pins = [](const std::string& m, const golden::ControllerParams& p) {
        return rtl::make_pins(mrca::axis::Unit::collision_unit, m, p);
    };
    const auto tr_golden = [](const golden::ControllerParams& p, const std::vector<Bytes>& req) {
        std::vector<axis::CordicTranslateIn> in;
        for (const Bytes& b : req) in.push_back(axis::unpack_cordic_translate_in(b.data(), b.size()));
        return std::unique_ptr<GoldenKernel>(
            new GoldenKernelOf<axis::CordicTranslateIn, golden::CordicTranslateOut, golden::CordicParams>(
                &cordic_translate_of, p.cordic, std::move(in)));
    };
    const auto rot_golden = [](const golden::ControllerParams& p, const std::vector<Bytes>& req) {
        std::vector<axis::CordicRotateIn> in;
        for (const Bytes& b : req) in.push_back(axis::unpack_cordic_rotate_in(b.data(), b.size()));
        return std::unique_ptr<GoldenKernel>(new GoldenKernelOf<axis::CordicRotateIn, golden::CordicRotateOut,
                                                                golden::CordicParams>(&cordic_rotate_of, p.cordic,
                                                                                      std::move(in)));
    };
    const auto cordic_tlm = [](bool rotate) {
        return [rotate](const char* name, const protocol::UnitTiming& t, const golden::ControllerParams& p) {
            return blocks::make_cordic_channel(name, rotate, t, p.cordic);
        };
    };
    const auto cordic_pins = [](bool rotate) {
        return [rotate](const std::string& m, const golden::ControllerParams& p) {
            return rtl::make_pins(rotate ? mrca::axis::Unit::cordic_rotate : mrca::axis::Unit::cordic_translate, m, p);
        };
    };
    return {
        {"update_unit", "iterative", mrca::axis::Unit::update_unit, random_update_unit, um_golden, um_tlm, um_pins},
        {"update_unit", "pipelined", mrca::axis::Unit::update_unit, random_update_unit, um_golden, um_tlm, um_pins},
        {"collision_unit", "iterative", mrca::axis::Unit::collision_unit, random_collision_unit, cd_golden, cd_tlm,
         cd_pins},
        {"collision_unit", "pipelined", mrca::axis::Unit::collision_unit, random_collision_unit, cd_golden, cd_tlm,
         cd_pins},
        {"cordic", "parallel", mrca::axis::Unit::cordic_translate, random_cordic_translate, tr_golden, cordic_tlm(false),
         cordic_pins(false)},
        {"cordic", "parallel", mrca::axis::Unit::cordic_rotate, random_cordic_rotate, rot_golden, cordic_tlm(true),
         cordic_pins(true)},
        {"cordic", "word_serial", mrca::axis::Unit::cordic_rotate, random_cordic_rotate, rot_golden, cordic_tlm(true),
         cordic_pins(true)},
        // Not here: the velocity selector, whose TLM twin is no TimedTarget
        // (a threaded target calling CORDIC channels); its speed shows in
        // run_rtl_bench.py's closed-loop configurations with vs.
    };
}

// ---------------------------------------------------------------------------

enum Impl { kGolden = 0, kTlm = 1, kRtl = 2 };
const char* const kImplNames[] = {"golden", "tlm", "rtl"};

struct Phase {  // one timed run of one implementation
    double wall_s = 0;
    double cpu_s = 0;
    uint64_t evaluations = 0;
    uint64_t sim_cycles = 0;    // first BEGIN_REQ to last response (SystemC sides)
    uint64_t model_cycles = 0;  // RTL only: edges the Verilated model was clocked
    double rate() const { return evaluations / wall_s; }
    double cpu_rate() const { return evaluations / cpu_s; }
};

// Everything of one block row: its vectors, its units (built before sc_start).
struct Case {
    BlockSpec spec;
    protocol::UnitTiming timing;
    std::vector<protocol::AxisRequest> requests;
    std::vector<Bytes> expected;  // golden response bytes
    std::unique_ptr<GoldenKernel> golden;
    std::unique_ptr<protocol::TimedTarget> tlm;
    std::unique_ptr<rtl::RtlUnit> rtl;
    std::unique_ptr<protocol::TimedInitiator> tlm_port, rtl_port;
    std::string variant;
    std::vector<Phase> phases[3];  // per implementation, one per repetition
};

std::string hex(const Bytes& b) { return axis::tdata_hex(b.data(), b.size()); }

class Sequencer : public sc_core::sc_module {
  public:
    Sequencer(const sc_core::sc_module_name& name, std::vector<Case>& cases, unsigned reps)
        : sc_module(name), cases_(cases), reps_(reps) {
        SC_HAS_PROCESS(Sequencer);
        SC_THREAD(run);
    }
    std::string error;  // empty: every phase checked out

  private:
    void run() {
        try {
            for (Case& c : cases_) verify_pass(c);
            for (unsigned r = 0; r < reps_; ++r)
                for (Case& c : cases_)
                    for (unsigned k = 0; k < 3; ++k) {
                        const Impl impl = static_cast<Impl>((k + r) % 3);
                        c.phases[impl].push_back(impl == kGolden ? golden_phase(c) : sim_phase(c, impl));
                    }
        } catch (const std::exception& e) {
            error = e.what();
        }
        // Returning leaves no event pending: sc_start ends by starvation.
    }

    // Starts a SystemC phase at a clock edge, well after the previous phase
    // (an idle RtlUnit skips the gap without clocking).
    static void align() {
        const uint64_t p = kPeriod.value();
        const uint64_t now = sc_core::sc_time_stamp().value();
        sc_core::wait(sc_time::from_value((now + p - 1) / p * p + 100 * p - now));
    }

    static void fail(const Case& c, const std::string& what) {
        throw std::runtime_error(c.spec.name() + " (" + c.variant + "): " + what);
    }

    void check_bytes(const Case& c, const char* impl, const std::vector<Bytes>& got) const {
        if (got.size() != c.expected.size())
            fail(c, std::string(impl) + ": " + std::to_string(got.size()) + " responses for " +
                        std::to_string(c.expected.size()) + " requests");
        for (std::size_t i = 0; i < got.size(); ++i)
            if (got[i] != c.expected[i])
                fail(c, std::string(impl) + " differs from golden at vector " + std::to_string(i) + " (TDATA " +
                            hex(c.requests[i].tdata) + "): " + impl + " " + hex(got[i]) + ", golden " +
                            hex(c.expected[i]));
    }

    // Untimed: bytes of all three and every transaction's timing RTL == TLM.
    void verify_pass(Case& c) {
        c.golden->run();
        for (std::size_t i = 0; i < c.expected.size(); ++i)
            if (c.golden->packed(i) != c.expected[i]) fail(c, "golden kernel differs at vector " + std::to_string(i));
        std::vector<protocol::TransactionTiming> tt[2];
        c.tlm->set_observer([&](const protocol::TransactionTiming& t) { tt[0].push_back(t); });
        c.rtl->set_observer([&](const protocol::TransactionTiming& t) { tt[1].push_back(t); });
        align();
        const sc_time start = sc_core::sc_time_stamp();
        check_bytes(c, "tlm", c.tlm_port->transport_batch(c.requests, axis::response_bytes(c.spec.unit)));
        const sc_time tlm_end = sc_core::sc_time_stamp();
        align();
        const sc_time shift = sc_core::sc_time_stamp() - start;  // the RTL pass runs this much later
        check_bytes(c, "rtl", c.rtl_port->transport_batch(c.requests, axis::response_bytes(c.spec.unit)));
        c.tlm->set_observer(nullptr);
        c.rtl->set_observer(nullptr);
        if (tt[0].size() != c.requests.size() || tt[1].size() != c.requests.size())
            fail(c, "observer saw " + std::to_string(tt[0].size()) + " TLM and " + std::to_string(tt[1].size()) +
                        " RTL transactions");
        for (std::size_t i = 0; i < c.requests.size(); ++i) {
            const protocol::TransactionTiming &a = tt[0][i], &b = tt[1][i];
            if (a.arrival + shift != b.arrival || a.accept + shift != b.accept || a.ready + shift != b.ready ||
                a.begin_resp + shift != b.begin_resp || a.tuser != b.tuser || a.ok != b.ok) {
                std::ostringstream s;
                s << "timing differs at vector " << i << " (TDATA " << hex(c.requests[i].tdata) << "): TLM accept "
                  << (a.accept - start) << " ready " << (a.ready - start) << ", RTL accept "
                  << (b.accept - start - shift) << " ready " << (b.ready - start - shift);
                fail(c, s.str());
            }
        }
        if (sc_core::sc_time_stamp() - start - shift != tlm_end - start) fail(c, "the passes took different times");
    }

    Phase golden_phase(Case& c) const {
        Phase ph;
        const double c0 = cpu_now();
        const auto t0 = Clock::now();
        do {
            c.golden->run();
            ph.evaluations += c.requests.size();
            ph.wall_s = std::chrono::duration<double>(Clock::now() - t0).count();
        } while (ph.wall_s < kGoldenMinWall);
        ph.cpu_s = cpu_now() - c0;
        for (std::size_t i = 0; i < c.expected.size(); ++i)
            if (c.golden->packed(i) != c.expected[i]) fail(c, "golden kernel differs at vector " + std::to_string(i));
        return ph;
    }

    Phase sim_phase(Case& c, Impl impl) const {
        protocol::TimedInitiator& port = impl == kTlm ? *c.tlm_port : *c.rtl_port;
        Phase ph;
        align();
        const sc_time start = sc_core::sc_time_stamp();
        const uint64_t model0 = impl == kRtl ? c.rtl->rtl_stats().model_cycles : 0;
        const double c0 = cpu_now();
        const auto t0 = Clock::now();
        const std::vector<Bytes> got = port.transport_batch(c.requests, axis::response_bytes(c.spec.unit));
        ph.wall_s = std::chrono::duration<double>(Clock::now() - t0).count();
        ph.cpu_s = cpu_now() - c0;
        ph.evaluations = c.requests.size();
        ph.sim_cycles = (sc_core::sc_time_stamp() - start).value() / kPeriod.value();
        if (impl == kRtl) ph.model_cycles = c.rtl->rtl_stats().model_cycles - model0;
        check_bytes(c, kImplNames[impl], got);
        // The simulated time must be the same on both sides (timing identical).
        const std::vector<Phase>& other = c.phases[impl == kTlm ? kRtl : kTlm];
        if (!other.empty() && other.front().sim_cycles != ph.sim_cycles)
            fail(c, std::string(kImplNames[impl]) + " took " + std::to_string(ph.sim_cycles) + " cycles, the other " +
                        std::to_string(other.front().sim_cycles));
        return ph;
    }

    std::vector<Case>& cases_;
    unsigned reps_;
};

double median(std::vector<double> v) {
    std::sort(v.begin(), v.end());
    const std::size_t n = v.size();
    return n == 0 ? 0.0 : n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

std::vector<std::string> split(const std::string& s) {
    std::vector<std::string> out;
    std::stringstream in(s);
    for (std::string item; std::getline(in, item, ',');)
        if (!item.empty()) out.push_back(item);
    return out;
}

}  // namespace

int sc_main(int argc, char* argv[]) {
    std::size_t vectors = 20000;
    uint64_t seed = 1;
    unsigned reps = 5;
    std::string out_file, only;
    for (int i = 1; i < argc; i += 2) {
        const std::string k = argv[i];
        if (i + 1 >= argc) {
            std::cerr << "rtl_block_rate: " << k << " needs a value\n";
            return 2;
        }
        const std::string v = argv[i + 1];
        if (k == "--vectors") vectors = std::stoul(v);
        else if (k == "--seed") seed = std::stoull(v);
        else if (k == "--reps") reps = static_cast<unsigned>(std::stoul(v));
        else if (k == "--out") out_file = v;
        else if (k == "--blocks") only = v;
        else {
            std::cerr << "rtl_block_rate: unknown option " << k
                      << " (options: --vectors M --seed K --reps R --blocks NAME,... --out FILE.json)\n";
            return 2;
        }
    }
    if (vectors == 0 || reps == 0) {
        std::cerr << "rtl_block_rate: --vectors and --reps must be > 0\n";
        return 2;
    }
    std::vector<Case> cases;
    try {
        golden::ControllerParams p = golden::default_params(golden::Policy::rvo);
        p.normalise();
        std::vector<BlockSpec> table = block_table();
        if (!only.empty()) {
            std::vector<BlockSpec> chosen;
            for (const std::string& name : split(only)) {
                auto it = std::find_if(table.begin(), table.end(), [&](const BlockSpec& b) { return b.name() == name; });
                if (it == table.end()) {
                    std::string known;
                    for (const BlockSpec& b : table) known += (known.empty() ? "" : ", ") + b.name();
                    throw std::invalid_argument("--blocks: unknown block " + name + " (known: " + known + ")");
                }
                chosen.push_back(*it);
            }
            table = chosen;
        }
        cases.resize(table.size());
        for (std::size_t b = 0; b < table.size(); ++b) {
            Case& c = cases[b];
            c.spec = table[b];
            system::UnitConfig u;
            u.micro_architecture = c.spec.micro_architecture;
            system::apply_micro_architecture(c.spec.block.c_str(), u, p.cordic);
            c.timing.clock_period = kPeriod;
            c.timing.latency = u.latency;
            c.timing.ii = u.ii;
            std::mt19937_64 rng(seed + b);
            std::vector<Bytes> tdata;
            for (std::size_t i = 0; i < vectors; ++i) {
                tdata.push_back(c.spec.random_request(rng));
                c.requests.push_back({tdata.back(), static_cast<uint16_t>(rng())});
            }
            c.golden = c.spec.golden(p, tdata);
            c.golden->run();
            for (std::size_t i = 0; i < vectors; ++i) c.expected.push_back(c.golden->packed(i));
            const std::string tag = c.spec.block + "_" + c.spec.micro_architecture;
            c.tlm = c.spec.tlm((tag + "_tlm").c_str(), c.timing, p);
            std::unique_ptr<rtl::AxisPins> pins = c.spec.pins(c.spec.micro_architecture, p);
            c.variant = pins->variant();
            c.rtl = std::make_unique<rtl::RtlUnit>((tag + "_rtl").c_str(), kPeriod, std::move(pins));
            c.tlm_port = std::make_unique<protocol::TimedInitiator>((tag + "_tlm_port").c_str());
            c.rtl_port = std::make_unique<protocol::TimedInitiator>((tag + "_rtl_port").c_str());
            c.tlm_port->socket.bind(c.tlm->socket);
            c.rtl_port->socket.bind(c.rtl->socket);
        }
    } catch (const std::exception& e) {
        std::cerr << "rtl_block_rate: " << e.what() << "\n";
        return 2;
    }
    Sequencer seq("sequencer", cases, reps);
    sc_core::sc_start();
    if (!seq.error.empty()) {
        std::cerr << "rtl_block_rate: the implementations disagree, no numbers: " << seq.error << "\n";
        return 1;
    }

    nlohmann::ordered_json doc;
    doc["benchmark"] = "rtl_block_rate";
    doc["policy"] = "rvo";
    doc["clock_ns"] = kPeriod / sc_time(1, sc_core::SC_NS);
    doc["vectors"] = vectors;
    doc["seed"] = seed;
    doc["repetitions"] = reps;
    doc["traffic"] = "all vectors back-to-back through one TimedInitiator (transport_batch)";
    doc["ratios"] = "median over repetitions of the per-repetition ratio of evaluations per second "
                    "(median_ratio: wall clock; median_cpu_ratio: process CPU time)";
    doc["identical"] = true;  // RTL == TLM == golden bytes, RTL timing == TLM timing (else exit 1)
    nlohmann::ordered_json blocks = nlohmann::ordered_json::array();
    for (const Case& c : cases) {
        nlohmann::ordered_json j;
        j["block"] = c.spec.block;
        j["micro_architecture"] = c.spec.micro_architecture;
        j["rtl_variant"] = c.variant;
        j["latency"] = c.timing.latency;
        j["ii"] = c.timing.ii;
        j["simulated_cycles"] = c.phases[kTlm].front().sim_cycles;
        j["rtl_model_cycles"] = c.phases[kRtl].front().model_cycles;
        nlohmann::ordered_json rates, cpu_rates, walls, all;
        for (int impl = 0; impl < 3; ++impl) {
            std::vector<double> r, cr, w;
            for (const Phase& ph : c.phases[impl]) {
                r.push_back(ph.rate());
                cr.push_back(ph.cpu_rate());
                w.push_back(ph.wall_s);
            }
            rates[kImplNames[impl]] = median(r);
            cpu_rates[kImplNames[impl]] = median(cr);
            walls[kImplNames[impl]] = median(w);
            all[kImplNames[impl]] = r;
        }
        j["median_evals_per_s"] = rates;
        j["median_evals_per_cpu_s"] = cpu_rates;
        j["median_wall_s"] = walls;
        j["golden_evaluations_per_phase"] = c.phases[kGolden].front().evaluations;
        std::vector<double> tr, gr, gt, ctr, cgr, cgt, cyc_t, cyc_r;
        for (unsigned r = 0; r < reps; ++r) {
            const Phase &pg = c.phases[kGolden][r], &pt = c.phases[kTlm][r], &px = c.phases[kRtl][r];
            tr.push_back(pt.rate() / px.rate());
            gr.push_back(pg.rate() / px.rate());
            gt.push_back(pg.rate() / pt.rate());
            ctr.push_back(pt.cpu_rate() / px.cpu_rate());
            cgr.push_back(pg.cpu_rate() / px.cpu_rate());
            cgt.push_back(pg.cpu_rate() / pt.cpu_rate());
            cyc_t.push_back(c.phases[kTlm][r].sim_cycles / c.phases[kTlm][r].wall_s);
            cyc_r.push_back(c.phases[kRtl][r].sim_cycles / c.phases[kRtl][r].wall_s);
        }
        j["median_ratio"] = {{"tlm_over_rtl", median(tr)}, {"golden_over_rtl", median(gr)}, {"golden_over_tlm", median(gt)}};
        j["median_cpu_ratio"] = {
            {"tlm_over_rtl", median(ctr)}, {"golden_over_rtl", median(cgr)}, {"golden_over_tlm", median(cgt)}};
        j["median_simulated_cycles_per_s"] = {{"tlm", median(cyc_t)}, {"rtl", median(cyc_r)}};
        j["evals_per_s"] = all;
        j["identical"] = true;
        blocks.push_back(j);
    }
    doc["blocks"] = blocks;
    const std::string text = doc.dump(2) + "\n";
    std::cout << text;
    if (!out_file.empty()) {
        std::ofstream f(out_file);
        if (!(f << text)) {
            std::cerr << "rtl_block_rate: " << out_file << ": cannot write\n";
            return 2;
        }
    }
    return 0;
}
