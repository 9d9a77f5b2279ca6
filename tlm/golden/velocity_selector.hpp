// Velocity selector (VS, thesis 3.2.3): proposes the next candidate velocity
// when the current one collides. Two modes, one per policy:
//   thesis: translate v (Q5.11 << 3) to (magnitude, phase); magnitude -= step;
//           if magnitude < min: magnitude = reset, phase -= phase_step;
//           rotate back and return to Q5.11 (rounded >> 3).
//   rvo:    candidate `index` of a fixed table around the preferred velocity
//           (given in polar form by the path planner): speed = preferred speed
//           * k / speeds, heading = preferred heading + m * 2pi / headings, plus
//           zero. The table is ordered nearest-to-preferred first (index 0 is
//           the preferred velocity itself), ties broken towards the right.
#pragma once

#include <cstdint>
#include <vector>

#include "tlm/fixed/formats.hpp"
#include "tlm/golden/collision_unit.hpp"
#include "tlm/golden/cordic.hpp"

namespace mrca::golden {

struct VsThesisParams {
    fixed::Fix16_14 magnitude_step = fixed::Fix16_14::from_raw(1638);    // 0.1 m/s
    fixed::Fix16_14 magnitude_min = fixed::Fix16_14::from_raw(3277);     // 0.2 m/s
    fixed::Fix16_14 magnitude_reset = fixed::Fix16_14::from_raw(16384);  // 1.0 m/s
    fixed::Fix16_13 phase_step = fixed::Fix16_13::from_raw(6434);        // pi/4 (thesis: 6430)
};

struct RvoCandidateParams {
    unsigned speeds = 4;     // speed levels: preferred speed * k / speeds, k = 1..speeds
    unsigned headings = 16;  // heading offsets: m * 2pi / headings
};

// One entry of the rvo candidate ROM.
struct RvoCandidate {
    uint16_t speed_num = 0;     // speed = preferred * speed_num / speeds; 0 = stop
    int16_t heading_offset = 0; // Fix16_13 raw, in (-pi, pi]

    // Heads a quarter turn (pi/2) or more off the preferred velocity: the
    // robot backs off (make way counts such a step as waited).
    bool backs_off() const {
        return heading_offset >= fixed::kQuarterTurnRaw || heading_offset <= -fixed::kQuarterTurnRaw;
    }
};

// The whole table, nearest-to-preferred first. Entry 0 is (speeds, 0).
std::vector<RvoCandidate> rvo_candidate_table(const RvoCandidateParams& p);
// The same, built once per parameter set (what the selector's ROM holds).
const std::vector<RvoCandidate>& rvo_candidate_rom(const RvoCandidateParams& p);

struct VelocitySelectorParams {
    Policy policy = Policy::rvo;
    VsThesisParams thesis;
    RvoCandidateParams rvo;
};

struct VelocitySelectorIn {
    // thesis: the candidate that collided
    fixed::Q5_11 vx, vy;
    // rvo: preferred velocity in polar form and the candidate wanted
    fixed::Fix16_14 speed;  // m/s, [0, 1]
    fixed::Fix16_13 phase;  // rad, [-pi, pi]
    uint16_t index = 0;     // position in rvo_candidate_table()
};

struct VelocitySelectorOut {
    fixed::Q5_11 vx, vy;
    bool overflow = false;  // |v| > 1 m/s saturated at the CORDIC boundary, or a result saturated
    bool valid = true;      // false: rvo index beyond the table (no candidate left)
};

// Wraps a phase sum (Fix16_13 raw, any int32) into [-pi, pi].
fixed::Fix16_13 wrap_phase(int32_t raw);

VelocitySelectorOut velocity_selector(const VelocitySelectorIn& in, const VelocitySelectorParams& p,
                                      CordicPort& cordic);

// Both modes on their own (velocity_selector() dispatches on the policy).
VelocitySelectorOut velocity_selector_thesis(fixed::Q5_11 vx, fixed::Q5_11 vy, const VsThesisParams& p,
                                             CordicPort& cordic);
VelocitySelectorOut velocity_selector_rvo(fixed::Fix16_14 speed, fixed::Fix16_13 phase,
                                          const RvoCandidate& c, const RvoCandidateParams& p,
                                          CordicPort& cordic);

}  // namespace mrca::golden
