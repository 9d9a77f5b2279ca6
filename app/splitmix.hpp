// SplitMix64, fully specified so that a seed gives the same vectors on every
// platform: the random inputs of `mrca spec` (app/spec.cpp, app/spec_control.cpp).
#pragma once

#include <cstdint>

namespace mrca::app {

struct SplitMix {
    uint64_t s;
    uint64_t next() {
        uint64_t z = (s += 0x9e3779b97f4a7c15ULL);
        z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
        z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
        return z ^ (z >> 31);
    }
    // Uniform in [lo, hi] (modulo bias below 2^-40 for the ranges used).
    long range(long lo, long hi) { return lo + static_cast<long>(next() % static_cast<uint64_t>(hi - lo + 1)); }
    long i16() { return range(-32768, 32767); }
};

}  // namespace mrca::app
