// Measures the error of the bit-exact CORDIC (tlm/golden/cordic.cpp) against
// double precision std::hypot/atan2/cos/sin, in LSB of the output formats.
//
//   cordic_error [--samples N] [--seed S] [--iterations I] [--guard-bits G]
//
// Prints one JSON object (see docs/cordic.md). Inputs are drawn exactly as in
// regress/unit/cordic_test.cpp: x, y uniform in [-16384, 16384] (Fix16_14
// raw) for translate and the round trip; for rotate, (x, y) uniform in the
// unit disc (rejection) and the phase uniform in [-kPiRaw, kPiRaw].
#include "tlm/golden/cordic.hpp"
#include "tlm/golden/cordic_error.hpp"

#include <nlohmann/json.hpp>

#include "app/splitmix.hpp"
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <iostream>
#include <string>
#include <vector>

namespace {

using mrca::fixed::Fix16_14;
using mrca::fixed::kPiRaw;
using mrca::golden::CordicParams;
using mrca::golden::cordic_rotate;
using mrca::golden::cordic_translate;
using nlohmann::json;


using Rng = mrca::app::SplitMix64;

Fix16_14 xy(int64_t raw) { return Fix16_14::from_raw(static_cast<int16_t>(raw)); }

struct Stat {
    double max = 0.0;
    double sum = 0.0;
    long count = 0;
    json worst;
    void add(double e, const json& input) {
        if (count == 0 || e > max) {
            max = e;
            worst = input;
        }
        sum += e;
        ++count;
    }
    json to_json() const {
        return json{{"max_lsb", max}, {"mean_lsb", count ? sum / count : 0.0}, {"worst_input", worst}};
    }
};

// The shared measures (tlm/golden/cordic_error.hpp), in this file's terms.
struct TranslateErr {
    double mag;
    double phase;
};

TranslateErr translate_err(int x, int y, const CordicParams& p, mrca::golden::CordicTranslateOut* o = nullptr) {
    const auto e = mrca::golden::cordic_translate_error(x, y, p, o);
    return {e.magnitude_lsb, e.phase_lsb};
}

double rotate_err(int x, int y, int phase, const CordicParams& p, mrca::golden::CordicRotateOut* o = nullptr) {
    return mrca::golden::cordic_rotate_error(x, y, phase, p, o);
}

// translate then rotate(magnitude, 0, phase): integer distance to (x, y).
int round_trip_err(int x, int y, const CordicParams& p) {
    const auto t = cordic_translate(xy(x), xy(y), p);
    const auto r = cordic_rotate(t.magnitude, Fix16_14::from_raw(0), t.phase, p);
    return std::max(std::abs(r.x.raw() - x), std::abs(r.y.raw() - y));
}

bool parse_u64(const char* s, uint64_t& v) {
    char* end = nullptr;
    v = std::strtoull(s, &end, 10);
    return end && *end == '\0' && end != s;
}

}  // namespace

int main(int argc, char** argv) {
    uint64_t samples = 100000, seed = 1;
    CordicParams p;
    for (int i = 1; i < argc; ++i) {
        const std::string a = argv[i];
        uint64_t v = 0;
        if (i + 1 >= argc || !parse_u64(argv[i + 1], v)) {
            std::cerr << "usage: cordic_error [--samples N] [--seed S] [--iterations I] [--guard-bits G]\n";
            return 2;
        }
        ++i;
        if (a == "--samples") samples = v;
        else if (a == "--seed") seed = v;
        else if (a == "--iterations") p.iterations = static_cast<unsigned>(v);
        else if (a == "--guard-bits") p.guard_bits = static_cast<unsigned>(v);
        else {
            std::cerr << "unknown option " << a << "\n";
            return 2;
        }
    }

    json out;
    out["params"] = {{"samples", samples},
                     {"seed", seed},
                     {"iterations", p.iterations},
                     {"guard_bits", p.guard_bits},
                     {"coarse_rotation", p.coarse_rotation},
                     {"gain_compensation", p.gain_compensation}};

    // Random translate, in range.
    {
        Rng rng(seed);
        Stat mag, phase, rt;
        for (uint64_t k = 0; k < samples; ++k) {
            const int x = static_cast<int>(rng.uniform(-16384, 16384));
            const int y = static_cast<int>(rng.uniform(-16384, 16384));
            const json in = {{"x", x}, {"y", y}};
            const TranslateErr e = translate_err(x, y, p);
            mag.add(e.mag, in);
            phase.add(e.phase, in);
            rt.add(round_trip_err(x, y, p), in);
        }
        out["translate"] = {{"magnitude", mag.to_json()}, {"phase", phase.to_json()}};
        out["round_trip"] = rt.to_json();
    }
    // Random rotate, |(x, y)| <= 1 so that the results fit.
    {
        Rng rng(seed ^ 0x5EED5EED5EED5EEDULL);
        Stat rx;
        for (uint64_t k = 0; k < samples; ++k) {
            int x, y;
            do {
                x = static_cast<int>(rng.uniform(-16384, 16384));
                y = static_cast<int>(rng.uniform(-16384, 16384));
            } while (int64_t(x) * x + int64_t(y) * y > int64_t(16384) * 16384);
            const int t = static_cast<int>(rng.uniform(-kPiRaw, kPiRaw));
            rx.add(rotate_err(x, y, t, p), json{{"x", x}, {"y", y}, {"phase", t}});
        }
        out["rotate"] = {{"xy", rx.to_json()}};
    }

    // Phase error of translate by input magnitude band [2^k, 2^(k+1)) raw:
    // exhaustive over |x|, |y| <= 127, then random points in the band.
    {
        json bands = json::array();
        std::vector<Stat> st(16);
        for (int x = -127; x <= 127; ++x)
            for (int y = -127; y <= 127; ++y) {
                if (x == 0 && y == 0) continue;
                const double r = std::hypot(double(x), double(y));
                const int k = static_cast<int>(std::floor(std::log2(r)));
                if (k > 6) continue;
                const TranslateErr e = translate_err(x, y, p);
                st[k].add(e.phase, json{{"x", x}, {"y", y}});
            }
        Rng rng(seed ^ 0xBA4DBA4DULL);
        for (int k = 7; k <= 14; ++k) {
            for (int s = 0; s < 20000; ++s) {
                // Polar sample in the band, rounded to the grid; keep if it stays in the band.
                const double r = std::ldexp(1.0, k) * (1.0 + rng.uniform(0, 1 << 20) / double(1 << 20));
                const double a = rng.uniform(-(1 << 20), 1 << 20) / double(1 << 20) * 3.14159265358979;
                const int x = static_cast<int>(std::lround(r * std::cos(a)));
                const int y = static_cast<int>(std::lround(r * std::sin(a)));
                const double rr = std::hypot(double(x), double(y));
                if (rr < std::ldexp(1.0, k) || rr >= std::ldexp(1.0, k + 1) || std::abs(x) > 16384 ||
                    std::abs(y) > 16384)
                    continue;
                st[k].add(translate_err(x, y, p).phase, json{{"x", x}, {"y", y}});
            }
        }
        for (int k = 0; k <= 14; ++k)
            bands.push_back({{"magnitude_raw_from", 1 << k},
                             {"magnitude_raw_to", 1 << (k + 1)},
                             {"phase_max_lsb", st[k].max},
                             {"worst_input", st[k].worst}});
        out["translate_phase_by_magnitude"] = bands;
    }

    // Edge cases, each reported with its outputs.
    {
        json edges = json::array();
        const int one = 16384;
        const int tr[][2] = {{0, 0},        {one, 0},      {-one, 0},    {0, one},     {0, -one},
                             {one, one},    {-one, one},   {-one, -one}, {one, -one},  {-one, 1},
                             {-one, -1},    {one, 1},      {one, -1},    {1, one},     {-1, one},
                             {1, 0},        {0, 1},        {-1, 0},      {0, -1},      {1, 1},
                             {-1, -1},      {1, -1},       {-1, 1},      {2, 1},       {3, 4},
                             {100, 100},    {1000, -1000}, {-32768, 0},  {0, -32768},  {-32768, -32768},
                             {32767, 32767}};
        for (const auto& c : tr) {
            mrca::golden::CordicTranslateOut o;
            const TranslateErr e = translate_err(c[0], c[1], p, &o);
            edges.push_back({{"op", "translate"},
                             {"x", c[0]},
                             {"y", c[1]},
                             {"magnitude", o.magnitude.raw()},
                             {"phase", o.phase.raw()},
                             {"overflow", o.overflow},
                             {"magnitude_err_lsb", e.mag},
                             {"phase_err_lsb", e.phase}});
        }
        const int q = 12868;  // pi/2 rounded (25735.93 / 2)
        const int rt[][3] = {{one, 0, 0},          {one, 0, q},           {one, 0, -q},
                             {one, 0, kPiRaw},     {one, 0, -kPiRaw},     {one, 0, q / 2},
                             {one, 0, -q / 2},     {one, 0, 3 * q / 2},   {0, one, kPiRaw},
                             {one, 0, 32767},      {one, 0, -32768},      {-32768, -32768, 6434},
                             {32767, 32767, 6434}, {1, 0, 6434},          {0, 0, 1000}};
        for (const auto& c : rt) {
            mrca::golden::CordicRotateOut o;
            const double e = rotate_err(c[0], c[1], c[2], p, &o);
            edges.push_back({{"op", "rotate"},
                             {"x", c[0]},
                             {"y", c[1]},
                             {"phase", c[2]},
                             {"out_x", o.x.raw()},
                             {"out_y", o.y.raw()},
                             {"overflow", o.overflow},
                             {"xy_err_lsb", e}});
        }
        out["edge_cases"] = edges;
    }

    std::cout << out.dump(2) << "\n";
    return 0;
}
