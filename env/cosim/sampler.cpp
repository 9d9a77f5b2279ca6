#include "env/cosim/sampler.hpp"

namespace mrca::cosim {

using fixed::Overflow;
using fixed::Q5_11;

golden::RobotState quantise(const PhysicalState& s, uint16_t free_steps, uint64_t* saturations) {
    auto q = [saturations](double v) {
        Overflow ovf;
        const Q5_11 r = Q5_11::from_real(v, ovf);
        if (ovf && saturations != nullptr) ++*saturations;
        return r;
    };
    golden::RobotState r;
    r.x = q(s.x);
    r.y = q(s.y);
    r.vx = q(s.vx);
    r.vy = q(s.vy);
    r.ax = q(s.ax);
    r.ay = q(s.ay);
    r.tx = q(s.tx);
    r.ty = q(s.ty);
    r.free_steps = free_steps;
    return r;
}

}  // namespace mrca::cosim
