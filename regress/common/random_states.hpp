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

// States where rvo make way has work: every other robot parked (its target
// where it stands), the rest heading across the box, most of them on a
// detour (free_steps 5..14 at the default wait_steps 5), in a box crowded
// enough that parked robots often stand in their way.
inline std::vector<golden::RobotState> make_way_states(std::mt19937_64& rng, std::size_t n) {
    std::vector<golden::RobotState> s = random_states(rng, n, 0.5);
    for (std::size_t i = 0; i < n; ++i) {
        golden::RobotState& r = s[i];
        if (i % 2 == 1) {
            r.tx = r.x;
            r.ty = r.y;
            r.vx = r.vy = r.ax = r.ay = fixed::Q5_11{};
        } else {
            r.free_steps = static_cast<uint16_t>(rng() % 4 == 0 ? rng() % 5 : 5 + rng() % 10);
        }
    }
    return s;
}

}  // namespace mrca::test
