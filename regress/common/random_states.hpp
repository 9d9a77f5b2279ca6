// Seeded random control-step inputs for tests and benchmarks: N robots in a
// box sized so that they interact (some near, some far, all moving), with
// targets in the same box. Deterministic for a seed on every platform: the
// mapping to reals is ours, not std::uniform_real_distribution's.
#pragma once

#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

#include "tlm/golden/robot_controller.hpp"

namespace mrca::test {

inline double uniform(std::mt19937_64& rng, double lo, double hi) {
    return lo + (hi - lo) * static_cast<double>(rng() >> 11) / 9007199254740992.0;
}

// Mostly any int16, one time in eight each the extremes and zero (so that
// saturation and edge paths run too).
inline int16_t any16(std::mt19937_64& rng) {
    switch (rng() % 8) {
        case 0: return INT16_MAX;
        case 1: return INT16_MIN;
        case 2: return 0;
        default: return static_cast<int16_t>(rng());
    }
}

inline fixed::Q5_11 metres(double m) {
    fixed::Overflow o;
    return fixed::metres(m, o);
}

// spacing: box side = 1 m + spacing * sqrt(N).
inline std::vector<golden::RobotState> random_states(std::mt19937_64& rng, std::size_t n, double spacing = 1.2) {
    const double side = 1.0 + spacing * std::sqrt(static_cast<double>(n));
    std::vector<golden::RobotState> s(n);
    for (golden::RobotState& r : s) {
        r.x = metres(uniform(rng, -side / 2, side / 2));
        r.y = metres(uniform(rng, -side / 2, side / 2));
        r.vx = metres(uniform(rng, -0.4, 0.4));
        r.vy = metres(uniform(rng, -0.4, 0.4));
        r.ax = metres(uniform(rng, -0.1, 0.1));
        r.ay = metres(uniform(rng, -0.1, 0.1));
        r.tx = metres(uniform(rng, -side / 2, side / 2));
        r.ty = metres(uniform(rng, -side / 2, side / 2));
        r.free_steps = static_cast<uint16_t>(rng() % 16);  // thesis K = 8; rvo detour 5..14
    }
    return s;
}

}  // namespace mrca::test
