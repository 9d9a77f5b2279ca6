// Benchmark: what the byte snapshot behind RtlUnit's replay of a late
// arrival costs (rtl/bridge/verilated_pins.hpp; RtlUnit saves before every
// edge it simulates). Per Verilated variant, the same seeded traffic (a new
// random beat on half the edges, TREADY low on a quarter) clocked R times
// two ways in one process, alternating: edges alone, and save() + edge; the
// medians of edges per CPU second and their ratio, as JSON on stdout.
//   snapshot_cost [--edges N] [--reps R]
#include <algorithm>
#include <cstdint>
#include <cstdlib>
#include <ctime>
#include <iostream>
#include <random>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "regress/common/rtl_variants.hpp"

namespace {

double cpu_now() {
    timespec ts{};
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
    return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

double median(std::vector<double> v) {
    std::sort(v.begin(), v.end());
    return v.size() % 2 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]);
}

// Edges per CPU second over `edges` edges of seeded traffic.
double rate(mrca::rtl::AxisPins& pins, int edges, bool snapshot, uint64_t seed) {
    std::mt19937_64 rng(seed);
    std::vector<uint8_t> beat(pins.input_bytes()), out(pins.output_bytes());
    bool pending = false;
    const double t0 = cpu_now();
    for (int k = 0; k < edges; ++k) {
        if (!pending && rng() % 2 == 0) {
            for (uint8_t& x : beat) x = static_cast<uint8_t>(rng());
            pending = true;
        }
        if (snapshot) pins.save();
        pins.set_input(pending, beat.data(), 0, true);
        pins.set_output_ready(rng() % 4 != 0);
        if (pending && pins.input_ready()) pending = false;
        pins.tick(10'000ull * static_cast<uint64_t>(k + 1));
        uint16_t user = 0;
        bool last = false;
        if (pins.output_valid()) pins.read_output(out.data(), user, last);
    }
    return edges / std::max(cpu_now() - t0, 1e-9);
}

}  // namespace

int main(int argc, char* argv[]) {
    int edges = 200000, reps = 5;
    for (int i = 1; i + 1 < argc; i += 2) {
        const std::string a = argv[i];
        if (a == "--edges") edges = std::atoi(argv[i + 1]);
        else if (a == "--reps") reps = std::atoi(argv[i + 1]);
        else {
            std::cerr << "snapshot_cost: unknown option " << a << " (--edges N, --reps R)\n";
            return 2;
        }
    }
    if (edges <= 0 || reps <= 0) {
        std::cerr << "snapshot_cost: --edges and --reps must be positive\n";
        return 2;
    }
    nlohmann::ordered_json rows = nlohmann::ordered_json::array();
    for (const mrca::test::RtlVariant& v : mrca::test::rtl_variants()) {
        std::unique_ptr<mrca::rtl::AxisPins> pins;
        try {
            pins = mrca::test::make_variant_pins(v);
        } catch (const std::invalid_argument&) {
            continue;
        }
        std::vector<double> plain, saved, ratio;
        for (int r = 0; r < reps; ++r) {
            const double a = rate(*pins, edges, false, 7 + r), b = rate(*pins, edges, true, 7 + r);
            plain.push_back(a);
            saved.push_back(b);
            ratio.push_back(b / a);
        }
        rows.push_back({{"variant", pins->variant()},
                        {"edges_per_cpu_s", median(plain)},
                        {"edges_per_cpu_s_with_snapshot", median(saved)},
                        {"snapshot_rate_ratio", median(ratio)}});
        std::cerr << pins->variant() << ": snapshot costs x" << 1.0 / median(ratio) << "\n";
    }
    std::cout << nlohmann::ordered_json{{"edges", edges}, {"reps", reps}, {"variants", rows}}.dump(2) << "\n";
    return 0;
}
