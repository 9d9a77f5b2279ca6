// SplitMix64: a fully specified generator, so that a seed gives the same
// vectors on every platform and standard library
// (std::uniform_int_distribution is not specified bit for bit). One
// definition for `mrca spec`'s random inputs (app/spec.cpp,
// app/spec_control.cpp) and the CORDIC tests, equivalence bench and error
// benchmark (regress/), so one seed names the same inputs everywhere.
#pragma once

#include <cstdint>

namespace mrca::app {

class SplitMix64 {
  public:
    explicit SplitMix64(uint64_t seed) : s_(seed) {}
    uint64_t next() {
        uint64_t z = (s_ += 0x9E3779B97F4A7C15ULL);
        z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
        z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
        return z ^ (z >> 31);
    }
    // Uniform integer in [lo, hi] (modulo bias below 2^-40 for ranges under 2^24).
    int64_t uniform(int64_t lo, int64_t hi) {
        return lo + static_cast<int64_t>(next() % static_cast<uint64_t>(hi - lo + 1));
    }
    int64_t i16() { return uniform(-32768, 32767); }
    // True with probability p (53-bit resolution).
    bool chance(double p) { return static_cast<double>(next() >> 11) * 0x1.0p-53 < p; }

  private:
    uint64_t s_;
};

}  // namespace mrca::app
