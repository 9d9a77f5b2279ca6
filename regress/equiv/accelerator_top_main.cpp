// accelerator_top: the all-Verilog accelerator (rtl/src/accelerator.v) over
// its Verilated model, one control step per line.
//
//   accelerator_top --model NAME < steps.jsonl
//
// Models (regress/equiv/accelerator.cmake), NMax 8 each:
//   rvo, thesis: thesis_parallel (iterative UM, 7 iterative CDs per robot,
//     parallel CORDIC), each policy's defaults;
//   rvo_cd2: as rvo with 2 iterative CDs per robot (beats wait for a unit);
//   rvo_serial_cordic, thesis_serial_cordic: arch/serial_cordic.json
//     (pipelined UM, 2 pipelined CDs per robot, word-serial CORDIC);
//   rvo_all_shared, thesis_all_shared: arch/all_shared.json (one pool of
//     one unit of each kind, pool_arbiter in front, clients the controllers);
//   rvo_pipelined_shared, thesis_pipelined_shared: arch/pipelined_shared.json
//     (pools of 1 pipelined UM, 2 pipelined CDs, 1 parallel CORDIC per
//     channel; a selector per robot);
//   rvo_cd_pool2: thesis_parallel with one pool of 2 iterative CDs shared by
//     all robots instead of the private ones;
//   rvo_mw, rvo_mw_all_shared, rvo_mw_fast_3: rvo, rvo_all_shared and
//     rvo_fast_3 with make way on (MakeWay = 1, golden make_way.enabled).
//
// Input: `mrca eval step` lines, {"robots":[{"x","y","vx","vy","ax","ay",
// "tx","ty","free_steps"?}, ...]} (raw integers, at most 8 robots).
// Output per line: {"commands":[{vx vy reached avoided fallback biased
// overflow made_way? iterations free_steps}...],"overflows":TUSER,"cycles":C}, the
// command keys those of `mrca eval step` (made_way only when set). C counts edges from the step's
// handshake edge A to the edge after which the commands TVALID is high (what
// `mrca eval step --impl tlm` reports as cycles). The commands beat is taken
// one edge later; the next step is offered from then on.
// Exit status 2 on a bad line or a step that does not finish.
#include <cstdint>
#include <cstdio>
#include <iostream>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "Vaccelerator_rvo.h"
#include "Vaccelerator_rvo_cd2.h"
#include "Vaccelerator_rvo_serial_cordic.h"
#include "Vaccelerator_thesis.h"
#include "Vaccelerator_rvo_all_shared.h"
#include "Vaccelerator_rvo_all_shared_overlap.h"
#include "Vaccelerator_rvo_cd_pool2.h"
#include "Vaccelerator_rvo_fast_3.h"
#include "Vaccelerator_rvo_mw.h"
#include "Vaccelerator_rvo_mw_all_shared.h"
#include "Vaccelerator_rvo_mw_fast_3.h"
#include "Vaccelerator_rvo_pipelined_shared.h"
#include "Vaccelerator_thesis_all_shared.h"
#include "Vaccelerator_thesis_fast_3.h"
#include "Vaccelerator_thesis_pipelined_shared.h"
#include "Vaccelerator_thesis_serial_cordic.h"
#include "verilated.h"

namespace {

constexpr int kNmax = 8;            // the models' NMax
constexpr int kWatchdog = 1000000;  // edges per step at most

struct Robot {
    int x, y, vx, vy, ax, ay, tx, ty, free_steps;
};

int field(const nlohmann::json& r, const char* k, int lo, int hi, bool optional = false) {
    if (!r.contains(k)) {
        if (optional) return 0;
        throw std::runtime_error(std::string("missing field ") + k);
    }
    const auto& v = r.at(k);
    if (!v.is_number_integer()) throw std::runtime_error(std::string("field ") + k + " is not an integer");
    const long long i = v.get<long long>();
    if (i < lo || i > hi) throw std::runtime_error(std::string("field ") + k + " out of range");
    return static_cast<int>(i);
}

// Bit access to a Verilated wide port (32-bit words).
template <typename W>
void put16(W& w, int bit, int value) {
    const uint32_t v = static_cast<uint16_t>(value);
    for (int b = 0; b < 16; ++b) {
        const int i = bit + b;
        uint32_t& word = w[i / 32];
        word = (word & ~(1u << (i % 32))) | (((v >> b) & 1u) << (i % 32));
    }
}

template <typename W>
unsigned get(const W& w, int bit, int width) {
    unsigned v = 0;
    for (int b = 0; b < width; ++b) {
        const int i = bit + b;
        v |= ((w[i / 32] >> (i % 32)) & 1u) << b;
    }
    return v;
}

template <typename M>
class Top {
  public:
    Top() : ctx_(std::make_unique<VerilatedContext>()), m_(std::make_unique<M>(ctx_.get())) {
        m_->aclk = 0;
        m_->aresetn = 0;
        m_->s_axis_step_tvalid = 0;
        m_->s_axis_step_tuser = 0;
        m_->s_axis_step_tlast = 1;
        m_->m_axis_commands_tready = 1;  // the host always takes the commands
        for (int i = 0; i < 4; ++i) edge();
        m_->aresetn = 1;
        edge();
    }
    ~Top() { m_->final(); }

    // One step; returns the output line.
    nlohmann::ordered_json step(const std::vector<Robot>& robots) {
        const int n = static_cast<int>(robots.size());
        for (int w = 0; w < (kNmax * 144 + 31) / 32; ++w) m_->s_axis_step_tdata[w] = 0;
        for (int j = 0; j < n; ++j) {
            const Robot& r = robots[static_cast<std::size_t>(j)];
            const int f[9] = {r.x, r.y, r.vx, r.vy, r.ax, r.ay, r.tx, r.ty, r.free_steps};
            for (int k = 0; k < 9; ++k) put16(m_->s_axis_step_tdata, j * 144 + k * 16, f[k]);
        }
        m_->s_axis_step_tuser = static_cast<uint16_t>(n);
        m_->s_axis_step_tvalid = 1;
        // The handshake edge A.
        for (int guard = 0;; ++guard) {
            if (guard > kWatchdog) throw std::runtime_error("the step was never taken");
            m_->aclk = 0;
            m_->eval();
            const bool hs = m_->s_axis_step_tready;
            edge();
            if (hs) break;
        }
        m_->s_axis_step_tvalid = 0;
        m_->eval();
        // Edges after A until the commands beat is valid.
        long cycles = 0;
        while (!m_->m_axis_commands_tvalid) {
            if (cycles > kWatchdog) throw std::runtime_error("the step did not finish (watchdog)");
            edge();
            ++cycles;
        }
        nlohmann::ordered_json out;
        out["commands"] = nlohmann::ordered_json::array();
        for (int j = 0; j < n; ++j) {
            const int b = j * 80;
            const auto& d = m_->m_axis_commands_tdata;
            const unsigned flags = get(d, b + 64, 8);
            nlohmann::ordered_json c;
            c["vx"] = static_cast<int16_t>(get(d, b, 16));
            c["vy"] = static_cast<int16_t>(get(d, b + 16, 16));
            c["reached"] = (flags & 1u) != 0;
            c["avoided"] = (flags & 2u) != 0;
            c["fallback"] = (flags & 4u) != 0;
            c["biased"] = (flags & 8u) != 0;
            c["overflow"] = (flags & 16u) != 0;
            if ((flags & 32u) != 0) c["made_way"] = true;  // as `mrca eval step`: only when set
            c["iterations"] = get(d, b + 32, 16);
            c["free_steps"] = get(d, b + 48, 16);
            out["commands"].push_back(c);
        }
        out["overflows"] = static_cast<unsigned>(m_->m_axis_commands_tuser);
        out["cycles"] = cycles;
        edge();  // the commands handshake (TREADY high)
        return out;
    }

  private:
    void edge() {
        m_->aclk = 0;
        m_->eval();
        m_->aclk = 1;
        m_->eval();
    }
    std::unique_ptr<VerilatedContext> ctx_;
    std::unique_ptr<M> m_;
};

template <typename M>
int run() {
    Top<M> top;
    std::string line;
    long lineno = 0;
    while (std::getline(std::cin, line)) {
        ++lineno;
        if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
        try {
            const nlohmann::json j = nlohmann::json::parse(line);
            const nlohmann::json& rs = j.at("robots");
            if (!rs.is_array() || rs.empty() || rs.size() > static_cast<std::size_t>(kNmax))
                throw std::runtime_error("robots: 1.." + std::to_string(kNmax) + " robots");
            std::vector<Robot> robots;
            for (const auto& r : rs) {
                robots.push_back({field(r, "x", -32768, 32767), field(r, "y", -32768, 32767),
                                  field(r, "vx", -32768, 32767), field(r, "vy", -32768, 32767),
                                  field(r, "ax", -32768, 32767), field(r, "ay", -32768, 32767),
                                  field(r, "tx", -32768, 32767), field(r, "ty", -32768, 32767),
                                  field(r, "free_steps", 0, 65535, true)});
            }
            std::cout << top.step(robots).dump() << "\n";
        } catch (const std::exception& e) {
            std::cerr << "accelerator_top: line " << lineno << ": " << e.what() << "\n";
            return 2;
        }
    }
    return 0;
}

}  // namespace

int main(int argc, char** argv) {
    const std::string usage =
        "usage: accelerator_top --model rvo|thesis|rvo_cd2|rvo_serial_cordic|thesis_serial_cordic|"
        "rvo_all_shared|thesis_all_shared|rvo_pipelined_shared|thesis_pipelined_shared|rvo_cd_pool2|rvo_fast_3|"
        "thesis_fast_3|rvo_all_shared_overlap|rvo_mw|rvo_mw_all_shared|rvo_mw_fast_3 < steps.jsonl";
    if (argc != 3 || std::string(argv[1]) != "--model") {
        std::cerr << usage << "\n";
        return 2;
    }
    const std::string model = argv[2];
    if (model == "rvo") return run<Vaccelerator_rvo>();
    if (model == "thesis") return run<Vaccelerator_thesis>();
    if (model == "rvo_cd2") return run<Vaccelerator_rvo_cd2>();
    if (model == "rvo_serial_cordic") return run<Vaccelerator_rvo_serial_cordic>();
    if (model == "thesis_serial_cordic") return run<Vaccelerator_thesis_serial_cordic>();
    if (model == "rvo_all_shared") return run<Vaccelerator_rvo_all_shared>();
    if (model == "thesis_all_shared") return run<Vaccelerator_thesis_all_shared>();
    if (model == "rvo_pipelined_shared") return run<Vaccelerator_rvo_pipelined_shared>();
    if (model == "thesis_pipelined_shared") return run<Vaccelerator_thesis_pipelined_shared>();
    if (model == "rvo_cd_pool2") return run<Vaccelerator_rvo_cd_pool2>();
    if (model == "rvo_fast_3") return run<Vaccelerator_rvo_fast_3>();
    if (model == "thesis_fast_3") return run<Vaccelerator_thesis_fast_3>();
    if (model == "rvo_all_shared_overlap") return run<Vaccelerator_rvo_all_shared_overlap>();
    if (model == "rvo_mw") return run<Vaccelerator_rvo_mw>();
    if (model == "rvo_mw_all_shared") return run<Vaccelerator_rvo_mw_all_shared>();
    if (model == "rvo_mw_fast_3") return run<Vaccelerator_rvo_mw_fast_3>();
    std::cerr << usage << "\n";
    return 2;
}
