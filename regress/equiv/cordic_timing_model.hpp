// Cycle model of the handshakes of rtl/src/cordic.v (docs/rtl_cordic.md,
// "Stall scheme"): which transaction sits in which register after every edge,
// hence, before every edge, the exact TREADY of the input channels and the
// TVALID (and the transaction) of m_axis_dout. The equivalence test compares
// the RTL with it on every cycle, so latency and II are checked exactly for
// every transaction, with and without input gaps and output back-pressure.
//
// Without back-pressure it reduces to the TLM timing of
// tlm/protocol/timed_target.hpp: accept(n) = max(offer(n), accept(n-1) + II),
// output valid from accept(n) + L, with L = S + 2 and II = 1 (parallel,
// S = ceil(iterations / rotations_per_stage) register stages) or L =
// iterations + 2 and II = iterations (word-serial).
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace mrca::equiv {

class CordicTimingModel {
  public:
    static constexpr int64_t kEmpty = -1;

    CordicTimingModel(bool serial, unsigned iterations, unsigned per_stage = 1)
        : serial_(serial), n_(iterations), stages_(serial ? iterations : (iterations + per_stage - 1) / per_stage),
          slots_(stages_ + 3, kEmpty) {}

    unsigned latency() const { return stages_ + 2; }
    unsigned ii() const { return serial_ ? n_ : 1; }

    void reset() {
        std::fill(slots_.begin(), slots_.end(), kEmpty);
        pre_ = iter_ = mul_ = out_ = kEmpty;
        count_ = 0;
    }

    // The unit can start an operation at the coming edge (before the
    // join with the rotate's phase channel). Depends on dout_ready in the
    // parallel micro-architecture (the elastic chain), not in the serial one.
    bool ready(bool dout_ready) const {
        if (!serial_) return free_from(0, dout_ready);
        const bool start_ok = iter_ == kEmpty || count_ + 1 >= n_;
        return pre_ == kEmpty && start_ok;
    }
    // The transaction offered on m_axis_dout, or kEmpty.
    int64_t out() const { return serial_ ? out_ : slots_.back(); }

    // One rising edge; `accepted` is the transaction that transferred at it
    // (kEmpty if none).
    void edge(int64_t accepted, bool dout_ready) {
        if (!serial_) {
            // slot s takes slot s-1 whenever it is free; slot 0 takes the input.
            std::vector<bool> free(slots_.size());
            for (std::size_t s = 0; s < slots_.size(); ++s) free[s] = free_from(s, dout_ready);
            for (std::size_t s = slots_.size() - 1; s >= 1; --s) {
                if (free[s]) slots_[s] = slots_[s - 1];
            }
            if (free[0]) slots_[0] = accepted;
            return;
        }
        const bool out_free = out_ == kEmpty || dout_ready;
        const bool mul_free = mul_ == kEmpty || out_free;
        const bool done = iter_ != kEmpty && count_ == n_;
        const bool iter_free = iter_ == kEmpty || (done && mul_free);
        if (out_free) out_ = mul_;
        if (mul_free) mul_ = done ? iter_ : kEmpty;
        if (pre_ != kEmpty && iter_free) {
            iter_ = pre_;
            count_ = 1;
            pre_ = kEmpty;
        } else if (iter_ != kEmpty && !done) {
            ++count_;
        } else if (done && mul_free) {
            iter_ = kEmpty;
        }
        if (accepted != kEmpty) pre_ = accepted;
    }

  private:
    // Parallel: slot s is free (may load at this edge) if it or any later
    // slot is empty, or the output is taken.
    bool free_from(std::size_t s, bool dout_ready) const {
        for (std::size_t i = s; i < slots_.size(); ++i) {
            if (slots_[i] == kEmpty) return true;
        }
        return dout_ready;
    }

    bool serial_;
    unsigned n_;
    unsigned stages_;             // parallel: micro-rotation register stages
    std::vector<int64_t> slots_;  // parallel: stage 0, the stages, product, output
    // serial: stage 0, iteration register (+ count), product, output
    int64_t pre_ = kEmpty, iter_ = kEmpty, mul_ = kEmpty, out_ = kEmpty;
    unsigned count_ = 0;
};

}  // namespace mrca::equiv
