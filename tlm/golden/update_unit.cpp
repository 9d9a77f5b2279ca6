#include "tlm/golden/update_unit.hpp"

namespace mrca::golden {

using fixed::asr;
using fixed::Overflow;
using fixed::Q5_11;

UpdateUnitOut update_unit(const UpdateUnitIn& in, const UpdateUnitParams& p) {
    const unsigned f = p.t_frac_bits;
    const int64_t t = in.t;
    // a*t and v*t: 16 x 16 bits; (at >> 1) * t: at most 48 bits. All exact in int64.
    const int64_t atx = asr(in.ax.raw() * t, f);
    const int64_t aty = asr(in.ay.raw() * t, f);
    const int64_t vtx = asr(in.vx.raw() * t, f);
    const int64_t vty = asr(in.vy.raw() * t, f);
    const int64_t halfx = asr(asr(atx, 1) * t, f);
    const int64_t halfy = asr(asr(aty, 1) * t, f);

    Overflow ovf;
    UpdateUnitOut out;
    out.vxnew = Q5_11::saturate(in.vx.raw() + atx, ovf);
    out.vynew = Q5_11::saturate(in.vy.raw() + aty, ovf);
    out.xnew = Q5_11::saturate(in.x.raw() + vtx + halfx, ovf);
    out.ynew = Q5_11::saturate(in.y.raw() + vty + halfy, ovf);
    out.overflow = ovf.raised();
    return out;
}

}  // namespace mrca::golden
