// An AXI4-Stream protocol checker for one channel, at the pins, edge by edge
// (docs/bridge.md "Protocol checks and back-pressure"): every rising edge,
// sample() gets what the channel shows just before it. It checks the rules
// our blocks rely on:
//   - TVALID, once high, stays high until the beat transfers (TREADY);
//   - TDATA, TUSER and TLAST stay stable while a beat is stalled;
//   - every transferred beat has TLAST (each transaction is one beat), unless
//     the channel carries packets (the shared scheduler's step and commands,
//     one beat per robot: TLAST marks the last).
// No SystemC, no Verilator: rtl::RtlUnit runs one per channel of every
// Verilated unit, in every run.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace mrca::rtl {

class AxisMonitor {
  public:
    explicit AxisMonitor(std::string channel, bool packets = false)
        : channel_(std::move(channel)), packets_(packets) {}

    // The channel before edge `edge` (a count, for messages): tdata has n bytes.
    void sample(uint64_t edge, bool tvalid, bool tready, const uint8_t* tdata, std::size_t n, uint16_t tuser,
                bool tlast) {
        if (stalled_) {
            if (!tvalid) fail(edge, "TVALID dropped before TREADY");
            else if (std::vector<uint8_t>(tdata, tdata + n) != data_ || tuser != user_ || tlast != last_)
                fail(edge, "TDATA/TUSER/TLAST changed while stalled");
        }
        if (tvalid && tready) {
            ++beats_;
            if (!tlast && !packets_) fail(edge, "beat without TLAST");
        }
        stalled_ = tvalid && !tready;
        if (stalled_) {
            data_.assign(tdata, tdata + n);
            user_ = tuser;
            last_ = tlast;
            ++stalls_;
        }
    }

    const std::string& channel() const { return channel_; }
    uint64_t beats() const { return beats_; }
    uint64_t stalled_edges() const { return stalls_; }
    // "channel, edge N: rule" per violation (the first 20 are kept).
    const std::vector<std::string>& violations() const { return violations_; }
    uint64_t violation_count() const { return violation_count_; }

  private:
    void fail(uint64_t edge, const char* what) {
        ++violation_count_;
        if (violations_.size() < 20) violations_.push_back(channel_ + ", edge " + std::to_string(edge) + ": " + what);
    }

    std::string channel_;
    bool packets_ = false;
    bool stalled_ = false;
    std::vector<uint8_t> data_;
    uint16_t user_ = 0;
    bool last_ = false;
    uint64_t beats_ = 0, stalls_ = 0, violation_count_ = 0;
    std::vector<std::string> violations_;
};

}  // namespace mrca::rtl
