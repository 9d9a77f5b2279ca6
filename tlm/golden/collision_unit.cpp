#include "tlm/golden/collision_unit.hpp"

#include <cstring>

namespace mrca::golden {

using fixed::Wide;

const char* to_string(Policy p) { return p == Policy::thesis ? "thesis" : "rvo"; }

bool parse_policy(const char* text, Policy& out) {
    if (std::strcmp(text, "thesis") == 0) { out = Policy::thesis; return true; }
    if (std::strcmp(text, "rvo") == 0) { out = Policy::rvo; return true; }
    return false;
}

CollisionUnitOut collision_unit(const CollisionUnitIn& in, const CollisionUnitParams& p) {
    // Differences of two int16 values need 17 bits; squares and sums of two of
    // them 34 (35 signed); their products 68. Nothing here can overflow.
    const int64_t a = int64_t{in.x1.raw()} - in.x2.raw();
    const int64_t b = int64_t{in.y1.raw()} - in.y2.raw();
    const int64_t c = int64_t{in.vx1.raw()} - in.vx2.raw();
    const int64_t d = int64_t{in.vy1.raw()} - in.vy2.raw();
    const int64_t r2 = in.r2.raw();

    CollisionUnitOut o;
    o.r_sq = a * a + b * b;
    o.vab_sq = c * c + d * d;
    o.dot = a * c + b * d;
    o.dot_sq = Wide{o.dot} * o.dot;
    o.lhs = Wide{o.r_sq} * o.vab_sq - o.dot_sq;
    o.rhs = Wide{o.vab_sq} * r2;

    o.in_cone = o.lhs < o.rhs;
    o.overlap = o.r_sq < r2;
    o.approaching = o.dot < 0;
    // t_ca = -dot / vab_sq <= tau, without a divider: -dot * 2^8 <= tau_q8_8 * vab_sq.
    o.within_horizon = Wide{-o.dot} * 256 <= Wide{p.tau.raw()} * o.vab_sq;

    if (p.policy == Policy::thesis) {
        o.collision = o.in_cone || o.overlap;
    } else {
        o.collision = o.approaching && (o.overlap || (o.in_cone && o.within_horizon));
    }
    return o;
}

}  // namespace mrca::golden
