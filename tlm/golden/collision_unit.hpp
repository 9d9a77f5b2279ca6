// Collision unit (CD, thesis 3.2.2): velocity-obstacle test of one robot pair.
//   a = x1-x2, b = y1-y2, c = vx1-vx2, d = vy1-vy2          (17-bit signed)
//   r_sq = a^2 + b^2, vab_sq = c^2 + d^2, dot = a c + b d   (34/35 bits, Q10.22)
//   dot_sq = dot^2, lhs = r_sq vab_sq - dot_sq, rhs = vab_sq r2   (<= 68 bits, Q20.44)
//   in_cone     = lhs < rhs          (relative motion line passes within R)
//   overlap     = r_sq < r2
//   approaching = dot < 0
//   within_horizon = -dot <= tau vab_sq   (time of closest approach <= tau)
// Every value is exact: no int16 input can overflow it.
#pragma once

#include <cstdint>

#include "tlm/fixed/formats.hpp"

namespace mrca::golden {

enum class Policy { thesis, rvo };

const char* to_string(Policy p);
// Parses "thesis" / "rvo"; returns false for anything else.
bool parse_policy(const char* text, Policy& out);

struct CollisionUnitIn {
    fixed::Q5_11 x1, y1, vx1, vy1;  // robot 1 (the one being steered)
    fixed::Q5_11 x2, y2, vx2, vy2;  // robot 2
    fixed::Q10_22 r2;               // squared combined radius, m^2
};
inline bool operator==(const CollisionUnitIn& a, const CollisionUnitIn& b) {
    return a.x1 == b.x1 && a.y1 == b.y1 && a.vx1 == b.vx1 && a.vy1 == b.vy1 && a.x2 == b.x2 && a.y2 == b.y2 &&
           a.vx2 == b.vx2 && a.vy2 == b.vy2 && a.r2 == b.r2;
}

struct CollisionUnitOut {
    int64_t r_sq = 0;       // Q10.22 m^2, < 2^34
    int64_t vab_sq = 0;     // Q10.22 (m/s)^2, < 2^34
    int64_t dot = 0;        // Q10.22 m^2/s, |dot| < 2^34
    fixed::Wide dot_sq = 0; // Q20.44, < 2^68
    fixed::Wide lhs = 0;    // Q20.44, >= 0 (Cauchy-Schwarz), < 2^68
    fixed::Wide rhs = 0;    // Q20.44, < 2^66
    bool in_cone = false;
    bool overlap = false;
    bool approaching = false;
    bool within_horizon = false;
    bool collision = false;  // the decision under the configured policy
};

struct CollisionUnitParams {
    Policy policy = Policy::rvo;
    fixed::Seconds_Q8_8 tau = fixed::Seconds_Q8_8::from_raw(4 * 256);  // rvo horizon
};

// thesis: collision = in_cone or overlap
// rvo:    collision = approaching and (overlap or (in_cone and within_horizon))
CollisionUnitOut collision_unit(const CollisionUnitIn& in, const CollisionUnitParams& p = {});

}  // namespace mrca::golden
