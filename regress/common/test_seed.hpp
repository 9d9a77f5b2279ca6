// The seeds of the randomised equivalence benches (regress/equiv/): one
// splitmix64 step derives each vector's seed from the test's, so a failure
// names one number; MRCA_EQUIV_SEED (decimal or 0x-hex) replays it.
#pragma once

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

namespace mrca::test {

// splitmix64's output function: the seed of vector `x` of a run.
inline uint64_t mix(uint64_t x) {
    x += 0x9E3779B97F4A7C15ull;
    x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
    x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
    return x ^ (x >> 31);
}

// The seed of a test: MRCA_EQUIV_SEED when set, else `fallback`.
inline uint64_t seed_or(uint64_t fallback) {
    const char* s = std::getenv("MRCA_EQUIV_SEED");
    return s != nullptr ? std::strtoull(s, nullptr, 0) : fallback;
}

// A seed as the failure messages print it (and MRCA_EQUIV_SEED takes it).
inline std::string hex(uint64_t v) {
    char buf[24];
    std::snprintf(buf, sizeof buf, "0x%llx", static_cast<unsigned long long>(v));
    return buf;
}

}  // namespace mrca::test
