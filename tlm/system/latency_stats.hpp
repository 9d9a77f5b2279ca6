// Latency summary of a run: min, median, 99th percentile (nearest rank) and
// max of the control steps' latencies, in cycles.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

namespace mrca::system {

struct LatencySummary {
    uint64_t count = 0, min = 0, p50 = 0, p99 = 0, max = 0;
    double mean = 0.0;
};

inline LatencySummary summarise(std::vector<uint64_t> v) {
    LatencySummary s;
    s.count = v.size();
    if (v.empty()) return s;
    std::sort(v.begin(), v.end());
    auto rank = [&](double p) {
        const std::size_t r = static_cast<std::size_t>(std::ceil(p * static_cast<double>(v.size())));
        return v[std::min(v.size() - 1, r == 0 ? 0 : r - 1)];
    };
    s.min = v.front();
    s.max = v.back();
    s.p50 = rank(0.50);
    s.p99 = rank(0.99);
    double sum = 0;
    for (uint64_t x : v) sum += static_cast<double>(x);
    s.mean = sum / static_cast<double>(v.size());
    return s;
}

}  // namespace mrca::system
