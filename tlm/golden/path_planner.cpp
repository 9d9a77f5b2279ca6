#include "tlm/golden/path_planner.hpp"

#include <algorithm>
#include <cstdlib>

#include "tlm/golden/velocity_selector.hpp"

namespace mrca::golden {

using fixed::asr;
using fixed::Fix16_13;
using fixed::Fix16_14;
using fixed::Overflow;
using fixed::Q5_11;

bool target_reached(Q5_11 x, Q5_11 y, Q5_11 tx, Q5_11 ty, Q5_11 tolerance) {
    const int64_t dx = int64_t{tx.raw()} - x.raw();
    const int64_t dy = int64_t{ty.raw()} - y.raw();
    const int64_t tol = tolerance.raw();
    return dx * dx + dy * dy <= tol * tol;
}

PlannerDirection path_planner_offset(Q5_11 x, Q5_11 y, Q5_11 tx, Q5_11 ty) {
    const int64_t dx = int64_t{tx.raw()} - x.raw();  // 17 bits
    const int64_t dy = int64_t{ty.raw()} - y.raw();
    // Normalise: the CORDIC takes [-1, 1] m (Q5.11 << 3), so shift the 17-bit
    // difference right until both components are within 2048 (at most 5).
    PlannerDirection d;
    while (std::llabs(asr(dx, d.shift)) > 2048 || std::llabs(asr(dy, d.shift)) > 2048) ++d.shift;
    d.dir_x = static_cast<int16_t>(asr(dx, d.shift));
    d.dir_y = static_cast<int16_t>(asr(dy, d.shift));
    return d;
}

Fix16_14 planner_translate_input(int16_t dir) { return Fix16_14::from_raw(static_cast<int16_t>(dir * 8)); }

PlannerDirection path_planner_direction(Q5_11 x, Q5_11 y, Q5_11 tx, Q5_11 ty, CordicPort& cordic) {
    PlannerDirection d = path_planner_offset(x, y, tx, ty);
    const CordicTranslateOut polar =
        cordic.translate(planner_translate_input(d.dir_x), planner_translate_input(d.dir_y));
    d.distance = polar.magnitude;
    d.bearing = polar.phase;
    d.overflow = polar.overflow;
    return d;
}

PlannerVelocity path_planner_velocity(const PlannerDirection& d, Fix16_13 bias,
                                      const PathPlannerParams& p, CordicPort& cordic) {
    Overflow ovf;
    // speed = min(v_max, gain * distance), in Fix16_14 m/s.
    const int64_t distance = int64_t{d.distance.raw()} << d.shift;
    const int64_t v_max = fixed::clamp_raise(int64_t{p.v_max.raw()} * 8, 0, 16384, ovf);
    const int64_t speed = std::min(v_max, (distance * p.gain_q8_8) >> 8);
    const int32_t phase = d.bearing.raw() - bias.raw();

    PlannerVelocity v;
    v.speed = Fix16_14::from_raw(static_cast<int16_t>(speed));
    v.phase = wrap_phase(phase);
    const CordicRotateOut r = cordic.rotate(v.speed, Fix16_14::from_raw(0), v.phase);
    v.vx = fixed::from_cordic(r.x);
    v.vy = fixed::from_cordic(r.y);
    v.overflow = ovf.raised() || r.overflow || d.overflow;
    return v;
}

}  // namespace mrca::golden
