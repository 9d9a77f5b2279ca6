#include "tlm/golden/velocity_selector.hpp"

#include <algorithm>
#include <cmath>

namespace mrca::golden {

using fixed::Fix16_13;
using fixed::Fix16_14;
using fixed::from_cordic;
using fixed::kPiRaw;
using fixed::Overflow;
using fixed::Q5_11;

Fix16_13 wrap_phase(int32_t raw) {
    constexpr int32_t two_pi = 2 * kPiRaw;
    while (raw > kPiRaw) raw -= two_pi;
    while (raw < -kPiRaw) raw += two_pi;
    return Fix16_13::from_raw(static_cast<int16_t>(raw));
}

std::vector<RvoCandidate> rvo_candidate_table(const RvoCandidateParams& p) {
    struct Entry {
        RvoCandidate c;
        int64_t key;  // |candidate - preferred|^2 / |preferred|^2, scaled by 2^30
    };
    const unsigned speeds = std::max(1u, p.speeds);
    const int headings = static_cast<int>(std::max(1u, p.headings));
    std::vector<Entry> entries;
    auto add = [&](uint16_t k, int16_t offset) {
        // The ROM is built once at configuration time, so doubles are fine
        // here; keys are rounded to integers so the order is reproducible.
        const double f = static_cast<double>(k) / speeds;
        const double delta = std::fabs(offset / 8192.0);
        const double key = f * f + 1.0 - 2.0 * f * std::cos(delta);
        entries.push_back({{k, offset}, std::llround(key * 1073741824.0)});
    };
    for (uint16_t k = static_cast<uint16_t>(speeds); k >= 1; --k) {
        // Offsets m * 2pi / headings for m in (-headings/2, headings/2].
        for (int m = -(headings - 1) / 2; m <= headings / 2; ++m) {
            const double delta = m * 2.0 * M_PI / headings;
            add(k, static_cast<int16_t>(std::lround(delta * 8192.0)));
        }
    }
    add(0, 0);  // stop
    std::stable_sort(entries.begin(), entries.end(), [](const Entry& a, const Entry& b) {
        if (a.key != b.key) return a.key < b.key;
        const bool a_stop = a.c.speed_num == 0, b_stop = b.c.speed_num == 0;
        if (a_stop != b_stop) return b_stop;  // moving before stopping at equal distance
        // Mirror pair: the right-hand (clockwise, negative) turn first.
        return a.c.heading_offset < b.c.heading_offset;
    });
    std::vector<RvoCandidate> table;
    table.reserve(entries.size());
    for (const Entry& e : entries) table.push_back(e.c);
    return table;
}

const std::vector<RvoCandidate>& rvo_candidate_rom(const RvoCandidateParams& p) {
    // The ROM depends only on the parameters; keep the last one built.
    static thread_local RvoCandidateParams cached{0, 0};
    static thread_local std::vector<RvoCandidate> table;
    if (cached.speeds != p.speeds || cached.headings != p.headings) {
        table = rvo_candidate_table(p);
        cached = p;
    }
    return table;
}

namespace {

VelocitySelectorOut to_q5_11(const CordicRotateOut& r, bool overflow) {
    VelocitySelectorOut out;
    out.vx = from_cordic(r.x);
    out.vy = from_cordic(r.y);
    out.overflow = overflow || r.overflow;
    return out;
}

}  // namespace

VelocitySelectorOut velocity_selector_thesis(Q5_11 vx, Q5_11 vy, const VsThesisParams& p,
                                             CordicPort& cordic) {
    Overflow ovf;
    const Fix16_14 x = fixed::to_cordic(vx, ovf);
    const Fix16_14 y = fixed::to_cordic(vy, ovf);
    const CordicTranslateOut polar = cordic.translate(x, y);
    int32_t magnitude = polar.magnitude.raw() - p.magnitude_step.raw();
    int32_t phase = polar.phase.raw();
    if (magnitude < p.magnitude_min.raw()) {
        magnitude = p.magnitude_reset.raw();
        phase -= p.phase_step.raw();
    }
    const CordicRotateOut r = cordic.rotate(Fix16_14::from_raw(static_cast<int16_t>(magnitude)),
                                            Fix16_14::from_raw(0), wrap_phase(phase));
    return to_q5_11(r, ovf.raised() || polar.overflow);
}

VelocitySelectorOut velocity_selector_rvo(Fix16_14 speed, Fix16_13 phase, const RvoCandidate& c,
                                          const RvoCandidateParams& p, CordicPort& cordic) {
    if (c.speed_num == 0) return {};  // stop: no CORDIC needed
    const int32_t scaled = speed.raw() * static_cast<int32_t>(c.speed_num) /
                           static_cast<int32_t>(std::max(1u, p.speeds));
    const CordicRotateOut r = cordic.rotate(Fix16_14::from_raw(static_cast<int16_t>(scaled)),
                                            Fix16_14::from_raw(0),
                                            wrap_phase(phase.raw() + c.heading_offset));
    return to_q5_11(r, false);
}

VelocitySelectorOut velocity_selector(const VelocitySelectorIn& in, const VelocitySelectorParams& p,
                                      CordicPort& cordic) {
    if (p.policy == Policy::thesis) return velocity_selector_thesis(in.vx, in.vy, p.thesis, cordic);
    const std::vector<RvoCandidate>& table = rvo_candidate_rom(p.rvo);
    if (in.index >= table.size()) {
        VelocitySelectorOut none;
        none.valid = false;
        return none;
    }
    return velocity_selector_rvo(in.speed, in.phase, table[in.index], p.rvo, cordic);
}

}  // namespace mrca::golden
